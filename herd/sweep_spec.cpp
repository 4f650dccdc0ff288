// Reads a sweep spec as strictly as the scenario loader reads a scenario: every axis, its values,
// and every swept scenario value applied to every scenario of the spec.
#include "sweep.hpp"

#include "herd/file_keys.hpp"
#include "herd/scenario.hpp"
#include "herd/strategy_registry.hpp"
#include "herd/yaml_field.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {

using yaml_field::Field;
using yaml_field::fmt;

const std::vector<const char*> kSpecKeys{"name",     "scenarios", "loss",     "loss_model", "burst_length",
                                         "delay_ms", "jitter_ms", "clock",    "qos",        "mode",
                                         "strategy", "max_time",  "seeds",    "link",       "processes"};

std::string fmt_number(double x) { return fmt(x, 10); }

fs::path resolve_scenario(const std::string& p, const fs::path& spec_dir) {
  const fs::path rel(p);
  std::vector<fs::path> candidates{rel};
  if (rel.is_relative()) candidates.insert(candidates.end(), {spec_dir / rel, spec_dir.parent_path() / rel});
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return fs::absolute(c).lexically_normal();
  }
  return {};
}

bool known_process(const std::string& name, int sheep_count, bool allow_any) {
  if (allow_any && name == "any") return true;
  if (name == "world" || name == "sheepdog") return true;
  if (name.rfind("sheep-", 0) != 0 || name.size() == 6) return false;
  const std::string digits = name.substr(6);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
  if (digits.size() > 6) return false;
  const int id = std::stoi(digits);
  return id >= 1 && id <= sheep_count;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// An axis of numbers: each value checked by `valid` (a problem, or "" when fine), each once.
std::vector<double> numbers(const Field& top, const char* key, std::vector<double> fallback,
                            const std::function<std::string(double)>& valid) {
  const auto f = top.optional_non_null(key);
  if (!f) return fallback;
  std::vector<double> out;
  for (const Field& item : f->one_or_more()) {
    const double v = item.number();
    const std::string problem = valid(v);
    item.check(problem.empty(), problem);
    item.check(std::find(out.begin(), out.end(), v) == out.end(), "duplicate value " + fmt_number(v));
    out.push_back(v);
  }
  return out;
}

/// An axis of names, each one of `known`, each once.
std::vector<std::string> names(const Field& top, const char* key, std::vector<std::string> fallback,
                               const std::vector<std::string>& known) {
  const auto f = top.optional_non_null(key);
  if (!f) return fallback;
  std::vector<std::string> out;
  for (const Field& item : f->one_or_more()) {
    const std::string v = item.text();
    item.check(std::find(known.begin(), known.end(), v) != known.end(),
               "expected one of " + join(known) + ", got " + item.describe());
    item.check(std::find(out.begin(), out.end(), v) == out.end(), "duplicate value '" + v + "'");
    out.push_back(v);
  }
  return out;
}

std::string probability(double v) {
  return v >= 0.0 && v <= 1.0 ? "" : "a probability must lie in [0, 1], got " + fmt_number(v);
}
std::string non_negative(double v) { return v >= 0.0 ? "" : "must be >= 0, got " + fmt_number(v); }
std::string positive(double v) { return v > 0.0 ? "" : "must be > 0, got " + fmt_number(v); }

void parse_scenarios(const Field& top, const fs::path& spec_dir, SweepSpec& spec, std::vector<int>& sheep_counts) {
  for (const Field& f : top.require_non_null("scenarios").one_or_more()) {
    const std::string p = f.text();
    const fs::path resolved = resolve_scenario(p, spec_dir);
    f.check(!resolved.empty(), "no such file '" + p + "' (looked in the current directory, " + spec_dir.string() +
                                   " and " + spec_dir.parent_path().string() + ")");
    const Scenario s = load_scenario(resolved.string());  // throws ScenarioError naming that file
    f.check(std::find(spec.scenario_names.begin(), spec.scenario_names.end(), s.def.name) == spec.scenario_names.end(),
            "a second scenario named '" + s.def.name + "' (" + p + "): the run directories would collide");
    spec.scenarios.push_back(resolved.string());
    spec.scenario_names.push_back(s.def.name);
    spec.scenario_modes.push_back(to_string(s.def.simulation.mode));
    spec.scenario_strategies.push_back(s.def.dog_strategy);
    spec.scenario_max_times.push_back(s.def.simulation.max_time);
    sheep_counts.push_back(static_cast<int>(s.formation.ids.size()));
  }
}

std::vector<std::uint64_t> parse_seeds(const Field& top) {
  const auto f = top.optional_non_null("seeds");
  if (!f) return {1};
  std::vector<std::uint64_t> seeds;
  for (const Field& item : f->one_or_more()) {
    const std::uint64_t v = item.unsigned64();
    item.check(item.text().size() <= 19, "expected a non-negative integer below 10^19, got " + item.describe());
    item.check(std::find(seeds.begin(), seeds.end(), v) == seeds.end(), "duplicate value " + std::to_string(v));
    seeds.push_back(v);
  }
  return seeds;
}

void parse_link(const Field& top, const std::vector<int>& sheep_counts, SweepSpec& spec) {
  const auto f = top.optional_non_null("link");
  if (!f) return;
  f->check_keys({"from", "to"});
  for (const char* end : {"from", "to"}) {
    const auto e = f->optional_non_null(end);
    if (!e) continue;
    const std::string v = e->text();
    for (std::size_t k = 0; k < spec.scenarios.size(); ++k)
      e->check(known_process(v, sheep_counts[k], true),
               "unknown process '" + v + "' for scenario " + spec.scenario_names[k] +
                   " (any, world, sheepdog, sheep-1 .. sheep-" + std::to_string(sheep_counts[k]) + ")");
    (std::string(end) == "from" ? spec.link_from : spec.link_to) = v;
  }
}

/// The link rule's keys tell whether the fault plan knows `clock:` (the network model in simulated time).
bool plan_knows_clock() {
  const std::vector<const char*>& keys = file_keys("faults.links[]");
  return std::any_of(keys.begin(), keys.end(), [](const char* k) { return std::string(k) == "clock"; });
}

void parse_faults(const Field& top, SweepSpec& spec) {
  spec.loss = numbers(top, "loss", {0.0}, probability);
  spec.loss_model = names(top, "loss_model", {"bernoulli"}, {"bernoulli", "gilbert_elliott"});
  if (const auto f = top.optional_non_null("burst_length")) {
    spec.burst_length = f->number();
    f->check(spec.burst_length >= 1.0, "mean messages lost in a row must be >= 1, got " + fmt_number(spec.burst_length));
  }
  if (std::count(spec.loss_model.begin(), spec.loss_model.end(), "gilbert_elliott"))
    for (double l : spec.loss)
      top.require("loss").check(l < 1.0, "gilbert_elliott needs a mean loss below 1 (a bad state that never ends)");
  spec.delay_ms = numbers(top, "delay_ms", {0.0}, non_negative);
  spec.jitter_ms = numbers(top, "jitter_ms", {0.0}, non_negative);
  const double min_delay = *std::min_element(spec.delay_ms.begin(), spec.delay_ms.end());
  const double max_jitter = *std::max_element(spec.jitter_ms.begin(), spec.jitter_ms.end());
  if (max_jitter > min_delay)
    top.require("jitter_ms").fail("jitter_ms " + fmt_number(max_jitter) + " exceeds delay_ms " + fmt_number(min_delay) +
                                  " in some cell: a link's jitter must be <= its delay");
  spec.clock = names(top, "clock", {}, {"wall", "simulated"});
  if (std::count(spec.clock.begin(), spec.clock.end(), "simulated") && !plan_knows_clock())
    top.require("clock").fail("simulated: this herd's fault plans have no network model in simulated time");
}

void parse_run_axes(const Field& top, SweepSpec& spec) {
  spec.qos = names(top, "qos", {"reliable"}, {"reliable", "reliable_large", "best_effort"});
  spec.mode = names(top, "mode", {}, {"lockstep", "realtime"});
  spec.strategy = names(top, "strategy", {}, sheepdog_strategy_names());
  spec.max_time = numbers(top, "max_time", {}, positive);
  spec.seeds = parse_seeds(top);
  const bool realtime = std::count(spec.mode.begin(), spec.mode.end(), "realtime") ||
                        (spec.mode.empty() && std::count(spec.scenario_modes.begin(), spec.scenario_modes.end(), "realtime"));
  if (std::count(spec.clock.begin(), spec.clock.end(), "simulated") && realtime)
    top.require("clock").fail("simulated: links in simulated time need lockstep, and some cell runs in realtime");
  if (const auto f = top.optional_non_null("processes")) {
    spec.processes = f->text();
    f->check(spec.processes == "auto" || spec.processes == "always",
             "expected auto (in-process where the cell allows) or always, got " + f->describe());
  }
}

}  // namespace

