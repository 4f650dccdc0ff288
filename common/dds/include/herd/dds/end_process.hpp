// How a process with a DDS participant ends after a run: without deleting the participant.
#pragma once

namespace herd {

/// Ends a process that has a DDS participant, once its last output is written: logs and stdio
/// flushed, this process's own Fast DDS shared-memory segments and listening ports unlinked
/// (what deleting the participant would have removed), then std::_Exit(status), the
/// participant not deleted.
/// A deleted participant announces that it left, and every process that hears it removes it:
/// in Fast DDS 2.9.1 such a removal can race that participant's lease timer and abort
/// (PDP.cpp:1140). A participant that just stops is dropped when its lease runs out, by the
/// lease timer itself, which races nothing.
[[noreturn]] void end_process(int status);

}  // namespace herd
