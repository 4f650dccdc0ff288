// Which profile a writer takes on its node's transport: a QoS set may tune its per-tick writers
// for shared memory ("<set>.shm.<kind>" beside "<set>.<kind>" in config/herd_profiles.xml).
#pragma once

#include <string>

namespace herd::dds {

/// `profile` as asked for, or on the shared-memory transport its "<set>.shm.<kind>" variant
/// where the profiles file defines one ("reliable.command_writer" -> "reliable.shm.command_writer").
/// Loads the profiles file (throws DdsError if it cannot).
std::string writer_profile_on(const std::string& transport, const std::string& profile);

}  // namespace herd::dds
