// herd run, step 3: the argv and the explicit environment of every process of the run.
#include "run_steps.hpp"

#include "herd/dds/topics.hpp"

#include <algorithm>

namespace herd::cli {

namespace fs = std::filesystem;

std::vector<std::string> child_environment(const std::vector<std::string>& base, const EnvChanges& changes) {
  std::vector<std::string> env;
  for (const std::string& v : base) {
    const std::string name = v.substr(0, v.find('='));
    if (!changes.count(name)) env.push_back(v);
  }
  for (const auto& [name, value] : changes)
    if (value) env.push_back(name + "=" + *value);
  return env;
}

std::vector<std::string> shared_args(const ValidRun& v, const Acquired& a, const std::string& qos) {
  std::vector<std::string> args{"--domain", std::to_string(a.lease.domain()), "--run-id", a.run_id};
  if (!a.keys.empty()) args.insert(args.end(), {"--keys", a.keys});
  args.insert(args.end(), {"--qos", qos, "--transport", v.transport.value});
  if (!a.fault_file.empty()) args.insert(args.end(), {"--faults", a.fault_file});
  return args;
}

namespace {

Child make_child(const std::string& name, std::vector<std::string> argv, std::string log_file, const ChildSetup& s) {
  argv.insert(argv.end(), s.shared_args.begin(), s.shared_args.end());
  return {name, std::move(argv), std::move(log_file), s.env};
}

std::vector<std::string> world_argv(const ValidRun& v, const Acquired& a, const ChildSetup& s) {
  const RunOptions& o = v.o;
  std::vector<std::string> argv{(s.bin / "herd-world").string(), "--scenario", a.scenario_file, "--out",
                                v.dir.string(), "--log-level", o.log_level, "--startup-timeout",
                                std::to_string(o.startup_timeout_s)};
  if (!o.mode.empty()) argv.insert(argv.end(), {"--mode", o.mode});
  if (!o.miss_policy.empty()) argv.insert(argv.end(), {"--miss-policy", o.miss_policy});
  if (v.resume) argv.push_back("--resume");
  return argv;
}

/// An agent's log: DIR/logs/NAME.log, or NAME.resumeK.log for the K-th resume (the logs of the
/// worlds before stay).
std::string agent_log(const ValidRun& v, const std::string& name) {
  const std::string suffix = v.resume ? ".resume" + std::to_string(v.resume->resumes + 1) : "";
  return (v.dir / "logs" / (name + suffix + ".log")).string();
}

}  // namespace

namespace {

/// The sheepdog and one sheep per id, as herd run starts them.
std::vector<Child> agents(const ValidRun& v, const ChildSetup& s) {
  std::vector<Child> agents{make_child("sheepdog",
                                       {(s.bin / "herd-sheepdog").string(), "--log-level", v.o.agent_log_level},
                                       agent_log(v, "sheepdog"), s)};
  for (int id : v.scenario.formation.ids) {
    const std::string name = dds::agent_name(id);
    agents.push_back(make_child(
        name, {(s.bin / "herd-sheep").string(), "--id", std::to_string(id), "--log-level", v.o.agent_log_level},
        agent_log(v, name), s));
  }
  return agents;
}

bool is_external(const ValidRun& v, const Child& c) {
  return std::find(v.o.external.begin(), v.o.external.end(), c.name) != v.o.external.end();
}

}  // namespace

std::vector<Child> build_children(const ValidRun& v, const Acquired& a, const ChildSetup& s) {
  std::vector<Child> children{make_child("world", world_argv(v, a, s), "", s)};
  for (Child& c : agents(v, s))
    if (!is_external(v, c)) children.push_back(std::move(c));
  return children;
}

std::vector<Child> external_agents(const ValidRun& v, const Acquired&, const ChildSetup& s) {
  std::vector<Child> external;
  for (Child& c : agents(v, s))
    if (is_external(v, c)) external.push_back(std::move(c));
  return external;
}

}  // namespace herd::cli
