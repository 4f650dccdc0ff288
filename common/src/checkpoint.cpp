// A world checkpoint as JSON: written through a temporary file and a rename, read back strictly.
#include "herd/checkpoint.hpp"

#include "herd/state_digest.hpp"

#include "herd/file_io.hpp"

#include "herd/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace herd {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "herd world checkpoint";

json xy(const Vec2& p) { return json::array({p.x(), p.y()}); }

json xys(const std::vector<Vec2>& v) {
  json out = json::array();
  for (const Vec2& p : v) out.push_back(xy(p));
  return out;
}

// JSON has no infinity (nlohmann writes null): a minimum not yet taken reads back as infinity.
json finite_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

/// One level of the document, with the dotted path of where it is for messages.
class Node {
 public:
  Node(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& problem) const { throw ScenarioError(file_, path_, problem); }

  Node at(const std::string& key) const {
    if (!j_.is_object()) fail("must be an object");
    const auto it = j_.find(key);
    const std::string p = path_.empty() ? key : path_ + "." + key;
    if (it == j_.end()) throw ScenarioError(file_, p, "missing");
    return Node(*it, p, file_);
  }
  Node at(std::size_t k) const { return Node(j_.at(k), path_ + "[" + std::to_string(k) + "]", file_); }

  std::size_t size() const {
    if (!j_.is_array()) fail("must be a list");
    return j_.size();
  }
  double number() const {
    if (!j_.is_number()) fail("must be a number");
    return j_.get<double>();
  }
  double number_or_inf() const { return j_.is_null() ? std::numeric_limits<double>::infinity() : number(); }
  std::uint64_t count() const {
    if (!j_.is_number_unsigned() && !(j_.is_number_integer() && j_.get<std::int64_t>() >= 0))
      fail("must be a whole number >= 0");
    return j_.get<std::uint64_t>();
  }
  std::int64_t integer() const {
    if (!j_.is_number_integer()) fail("must be a whole number");
    return j_.get<std::int64_t>();
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("must be true or false");
    return j_.get<bool>();
  }
  std::string text() const {
    if (!j_.is_string()) fail("must be a string");
    return j_.get<std::string>();
  }
  Vec2 point() const {
    if (size() != 2) fail("must be [x, y]");
    return {at(std::size_t{0}).number(), at(std::size_t{1}).number()};
  }
  std::vector<Vec2> points() const {
    std::vector<Vec2> out;
    for (std::size_t k = 0; k < size(); ++k) out.push_back(at(k).point());
    return out;
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
};

Phase phase_named(const Node& n) {
  const std::string name = n.text();
  for (Phase p : {Phase::Positioning, Phase::Pushing, Phase::Done, Phase::Stalled, Phase::Blocked})
    if (name == to_string(p)) return p;
  n.fail("unknown phase '" + name + "' (expected positioning, pushing, done, stalled or blocked)");
}

}  // namespace

