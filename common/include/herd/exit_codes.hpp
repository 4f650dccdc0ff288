// The documented exit statuses of every herd process, spelled once.
#pragma once

namespace herd {

enum ExitCode : int {
  kExitGoalReached = 0,  ///< world / herd run: goal reached; agents: ended cleanly
  kExitNotReached = 1,   ///< max_time passed or the sheepdog stalled
  kExitBadInput = 2,     ///< invalid scenario, flag or id
  kExitRuntime = 3,      ///< a process died, DDS failed, a startup timeout, a failed write
};

}  // namespace herd
