// Static endpoint discovery: the file that declares every writer and reader of a run, so that
// each participant matches them as soon as it knows the participant they belong to, with no
// endpoint discovery traffic (Fast DDS's STATIC EDP beside SIMPLE participant discovery).
#pragma once

#include <string>

namespace herd::dds {

/// Fast DDS's <staticdiscovery> document for a run of `sheep` sheep with the QoS set `qos`: one
/// <writer> and one <reader> per endpoint kind of run_endpoints(sheep) (topics.hpp), each with
/// the user id Node gives its endpoints and the reliability and durability of its profile in the
/// profiles file. Throws DdsError for a profile the file lacks.
std::string static_endpoints_xml(int sheep, const std::string& qos);

/// Writes static_endpoints_xml(sheep, qos) to `path`. Throws DdsError, herd::WriteError.
void write_static_endpoints(const std::string& path, int sheep, const std::string& qos);

}  // namespace herd::dds
