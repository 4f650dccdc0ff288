// Where `herd` finds its siblings and puts its outputs.
#pragma once

#include <filesystem>
#include <string>

namespace herd::cli {

/// The directory of the running executable: the other herd binaries live beside it.
std::filesystem::path exe_dir();

/// <exe_dir>/../share/herd/<name>: the profiles and plot scripts travel beside the binaries.
std::filesystem::path share_file(const std::string& name);

/// runs/<name>-<YYYYmmdd-HHMMSS>, relative to the current directory.
std::string default_out_dir(const std::string& name);

}  // namespace herd::cli
