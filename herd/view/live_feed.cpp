// The live side of `herd view`: the newest state, scenario and end of the run on a domain.
#include "live_feed.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/topics.hpp"
#include "herd/plan_json.hpp"
#include "herd/scenario.hpp"
#include "herd/sheepdog_controller.hpp"

#include <nlohmann/json.hpp>

namespace herd::view {

namespace {
dds::NodeOptions as_view(dds::NodeOptions o) {
  // Under DDS Security the identity is the read-only monitor's, the one that may read the state.
  o.process = o.keys.empty() ? "view" : "monitor";
  return o;
}
}  // namespace

std::string state_json(const msg::WorldState& s) {
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& b : s.bodies())
    bodies.push_back({{"id", b.id()}, {"x", b.position().x()}, {"y", b.position().y()}, {"up", b.up()}});
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : s.fault_windows())
    windows.push_back({{"kind", dds::to_string(w.kind())}, {"process", w.process()}, {"from", w.from()}, {"to", w.to()}});
  return nlohmann::json{{"run_id", s.run_id()},
                        {"scenario", s.scenario()},
                        {"tick", s.tick()},
                        {"t", s.t()},
                        {"dt", s.dt()},
                        {"real_time_factor", s.real_time_factor()},
                        {"bodies", bodies},
                        {"c_F", {s.c_F().x(), s.c_F().y()}},
                        {"phase", to_string(dds::from_msg(s.phase()))},
                        {"waypoint", s.waypoint()},
                        {"distortion", s.distortion()},
                        {"fault_windows", windows}}
      .dump();
}

LiveFeed::LiveFeed(int domain, const dds::NodeOptions& options)
    : domain_(domain), node_(domain, "herd-view", as_view(options)) {
  node_.reader<msg::WorldStatePubSubType>(dds::kStateTopic, dds::kStateReader,
                                          [this](msg::WorldState& s, const dds::fdds::SampleInfo&) { on_state(s); });
  node_.reader<msg::ScenarioAnnouncementPubSubType>(
      dds::kScenarioTopic, dds::kDurableReader,
      [this](msg::ScenarioAnnouncement& a, const dds::fdds::SampleInfo&) { on_scenario(a); });
  node_.reader<msg::RunControlPubSubType>(dds::kControlTopic, dds::kDurableReader,
                                          [this](msg::RunControl& c, const dds::fdds::SampleInfo&) { on_control(c); });
}

void LiveFeed::start_run(const std::string& run_id) {
  run_id_ = run_id;
  run_ = {{"run_id", run_id}, {"scenario", ""}, {"run_dir", ""}, {"domain", domain_}, {"plan", nullptr}};
  newest_.state.clear();
  newest_.end.clear();
  newest_.run_dir.clear();
}

void LiveFeed::publish_run() {
  newest_.run = run_.dump();
  ++newest_.run_version;
}

void LiveFeed::on_state(const msg::WorldState& s) {
  std::string text = state_json(s);  // outside the lock: the page's threads wait on it
  std::lock_guard<std::mutex> lock(mutex_);
  // A new run's state may come before its scenario (discovery): the page draws bodies meanwhile.
  if (s.run_id() != run_id_) start_run(s.run_id());
  if (newest_.run_dir != s.run_dir()) {
    newest_.run_dir = s.run_dir();
    run_["run_dir"] = s.run_dir();
    run_["scenario"] = s.scenario();
    publish_run();
  }
  newest_.state = std::move(text);
  ++newest_.state_version;
  changed_.notify_all();
}

void LiveFeed::on_scenario(const msg::ScenarioAnnouncement& a) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (a.run_id() == run_id_ && !run_["plan"].is_null()) return;  // re-announced every second
  }
  nlohmann::json plan;
  std::string name;
  try {
    const Scenario scenario = build_scenario(parse_scenario(a.yaml(), a.source()));
    plan = plan_json(scenario);
    name = scenario.def.name;
  } catch (const ScenarioError& e) {
    spdlog::warn("the announced scenario does not load here: {}", e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (a.run_id() != run_id_) start_run(a.run_id());
  run_["scenario"] = name;
  run_["plan"] = plan;
  publish_run();
  changed_.notify_all();
}

void LiveFeed::on_control(const msg::RunControl& c) {
  if (c.state() != msg::RUN_ENDED) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (c.run_id() != run_id_) return;  // an end of a run this viewer never saw
  std::string end = nlohmann::json{{"run_id", c.run_id()}, {"reason", c.reason()}, {"exit_code", c.exit_code()}}.dump();
  if (end == newest_.end) return;  // the world announces its end twice (docs/protocol.md)
  newest_.end = std::move(end);
  ++newest_.end_version;
  changed_.notify_all();
}

LiveSnapshot LiveFeed::wait_newer(const LiveSnapshot& seen, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] {
    return newest_.run_version != seen.run_version || newest_.state_version != seen.state_version ||
           newest_.end_version != seen.end_version;
  });
  return newest_;
}

LiveSnapshot LiveFeed::now() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return newest_;
}

}  // namespace herd::view
