// `herd sweep SPEC.yaml --out DIR`: one `herd run` per cell of the spec's grid, jobs at a time.
#include "sweep.hpp"

#include "domain_lock.hpp"
#include "paths.hpp"
#include "run_steps.hpp"
#include "supervisor.hpp"

#include "herd/checkpoint.hpp"
#include "herd/run_files.hpp"
#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/scenario.hpp"
#include "herd/yaml_field.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;


// ------------------------------------------------------------------------------------------------
// The spec file, read as strictly as the scenario loader reads a scenario.

using yaml_field::Field;
using yaml_field::fmt;

// Figures in results.csv, the progress line and spec errors carry 10 significant digits.
std::string fmt_number(double x) { return fmt(x, 10); }

// ------------------------------------------------------------------------------------------------
// Cells, outcomes, results.csv

struct Cell : SweepCell {
  std::string scenario_path;  ///< resolved path
  std::string scenario_name;  ///< the scenario's name:
  std::vector<std::string> axes;  ///< sweep_axis_values()
  bool in_process = false;
  int domain = 0;
  fs::path dir;
};

std::string describe_cell(const Cell& c) { return c.name; }

// The numeric figures of summary.json that go into results.csv, by dotted path.
const std::vector<std::string>& figure_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{"sim_time_s",      "wall_time_s",     "real_time_factor", "ticks",
                               "path_length_m",   "cf_travel_m",     "dog_travel_m",     "max_distortion",
                               "mean_distortion", "contacts",        "min_clearance_m",  "min_sheep_distance_m",
                               "commands_missed", "commands_late"};
    for (const char* group : {"rtt_us", "tick_rtt_us"})
      for (const char* k : {"p50", "p95", "p99", "max", "samples"}) c.push_back(std::string(group) + "." + k);
    for (const char* k : {"sent", "received", "lost", "late", "loss_ratio"}) c.push_back(std::string("links.command.") + k);
    for (const char* k : {"sent", "received", "lost", "loss_ratio"}) c.push_back(std::string("links.observation.") + k);
    return c;
  }();
  return columns;
}

const nlohmann::json* at_path(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* node = &j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_cell(const nlohmann::json* v) {
  if (!v) return "";
  if (v->is_boolean()) return v->get<bool>() ? "1" : "0";
  if (v->is_number_integer() || v->is_number_unsigned()) return v->dump();
  if (v->is_number_float()) {
    const double x = v->get<double>();
    return std::isfinite(x) ? fmt_number(x) : "";
  }
  return "";
}

/// Today's columns first, in their order; the axes beyond scenario, loss, qos and seed after them.
std::string csv_header(const SweepSpec& spec) {
  std::string h = "scenario,loss,qos,seed,exit_code,reached_goal";
  for (const std::string& c : figure_columns()) h += "," + c;
  h += ",run_wall_s,jobs,trajectory_fnv1a,domain,end_reason,run_dir";
  for (const std::string& c : sweep_axis_columns(spec)) h += "," + csv_cell(c);
  return h + ",run_kind";
}

struct Outcome {
  int exit_code = kExitRuntime;  ///< herd run's status; 128 + signal when killed
  bool started = false;
  double wall_s = 0.0;           ///< measured here: the whole herd run, startup included
  nlohmann::json summary = nlohmann::json::object();
  std::string problem;           ///< why it could not start
};

/// FNV-1a of a run's trajectory.csv: equal hashes, equal trajectories, without opening the files.
/// A last line without its line end (a world killed while writing it) is left out, with a warning.
std::string trajectory_hash(const fs::path& dir) {
  const fs::path file = dir / "trajectory.csv";
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::vector<std::string> warnings;
  const std::string text = without_torn_last_line(
      std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), file.string(), warnings);
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const std::uint64_t h = text_hash(text);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string csv_row(const Cell& c, const Outcome& o, int jobs) {
  std::string r = csv_cell(c.scenario_name) + "," + fmt(c.loss) + "," + c.qos + "," + std::to_string(c.seed) +
                  "," + std::to_string(o.exit_code) + ",";
  const nlohmann::json* reached = at_path(o.summary, "reached_goal");
  if (reached && reached->is_boolean())
    r += reached->get<bool>() ? "1" : "0";
  else if (o.exit_code == kExitGoalReached || o.exit_code == kExitNotReached)
    r += o.exit_code == kExitGoalReached ? "1" : "0";
  else
    r += "0";
  for (const std::string& col : figure_columns()) r += "," + number_cell(at_path(o.summary, col));
  std::string reason = o.summary.value("end_reason", "");
  if (o.summary.contains("failure") && o.summary["failure"].is_string()) reason = o.summary["failure"].get<std::string>();
  if (!o.problem.empty()) reason = o.problem;
  r += "," + fmt_number(o.wall_s) + "," + std::to_string(jobs) + "," + trajectory_hash(c.dir) + "," +
       (c.domain >= 0 ? std::to_string(c.domain) : std::string()) + "," + csv_cell(reason) + "," +
       csv_cell((fs::path("runs") / c.name).string());
  for (const std::string& v : c.axes) r += "," + csv_cell(v);
  return r + "," + (c.in_process ? "in-process" : "processes");
}

/// The first error a failed run logged ("[world] [error] ..." or "error: ..."), for its row.
std::string first_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    std::size_t at = line.find("] [error] ");
    if (at != std::string::npos) {
      const std::size_t open = line.rfind('[', at);
      return line.substr(open == std::string::npos ? 0 : open).substr(0, 240);
    }
    if (line.rfind("error: ", 0) == 0) return line.substr(0, 240);
  }
  return "";
}

