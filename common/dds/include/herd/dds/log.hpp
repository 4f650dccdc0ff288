// spdlog for herd's processes, with fmt's formatting core linked from libfmt, not compiled again.
#pragma once

#include <spdlog/spdlog.h>

// spdlog formats through fmt::detail::vformat_to<char>, a template fmt defines in its headers, so
// every file that logs would compile it (and the float and integer writers beneath it) once more:
// about 3 s of compile per file. The shared libfmt that spdlog links already holds that very
// instantiation: declaring it extern takes the one in the library instead.
#if defined(SPDLOG_FMT_EXTERNAL) && !defined(FMT_HEADER_ONLY) && FMT_VERSION >= 90000 && \
    FMT_VERSION < 100000
FMT_BEGIN_NAMESPACE
namespace detail {
extern template FMT_API void vformat_to<char>(buffer<char>&, string_view,
                                              basic_format_args<FMT_BUFFER_CONTEXT(char)>, locale_ref);
}  // namespace detail
FMT_END_NAMESPACE
#endif