std::uint64_t text_hash(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

LatencySamples recount_latency(const std::string& latency_csv, std::uint64_t warmup) {
  LatencySamples out;
  std::ifstream in(latency_csv);
  std::string line;
  std::getline(in, line);  // header
  std::uint64_t tick_of_max = 0;
  bool any = false;
  double tick_max = 0.0;
  while (std::getline(in, line)) {
    // tick,agent,rtt_us,agent_us,status
    char agent[64], status[16];
    unsigned long long tick = 0;
    double rtt = 0.0, agent_us = 0.0;
    if (std::sscanf(line.c_str(), "%llu,%63[^,],%lf,%lf,%15s", &tick, agent, &rtt, &agent_us, status) != 5) continue;
    if (tick < warmup) continue;
    const std::string st(status);
    if (st != "ok" && st != "late") continue;
    out.rtt_us.push_back(rtt);
    out.agent_us.push_back(agent_us);
    if (st != "ok") continue;
    if (any && tick != tick_of_max) {
      out.tick_rtt_us.push_back(tick_max);
      tick_max = 0.0;
    }
    any = true;
    tick_of_max = tick;
    tick_max = std::max(tick_max, rtt);
  }
  if (any) out.tick_rtt_us.push_back(tick_max);
  return out;
}

std::string checkpoint_path(const std::string& run_dir) { return (fs::path(run_dir) / "checkpoint.json").string(); }

json to_json(const Checkpoint& c) {
  json contacts = json::object();
  for (const auto& [id, n] : c.metrics.contacts) contacts[std::to_string(id)] = n;
  json agents = json::array();
  for (std::size_t id = 0; id < c.ledger.agents.size(); ++id) {
    const AgentRecord& a = c.ledger.agents[id];
    agents.push_back({{"up", a.up}, {"consecutive_misses", a.consecutive_misses}, {"missed", a.missed},
                      {"rejected", a.rejected}, {"late", a.late}, {"observations_sent", a.observations_sent},
                      {"claims_refused", id < c.claims_refused.size() ? c.claims_refused[id] : 0},
                      {"in_contact", id < c.in_contact.size() && c.in_contact[id]}});
  }
  json pending = json::array();
  for (const auto& [tick, agent] : c.ledger.pending) pending.push_back({tick, agent});
  json windows = json::array();
  for (const FaultWindow& w : c.windows)
    windows.push_back({{"kind", w.kind}, {"process", w.process}, {"from", w.from}, {"to", w.to}});
  const RunMetrics::State& m = c.metrics;
  return {{"format", kFormat},
          {"version", Checkpoint::kVersion},
          {"scenario", c.scenario},
          {"scenario_hash", c.scenario_hash},
          {"run_id", c.run_id},
          {"mode", c.mode},
          {"tick", c.tick},
          {"t", c.t},
          {"positions", xys(c.positions)},
          {"velocities", xys(c.velocities)},
          {"sheepdog", {{"phase", to_string(c.phase)}, {"waypoint", c.waypoint}}},
          {"state_digest", StateDigest::from(c.state_digest).hex()},
          {"metrics",
           {{"max_distortion", m.max_distortion}, {"distortion_sum", m.distortion_sum},
            {"distortion_now", m.distortion_now}, {"samples", m.samples}, {"contacts", contacts},
            {"min_clearance_m", finite_or_null(m.min_clearance)},
            {"min_sheep_distance_m", finite_or_null(m.min_sheep_distance)}, {"cf_travel_m", m.cf_travel},
            {"dog_travel_m", m.dog_travel}, {"last_cf", xy(m.last_cf)}, {"last_dog", xy(m.last_dog)}}},
          {"agents", agents},
          {"pending", pending},
          {"lost_commands", c.ledger.lost_commands},
          {"fault_windows", windows},
          {"deadline", {{"window", c.deadline.window}, {"added", c.deadline.added}, {"cached_ms", c.deadline.cached_ms}}},
          {"ticks_overrun", c.ticks_overrun},
          {"outputs", {{"trajectory_bytes", c.trajectory_bytes}, {"latency_bytes", c.latency_bytes}, {"rows", c.rows}}},
          {"wall", {{"wall_s", c.wall_s}, {"ticking_s", c.ticking_s}, {"startup_s", c.startup_s},
                    {"written_unix_ms", c.written_unix_ms}}},
          {"resumes", c.resumes}};
}

Checkpoint checkpoint_from_json(const json& j, const std::string& source, int agents) {
  const Node root(j, "", source);
  if (!j.is_object()) root.fail("not a checkpoint: the top level is not an object");
  if (root.at("format").text() != kFormat) root.at("format").fail(std::string("must be \"") + kFormat + "\"");
  if (root.at("version").integer() != Checkpoint::kVersion)
    root.at("version").fail("version " + std::to_string(root.at("version").integer()) + " is not this herd's (" +
                            std::to_string(Checkpoint::kVersion) + ")");
  Checkpoint c;
  c.scenario = root.at("scenario").text();
  c.scenario_hash = root.at("scenario_hash").count();
  c.run_id = root.at("run_id").text();
  c.mode = root.at("mode").text();
  if (c.mode != "lockstep" && c.mode != "realtime") root.at("mode").fail("must be lockstep or realtime");
  c.tick = root.at("tick").count();
  c.t = root.at("t").number();
  c.positions = root.at("positions").points();
  c.velocities = root.at("velocities").points();
  if (agents > 0 && c.positions.size() != std::size_t(agents))
    root.at("positions").fail(std::to_string(c.positions.size()) + " bodies where the scenario has " +
                              std::to_string(agents) + " (the sheepdog and every sheep)");
  if (c.velocities.size() != c.positions.size())
    root.at("velocities").fail(std::to_string(c.velocities.size()) + " velocities for " +
                               std::to_string(c.positions.size()) + " bodies");
  const Node dog = root.at("sheepdog");
  c.phase = phase_named(dog.at("phase"));
  c.waypoint = dog.at("waypoint").count();
  if (!StateDigest::parse(root.at("state_digest").text(), c.state_digest))
    root.at("state_digest").fail("must be 16 lower-case hex digits");
  const Node m = root.at("metrics");
  RunMetrics::State& s = c.metrics;
  s.max_distortion = m.at("max_distortion").number();
  s.distortion_sum = m.at("distortion_sum").number();
  s.distortion_now = m.at("distortion_now").number();
  s.samples = m.at("samples").count();
  const Node contacts = m.at("contacts");
  for (std::size_t id = 0; id < c.positions.size(); ++id) s.contacts[int(id)] = contacts.at(std::to_string(id)).count();
  s.min_clearance = m.at("min_clearance_m").number_or_inf();
  s.min_sheep_distance = m.at("min_sheep_distance_m").number_or_inf();
  s.cf_travel = m.at("cf_travel_m").number();
  s.dog_travel = m.at("dog_travel_m").number();
  s.last_cf = m.at("last_cf").point();
  s.last_dog = m.at("last_dog").point();
  const Node list = root.at("agents");
  if (list.size() != c.positions.size())
    list.fail(std::to_string(list.size()) + " agents for " + std::to_string(c.positions.size()) + " bodies");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Node a = list.at(k);
    AgentRecord ag;
    ag.up = a.at("up").boolean();
    ag.consecutive_misses = int(a.at("consecutive_misses").count());
    ag.missed = a.at("missed").count();
    ag.rejected = a.at("rejected").count();
    ag.late = a.at("late").count();
    ag.observations_sent = a.at("observations_sent").count();
    c.in_contact.push_back(a.at("in_contact").boolean());
    c.claims_refused.push_back(a.at("claims_refused").count());
    c.ledger.agents.push_back(ag);
  }
  const Node pending = root.at("pending");
  for (std::size_t k = 0; k < pending.size(); ++k) {
    const Node p = pending.at(k);
    if (p.size() != 2) p.fail("must be [tick, agent]");
    const std::uint64_t agent = p.at(std::size_t{1}).count();
    if (agent >= c.positions.size()) p.fail("agent " + std::to_string(agent) + " does not exist");
    c.ledger.pending.emplace_back(p.at(std::size_t{0}).count(), int(agent));
  }
  c.ledger.lost_commands = root.at("lost_commands").count();
  const Node windows = root.at("fault_windows");
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const Node w = windows.at(k);
    c.windows.push_back({w.at("kind").text(), w.at("process").text(), w.at("from").number(), w.at("to").number()});
  }
  const Node deadline = root.at("deadline");
  const Node window = deadline.at("window");
  for (std::size_t k = 0; k < window.size(); ++k) c.deadline.window.push_back(window.at(k).number());
  c.deadline.added = deadline.at("added").count();
  c.deadline.cached_ms = deadline.at("cached_ms").number();
  c.ticks_overrun = root.at("ticks_overrun").count();
  const Node outputs = root.at("outputs");
  c.trajectory_bytes = outputs.at("trajectory_bytes").count();
  c.latency_bytes = outputs.at("latency_bytes").count();
  c.rows = outputs.at("rows").count();
  if (c.rows != c.tick) outputs.at("rows").fail(std::to_string(c.rows) + " rows for tick " + std::to_string(c.tick));
  const Node wall = root.at("wall");
  c.wall_s = wall.at("wall_s").number();
  c.ticking_s = wall.at("ticking_s").number();
  c.startup_s = wall.at("startup_s").number();
  c.written_unix_ms = wall.at("written_unix_ms").integer();
  c.resumes = int(root.at("resumes").count());
  return c;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  write_file_atomic(path, to_json(c).dump() + '\n');
}

Checkpoint read_checkpoint(const std::string& path, int agents) {
  if (!fs::exists(path))
    throw ScenarioError(path, "(file)", "missing: the world wrote no checkpoint there (not a run directory, or "
                                        "the run died before its first tick)");
  const json j = json::parse(read_text_file(path), nullptr, false);
  if (j.is_discarded())
    throw ScenarioError(path, "(json)", "not valid JSON: the file is torn or not a checkpoint");
  return checkpoint_from_json(j, path, agents);
}

}  // namespace herd