std::string outcome_text(const Outcome& o) {
  const nlohmann::json* t = at_path(o.summary, "sim_time_s");
  const std::string sim = t && t->is_number() ? " " + fmt_number(std::round(t->get<double>() * 10) / 10) + " s" : "";
  if (o.exit_code == kExitGoalReached) return "goal" + sim;
  if (o.exit_code == kExitNotReached) return "not reached (" + o.summary.value("end_reason", "?") + ")" + sim;
  std::string why = o.problem;
  if (why.empty() && o.summary.contains("failure") && o.summary["failure"].is_string())
    why = o.summary["failure"].get<std::string>();
  return "FAILED, exit " + std::to_string(o.exit_code) + (why.empty() ? "" : " (" + why + ")");
}

std::string fmt_duration(double s) {
  const long n = std::lround(std::max(0.0, s));
  char buf[32];
  if (n >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", n / 3600, (n / 60) % 60);
  else if (n >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", n / 60, n % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", n);
  return buf;
}

// ------------------------------------------------------------------------------------------------
// The progress bar on stderr: redrawn in place on a terminal, one line per finished run otherwise.

class Progress {
 public:
  Progress(std::size_t total, int jobs) : total_(total), jobs_(jobs), tty_(isatty(STDERR_FILENO) == 1) {}

  void started(std::size_t index) { running_[index] = Clock::now(); }

  void finished(std::size_t index, double wall_s, const std::string& last) {
    running_.erase(index);
    ++done_;
    wall_sum_ += wall_s;
    last_ = last;
    draw(true);
  }

  void message(const std::string& text) {
    if (tty_ && drawn_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s\n", text.c_str());
    if (tty_ && drawn_) draw(false);
  }

  /// Redraws at most once a second (terminal only), so the time left counts down.
  void tick() {
    if (!tty_ || Clock::now() - last_draw_ < std::chrono::seconds(1)) return;
    draw(false);
  }

  void close() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  void draw(bool finished_one) {
    if (!tty_ && !finished_one) return;
    constexpr int kWidth = 30;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '=');
    if (filled < kWidth) bar += '>' + std::string(static_cast<std::size_t>(kWidth - filled - 1), ' ');
    const std::size_t left = total_ - done_;
    std::string eta = "time left unknown yet";
    if (done_ > 0) {
      const double mean = wall_sum_ / static_cast<double>(done_);
      double remaining = mean * static_cast<double>(left - running_.size());
      for (const auto& [index, since] : running_)
        remaining += std::max(0.0, mean - std::chrono::duration<double>(Clock::now() - since).count());
      eta = "~" + fmt_duration(remaining / std::max(1, jobs_)) + " left";
    }
    std::string line = "[" + bar + "] " + std::to_string(done_) + "/" + std::to_string(total_) + " runs, " +
                       std::to_string(left) + " left, " + eta;
    if (!last_.empty()) line += " (last: " + last_ + ")";
    struct winsize ws {};
    if (tty_ && ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 10 && line.size() >= ws.ws_col)
      line = line.substr(0, ws.ws_col - 4) + "...";  // a wrapped line would defeat the \r redraw
    if (tty_)
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
    else
      std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_draw_ = Clock::now();
  }

  std::size_t total_;
  int jobs_;
  bool tty_;
  bool drawn_ = false;
  std::size_t done_ = 0;
  double wall_sum_ = 0.0;
  std::string last_;
  std::map<std::size_t, Clock::time_point> running_;
  Clock::time_point last_draw_{};
};


/// Runs argv to its end (output inherited); false if it could not run or failed, or on a stop signal.
bool run_plot(const std::vector<std::string>& argv) {
  Supervisor sup;
  try {
    sup.start({"plot", argv, "", {}});
  } catch (const std::exception&) {
    return false;
  }
  while (sup.any_running()) {
    if (stop_requested()) {
      sup.stop_all(2000);
      return false;
    }
    sup.reap();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return exited_cleanly(sup.children().at("plot").status);
}

}  // namespace

// ------------------------------------------------------------------------------------------------

namespace {

std::vector<Cell> make_cells(const SweepSpec& spec, const fs::path& dir) {
  std::vector<Cell> cells;
  for (SweepCell& sc : sweep_cells(spec)) {
    Cell c;
    static_cast<SweepCell&>(c) = std::move(sc);
    c.scenario_path = spec.scenarios[c.scenario];
    c.scenario_name = spec.scenario_names[c.scenario];
    c.axes = sweep_axis_values(spec, c);
    c.in_process = sweep_cell_in_process(spec, c);
    c.dir = dir / "runs" / c.name;
    cells.push_back(std::move(c));
  }
  return cells;
}

/// The lossiest and slowest runs take longest (reliable at 50 % loss: minutes): started first, they
/// no longer leave one job running alone at the end. The files keep the cells' order.
std::vector<std::size_t> run_order(const std::vector<Cell>& cells, int jobs) {
  std::vector<std::size_t> order(cells.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (jobs > 1)
    std::stable_sort(order.begin(), order.end(),
                     [&cells](std::size_t a, std::size_t b) {
                       return std::make_pair(cells[a].loss, cells[a].delay_ms) > std::make_pair(cells[b].loss, cells[b].delay_ms);
                     });
  return order;
}

/// The cells of one sweep, run `jobs` at a time, each as its own `herd run`.
class SweepRun {
 public:
  SweepRun(const SweepSpec& spec, const SweepOptions& o, const fs::path& dir, int jobs)
      : spec_(spec), o_(o), dir_(dir), jobs_(jobs), cells_(make_cells(spec, dir)),
        order_(run_order(cells_, jobs)), progress_(cells_.size(), jobs),
        results_((dir / "results.csv").string(), "w") {
    results_.puts(csv_header(spec) + "\n");
    results_.flush();
  }

  std::size_t size() const { return cells_.size(); }
  std::size_t in_process_cells() const {
    return static_cast<std::size_t>(std::count_if(cells_.begin(), cells_.end(), [](const Cell& c) { return c.in_process; }));
  }
  /// Runs every cell; false when a signal stopped the sweep.
  bool run();
  /// results.csv in the cells' order (runs end out of order), checked.
  void finish_results();
  std::size_t goals = 0, misses = 0, failures = 0;

 private:
  void start_next();
  void ended(const Child& child);
  void record(const Cell& c, const Outcome& out);

  const SweepSpec& spec_;
  const SweepOptions& o_;
  fs::path dir_;
  int jobs_;
  std::vector<Cell> cells_;
  std::vector<std::size_t> order_;
  Progress progress_;
  CheckedFile results_;
  Supervisor sup_;
  std::map<std::string, std::pair<std::size_t, Clock::time_point>> running_;  // child name -> cell, start
  std::size_t next_ = 0;
  std::set<int> domains_in_use_;
  std::vector<std::pair<std::size_t, std::string>> rows_;  // cell index, CSV row
};

void SweepRun::record(const Cell& c, const Outcome& out) {
  rows_.emplace_back(c.index, csv_row(c, out, jobs_));
  results_.puts(rows_.back().second + "\n");
  results_.flush();  // on disk at once: a killed sweep keeps its rows
  if (out.exit_code == kExitGoalReached)
    ++goals;
  else if (out.exit_code == kExitNotReached)
    ++misses;
  else
    ++failures;
  if (out.summary.contains("qos") && out.summary["qos"].is_string() && out.summary["qos"].get<std::string>() != c.qos)
    progress_.message("warning: " + c.name + ": summary.json says qos " + out.summary["qos"].get<std::string>());
  progress_.finished(c.index, out.wall_s, describe_cell(c) + ": " + outcome_text(out));
}

/// `herd run` for one cell: in-process where the cell allows, else processes with the cell's fault plan.
std::vector<std::string> cell_argv(const Cell& c, const std::string& scenario, const fs::path& faults) {
  std::vector<std::string> argv{(exe_dir() / "herd").string(), "run", scenario, "--out", c.dir.string(),
                                "--no-plot", "--log-level", "warn"};
  if (!c.strategy.empty()) argv.insert(argv.end(), {"--strategy", c.strategy});
  if (c.in_process && sweep_cell_fault_free(c)) {
    argv.push_back("--in-process");
    return argv;
  }
  if (c.in_process) {  // links in simulated time: the plan and the QoS set decide what arrives when
    argv.insert(argv.end(), {"--in-process", "--qos", c.qos, "--faults", faults.string()});
    return argv;
  }
  if (!c.mode.empty()) argv.insert(argv.end(), {"--mode", c.mode});
  // Discovery and hellos cross the same lossy links: at 50 % loss they can take longer than herd
  // run's default 30 s.
  argv.insert(argv.end(), {"--domain", std::to_string(c.domain), "--qos", c.qos, "--faults", faults.string(),
                           "--agent-log-level", "warn", "--startup-timeout", "120"});
  return argv;
}

/// The cell's directory, its fault plan and, when it changes scenario values, its scenario file.
/// Returns the scenario file to run. Throws WriteError.
std::string prepare_cell(const SweepSpec& spec, const Cell& c) {
  std::error_code e;
  fs::remove_all(c.dir, e);  // a stale summary.json from an earlier sweep must not be read as this run's
  fs::create_directories(c.dir, e);
  if (e) throw WriteError(c.dir.string(), e.message());
  write_file_atomic((c.dir / "faults.yaml").string(), sweep_fault_yaml(spec, c));
  const std::optional<std::string> text = sweep_cell_scenario(spec, c);
  if (!text) return c.scenario_path;
  const fs::path file = c.dir / "cell_scenario.yaml";  // herd run writes its own copy as scenario.yaml
  write_file_atomic(file.string(), *text);
  return file.string();
}

void SweepRun::start_next() {
  Cell& c = cells_[order_[next_++]];
  // The lowest domain no running cell holds: runs started out of order never share one.
  for (c.domain = o_.domain_base; domains_in_use_.count(c.domain); ++c.domain) {
  }
  if (c.in_process) c.domain = -1;  // no DDS: no domain held
  Outcome out;
  std::string scenario;
  try {
    scenario = prepare_cell(spec_, c);
  } catch (const std::exception& e) {  // WriteError, or a scenario that stopped being readable
    out.problem = std::string("cannot prepare the run: ") + e.what();
    return record(c, out);
  }
  try {
    sup_.start({c.name, cell_argv(c, scenario, c.dir / "faults.yaml"), (c.dir / "herd.log").string(), {}});
  } catch (const std::exception& ex) {
    out.problem = std::string("could not start herd run: ") + ex.what();
    return record(c, out);
  }
  running_[c.name] = {c.index, Clock::now()};
  if (!c.in_process) domains_in_use_.insert(c.domain);
  progress_.started(c.index);
}

void SweepRun::ended(const Child& child) {
  const auto it = running_.find(child.name);
  if (it == running_.end()) return;
  const Cell& c = cells_[it->second.first];
  Outcome out;
  out.started = true;
  out.wall_s = std::chrono::duration<double>(Clock::now() - it->second.second).count();
  out.exit_code = exit_code_of(child.status);
  if (out.exit_code == 127) out.problem = "could not start herd run (see " + (c.dir / "herd.log").string() + ")";
  out.summary = read_summary_file(c.dir);
  if (out.exit_code != kExitGoalReached && out.exit_code != kExitNotReached && out.problem.empty() &&
      !(out.summary.contains("failure") && out.summary["failure"].is_string()))
    out.problem = first_error(c.dir / "herd.log");
  running_.erase(it);
  domains_in_use_.erase(c.domain);
  record(c, out);
}

bool SweepRun::run() {
  while (!stop_requested()) {
    while (running_.size() < static_cast<std::size_t>(jobs_) && next_ < cells_.size()) start_next();
    if (running_.empty() && next_ >= cells_.size()) {
      progress_.close();
      return true;
    }
    for (const Child& child : sup_.reap()) {
      if (stop_requested()) break;  // a Ctrl-C reaches the child's process group too: no result
      ended(child);
    }
    progress_.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  progress_.message("herd sweep: stopped by a signal; stopping the current run" +
                    std::string(running_.size() == 1 ? "" : "s"));
  sup_.stop_all(15000);  // herd run stops its own children and writes its summary on SIGTERM
  progress_.close();
  return false;
}

void SweepRun::finish_results() {
  results_.close();
  if (jobs_ <= 1) return;
  std::sort(rows_.begin(), rows_.end());
  std::string text = csv_header(spec_) + "\n";
  for (const auto& [index, row] : rows_) text += row + "\n";
  write_file_atomic((dir_ / "results.csv").string(), text);
}

/// table.md and the plots, by plot_sweep.py; a warning when they cannot be drawn.
void draw_sweep(const fs::path& dir) {
  const fs::path script = share_file("plot_sweep.py");
  std::vector<std::string> plot_cmd{"/usr/bin/python3", script.string(), dir.string()};
  if (!fs::exists(plot_cmd[0])) plot_cmd = {"/usr/bin/env", "python3", script.string(), dir.string()};
  if (!fs::exists(script) || !run_plot(plot_cmd))
    std::fprintf(stderr, "warning: the sweep's table and plots could not be drawn (%s %s)\n", script.c_str(),
                 dir.c_str());
  else
    std::fprintf(stderr, "table             %s\n", (dir / "table.md").c_str());
}

/// The sweep directory with its runs/ and a copy of the spec. Throws WriteError.
fs::path make_sweep_dir(const SweepOptions& o, const SweepSpec& spec) {
  const fs::path dir = o.out_dir.empty() ? fs::path(default_out_dir(spec.name)) : fs::path(o.out_dir);
  std::error_code ec;
  fs::create_directories(dir / "runs", ec);
  if (ec) throw WriteError((dir / "runs").string(), ec.message());
  copy_file_checked(o.spec, (dir / "spec.yaml").string());
  return dir;
}

int run_sweep(const SweepOptions& o, const SweepSpec& spec, int jobs) {
  const fs::path dir = make_sweep_dir(o, spec);
  SweepRun run(spec, o, dir, jobs);
  const std::size_t local = run.in_process_cells();
  std::fprintf(stderr, "herd sweep %s: %zu runs (%zu in-process, %zu with processes), %d at a time, domains %d..%d; "
               "outputs in %s\n",
               spec.name.c_str(), run.size(), local, run.size() - local, jobs, o.domain_base,
               o.domain_base + std::min(jobs, static_cast<int>(run.size())) - 1, dir.c_str());
  const bool complete = run.run();
  run.finish_results();
  const std::size_t ran = run.goals + run.misses + run.failures;
  std::fprintf(stderr, "herd sweep %s: %zu of %zu runs: %zu reached the goal, %zu did not, %zu failed\n",
               spec.name.c_str(), ran, run.size(), run.goals, run.misses, run.failures);
  std::fprintf(stderr, "results           %s\n", (dir / "results.csv").c_str());
  if (!complete) {
    std::fprintf(stderr, "herd sweep: stopped before the end; results.csv holds the %zu finished runs\n", ran);
    return kExitRuntime;
  }
  draw_sweep(dir);
  return run.failures == 0 ? 0 : kExitRuntime;
}

}  // namespace

int sweep(const SweepOptions& o) {
  install_stop_signals();
  SweepSpec spec;
  try {
    spec = load_sweep_spec(o.spec);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  if (o.domain_base < 0 || o.domain_base > kMaxDomain || o.jobs < 0) {
    std::fprintf(stderr, "error: --domain-base must lie in [0, %d] and --jobs be >= 1\n", kMaxDomain);
    return kExitBadInput;
  }
  const int jobs = std::min(o.jobs == 0 ? default_sweep_jobs() : o.jobs, kMaxDomain + 1 - o.domain_base);
  try {
    return run_sweep(o, spec, jobs);
  } catch (const std::exception& e) {  // a write that failed (WriteError names the file), or worse
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntime;
  }
}

}  // namespace herd::cli
