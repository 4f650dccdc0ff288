// herd run, step 5: summary.json completed with what only the supervisor knows, the plot, the report.
#include "run_steps.hpp"

#include "paths.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/run_files.hpp"

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace herd::cli {

namespace fs = std::filesystem;

nlohmann::json read_summary_file(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return nlohmann::json::object();
  nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  return s.is_object() ? s : nlohmann::json::object();
}

namespace {

/// The world died before its summary: what its files show, and why it ended.
nlohmann::json summary_of_a_dead_world(const fs::path& dir, const std::string& failure) {
  try {
    nlohmann::json s = summary_from_files(dir.string(), failure);
    for (const auto& w : s.value("warnings", std::vector<std::string>{})) spdlog::warn("{}", w);
    return s;
  } catch (const std::exception& e) {
    spdlog::warn("no summary from the run files: {}", e.what());
    return nlohmann::json::object();
  }
}

/// Every process's peak RSS, CPU and context switches (every incarnation of each), herd's own
/// (the supervisor, and the discovery server when it runs one), and the cost per tick.
void add_usage(nlohmann::json& s, const Supervisor& sup, const Outcome& out) {
  const std::optional<Supervisor::Usage>& at_tick_start = out.at_tick_start;
  nlohmann::json processes = nlohmann::json::object();
  // The world measures an external agent's round trips and misses like any other's; its
  // usage is its own process's, which herd run cannot see: null, and said why.
  for (const std::string& name : out.external)
    processes[name] = {{"peak_rss_kb", nullptr}, {"cpu_s", nullptr}, {"context_switches", nullptr},
                       {"external", true}, {"ended", "not known: started outside herd run (--external)"}};
  double cpu_s = 0.0;
  long switches = 0;
  for (const auto& [name, c] : sup.children()) {
    processes[name] = {{"peak_rss_kb", c.peak_rss_kb}, {"cpu_s", c.cpu_s}, {"context_switches", c.context_switches},
                       {"ended", describe_status(c)}};
    if (c.starts > 1) processes[name]["starts"] = c.starts;
    cpu_s += c.cpu_s;
    switches += c.context_switches;
  }
  struct rusage self {};
  getrusage(RUSAGE_SELF, &self);
  processes["herd"] = {{"peak_rss_kb", self.ru_maxrss}, {"cpu_s", cpu_seconds(self)},
                       {"context_switches", self.ru_nvcsw + self.ru_nivcsw}};
  s["processes"] = processes;
  s["cpu_s"] = cpu_s + cpu_seconds(self);  // every process of the run, startup and shutdown included
  s["context_switches"] = switches + self.ru_nvcsw + self.ru_nivcsw;
  if (!out.external.empty()) s["external_agents"] = out.external;  // cpu_s and the rest leave them out
  if (!out.died_after_end.empty()) s["died_after_end"] = out.died_after_end;
  if (!out.ended_early.empty()) s["ended_early"] = out.ended_early;
  const double ticks = s.value("ticks", 0.0);
  if (at_tick_start && ticks > 0) {
    s["cpu_per_tick_ms"] = (s["cpu_s"].get<double>() - at_tick_start->cpu_s) / ticks * 1e3;
    s["context_switches_per_tick"] = (s["context_switches"].get<long>() - at_tick_start->context_switches) / ticks;
  }
}

/// One events.log line per agent that ended before the world announced the end. Written once the
/// world is done with events.log (it holds it open), at the run's last simulated time.
void report_ended_early(const fs::path& dir, const nlohmann::json& s, const Outcome& out) {
  if (out.ended_early.empty()) return;
  CheckedFile events((dir / "events.log").string(), "a");
  const double t = s.contains("sim_time_s") && s["sim_time_s"].is_number() ? s["sim_time_s"].get<double>() : 0.0;
  for (const std::string& e : out.ended_early)
    events.printf("t=%.2f herd run: %s, before the world announced the end of the run (summary.json ended_early)\n",
                  t, e.c_str());
  events.close();
}

}  // namespace

nlohmann::json complete_summary(const fs::path& dir, const Supervisor& sup, const Outcome& out) {
  nlohmann::json s = read_summary_file(dir);
  if (s.empty() && !out.failure.empty()) s = summary_of_a_dead_world(dir, out.failure);
  add_usage(s, sup, out);
  if (!out.failure.empty()) {
    s["failure"] = out.failure;
    s["exit_code"] = kExitRuntime;
    s["reached_goal"] = s.value("reached_goal", false);
    if (!s.contains("end_reason")) s["end_reason"] = out.failure;
  }
  if (out.code == kExitRuntime && !s.contains("end_reason"))
    s["end_reason"] = "the world failed before its summary (its log and events.log say why)";
  report_ended_early(dir, s, out);
  write_file_atomic((dir / "summary.json").string(), s.dump(2) + "\n");
  return s;
}

void print_summary(const nlohmann::json& s, const fs::path& dir) {
  auto num = [&s](const char* key) { return s.contains(key) && s[key].is_number() ? s[key].get<double>() : 0.0; };
  // An agent that left before the end is said at the top: the goal was reached without it.
  std::string early;
  for (const auto& e : s.value("ended_early", std::vector<std::string>{})) early += (early.empty() ? "" : ", ") + e;
  std::printf("\n== %s: %s%s ==\n", s.value("scenario", "?").c_str(), s.value("end_reason", "no summary").c_str(),
              early.empty() ? "" : "; an agent ended before the end");
  std::printf("reached goal      %s\n", s.value("reached_goal", false) ? "yes" : "no");
  if (!early.empty()) std::printf("ended early       %s (the world went on without it)\n", early.c_str());
  std::printf("simulated time    %.2f s  (wall %.2f s, real-time factor %.1f)\n", num("sim_time_s"),
              num("wall_time_s"), num("real_time_factor"));
  std::printf("path / c_F / dog  %.2f m / %.2f m / %.2f m\n", num("path_length_m"), num("cf_travel_m"),
              num("dog_travel_m"));
  std::printf("distortion        max %.4f  mean %.4f\n", num("max_distortion"), num("mean_distortion"));
  std::printf("contacts          %.0f  (min clearance %.3f m, min sheep distance %.3f m)\n", num("contacts"),
              num("min_clearance_m"), num("min_sheep_distance_m"));
  if (s.contains("rtt_us"))
    std::printf("round trip        p50 %.0f us  p99 %.0f us  max %.0f us  (missed commands: %.0f)\n",
                s["rtt_us"].value("p50", 0.0), s["rtt_us"].value("p99", 0.0), s["rtt_us"].value("max", 0.0),
                num("commands_missed"));
  std::printf("outputs           %s\n", dir.c_str());
  if (fs::exists(dir / "trajectory.png")) std::printf("plot              %s\n", (dir / "trajectory.png").c_str());
}

void draw_plot(const fs::path& dir) {
  const fs::path script = share_file("plot_run.py");
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  // An argument vector, never a shell: the directory is the user's (--out, the scenario's name).
  std::vector<std::string> args{python, script.string(), dir.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    spdlog::warn("the plot could not be drawn: cannot start {}: {}", python, std::strerror(err));
    return;
  }
  int status = 0;
  pid_t r = -1;
  while ((r = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  if (r < 0)
    spdlog::warn("the plot's process {} could not be waited for: {}", pid, std::strerror(errno));
  else if (!exited_cleanly(status))
    spdlog::warn("the plot could not be drawn: {} {} {} ended with {}", python, script.string(), dir.string(),
                 describe_status(status));
}

}  // namespace herd::cli
