// herd run's choices of transport, QoS set and discovery: each with the reason it logs.
#include "run_steps.hpp"

#include "herd/dds/node.hpp"

#include <cstdlib>
#include <unistd.h>

namespace herd::cli {

namespace {

/// Why a size-based choice went the way it did: "auto: 36 >= 16 sheep".
std::string size_reason(int sheep) {
  return "auto: " + std::to_string(sheep) + (sheep >= kLargeFormationSheep ? " >= " : " < ") +
         std::to_string(kLargeFormationSheep) + " sheep";
}

// Fast DDS 2.9.1 asserts in SecurityManager::encode_rtps_message (an empty receiving list) when
// secure clients talk through a discovery server, and aborts the process.
constexpr const char* kNoSecureServer =
    "Fast DDS 2.9's discovery server aborts on secure traffic, so secure runs discover by multicast";

}  // namespace

RunEnvironment read_run_environment() {
  auto text = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v ? v : "");
  };
  RunEnvironment env;
  env.qos = text("HERD_QOS");
  env.transport = text("HERD_TRANSPORT");
  env.domain_set = std::getenv("HERD_DOMAIN") != nullptr;
  env.discovery_server = text("ROS_DISCOVERY_SERVER");
  for (char** e = environ; e && *e; ++e) env.variables.emplace_back(*e);
  return env;
}

Choice choose_transport(const std::string& requested, const std::string& env, int sheep, bool has_plan,
                        const std::string& needs_udp) {
  // --transport auto asks for the choice whatever $HERD_TRANSPORT says.
  const std::string asked = requested == "auto" ? "" : !requested.empty() ? requested : env;
  const std::string source = !requested.empty() ? "--transport " + requested : "HERD_TRANSPORT=" + env;
  // The fault transport wraps UDP: shared-memory traffic would bypass every rule of the plan.
  if (has_plan) return {dds::kTransportUdp, (asked == dds::kTransportShm ? source + ", but " : std::string("auto: ")) +
                                                "a fault plan acts on UDP"};
  if (asked == dds::kTransportShm || asked == dds::kTransportUdp) return {asked, source};
  if (sheep >= kLargeFormationSheep) return {dds::kTransportUdp, size_reason(sheep)};
  if (!needs_udp.empty()) return {dds::kTransportUdp, "auto: " + needs_udp};
  return {dds::kTransportShm, size_reason(sheep) + " on one host, no fault plan"};
}

std::string udp_needed_by(const RunOptions& o) {
  if (!o.external.empty()) return "an --external agent may run in another container or on another host";
  if (o.discovery == "star") return "--discovery star: the hub listens on UDP";
  if (o.discovery == "server") return "--discovery server: the server listens on UDP";
  return "";
}

/// --qos, else $HERD_QOS, else "reliable" under a plan that loses messages (reliable_large
/// repairs a loss only at its 100 ms heartbeat: 16 sheep at 5 % loss ran at a real-time factor of
/// 0.07 against 1.9), else the one for the formation's size (config/herd_profiles.xml says why
/// "reliable" does not scale).
Choice choose_qos(const std::string& requested, const std::string& env, int sheep, bool lossy) {
  if (!requested.empty()) return {requested, "--qos"};
  if (!env.empty()) return {env, "HERD_QOS"};
  if (lossy && sheep >= kLargeFormationSheep)
    return {"reliable", "auto: the fault plan loses messages, which reliable_large repairs only at its 100 ms heartbeat"};
  return {sheep >= kLargeFormationSheep ? "reliable_large" : "reliable", size_reason(sheep)};
}

bool loses_messages(const std::optional<FaultPlan>& plan) {
  if (!plan) return false;
  for (const LinkFault& l : plan->links)
    if (l.clock == LinkClock::Wall && l.loss.mean_loss() > 0.0) return true;
  return false;
}

Choice choose_discovery(const std::string& requested, int sheep, bool secure, bool shm, bool external) {
  if (requested != "auto") return {requested, "--discovery " + requested};
  if (secure) return {"simple", "auto, secure: " + std::string(kNoSecureServer)};
  if (shm) return {"simple", "auto, shared memory: the server listens on UDP"};
  if (external) return {"external", "ROS_DISCOVERY_SERVER is set"};
  if (sheep >= kStarSheep)
    return {"star", "auto: " + std::to_string(sheep) + " >= " + std::to_string(kStarSheep) + " sheep"};
  return {sheep >= kLargeFormationSheep ? "server" : "simple", size_reason(sheep)};
}

}  // namespace herd::cli