void parse_sweep_overrides(const YAML::Node& root, const std::string& path, SweepSpec& spec);

SweepSpec load_sweep_spec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, "(file)", "cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const YAML::Node root = yaml_field::load_document(buffer.str(), path);
  const Field top(root, "", path);
  top.check(root.IsMap(), "expected a map holding the sweep, got " + top.describe());
  YAML::Node axes(YAML::NodeType::Map);  // the keys without a dot: scenario key paths are checked apart
  for (const auto& kv : root)
    if (!kv.first.IsScalar() || kv.first.Scalar().find('.') == std::string::npos) axes[kv.first] = kv.second;
  Field(axes, "", path).check_keys(kSpecKeys);

  SweepSpec spec;
  const Field name = top.require_non_null("name");
  spec.name = name.text();
  name.check(!spec.name.empty() && spec.name.find('/') == std::string::npos && spec.name != "." && spec.name != "..",
             "must be a non-empty name without '/', got " + name.describe());
  std::vector<int> sheep_counts;
  parse_scenarios(top, fs::absolute(fs::path(path)).parent_path(), spec, sheep_counts);
  parse_faults(top, spec);
  parse_run_axes(top, spec);
  parse_link(top, sheep_counts, spec);
  parse_sweep_overrides(root, path, spec);
  return spec;
}

int default_sweep_jobs() { return 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace herd::cli
