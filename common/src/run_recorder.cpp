// The files of a run directory: plan.json, trajectory.csv, events.log, summary.json.
#include "herd/run_recorder.hpp"

#include "herd/file_io.hpp"
#include "herd/plan_json.hpp"
#include "herd/scenario.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace herd {

namespace fs = std::filesystem;

RunRecorder::RunRecorder(const std::string& dir, const Scenario& scenario) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create the run directory " + dir_ + ": " + ec.message());
  write_file_atomic((fs::path(dir_) / "plan.json").string(), plan_json(scenario).dump(2) + "\n");
  trajectory_ = CheckedFile((fs::path(dir_) / "trajectory.csv").string(), "w");
  events_ = CheckedFile((fs::path(dir_) / "events.log").string(), "w");
  latency_ = CheckedFile((fs::path(dir_) / "latency.csv").string(), "w");
  latency_.puts("tick,agent,rtt_us,agent_us,status\n");
  trajectory_.puts("t,cf_x,cf_y,dog_x,dog_y,phase,waypoint");
  for (int id : scenario.formation.ids) trajectory_.printf(",s%d_x,s%d_y", id, id);
  trajectory_.puts("\n");
}

namespace {
// Cuts `p` back to `bytes` and opens it to append; the complete lines cut, and the text of the
// last of them.
CheckedFile cut_and_append(const fs::path& p, std::uint64_t bytes, std::uint64_t* lines_cut, std::string* last_cut) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) throw ScenarioError(p.string(), "(file)", "missing: cannot resume this run directory");
  if (size < bytes)
    throw ScenarioError(p.string(), "(size)", std::to_string(size) + " bytes, fewer than the " + std::to_string(bytes) +
                                                  " the checkpoint counted: not the files of this checkpoint");
  if (lines_cut) {
    std::ifstream in(p, std::ios::binary);
    in.seekg(std::streamoff(bytes));
    std::string line;
    *lines_cut = 0;
    // Only lines with their end count: a torn last line is no row.
    while (std::getline(in, line))
      if (!in.eof()) {
        ++*lines_cut;
        *last_cut = line;
      }
  }
  fs::resize_file(p, bytes, ec);
  if (ec) throw WriteError(p.string(), "cannot cut back to the checkpoint: " + ec.message());
  return CheckedFile(p.string(), "a");
}
}  // namespace

RunRecorder::RunRecorder(const std::string& dir, const Offsets& at) : dir_(dir), rows_(at.rows) {
  const fs::path d(dir_);
  if (!fs::exists(d / "plan.json")) throw ScenarioError((d / "plan.json").string(), "(file)", "missing: not a run directory");
  std::string last;
  trajectory_ = cut_and_append(d / "trajectory.csv", at.trajectory_bytes, &rows_cut_, &last);
  if (rows_cut_ > 0) cut_until_t_ = std::strtod(last.c_str(), nullptr);
  latency_ = cut_and_append(d / "latency.csv", at.latency_bytes, nullptr, nullptr);
  events_ = CheckedFile((d / "events.log").string(), "a");
}

RunRecorder::Offsets RunRecorder::offsets() {
  return {static_cast<std::uint64_t>(trajectory_.tell()), static_cast<std::uint64_t>(latency_.tell()), rows_};
}

void RunRecorder::event(double t, const std::string& text) {
  events_.printf("t=%.2f %s\n", t, text.c_str());
  events_.flush();
}

void RunRecorder::row(const WorldModel& world, Phase phase, std::size_t waypoint) {
  const Vec2 cf = world.c_F(), dog = world.position(kSheepdogId);
  trajectory_.printf("%.4f,%.6f,%.6f,%.6f,%.6f,%s,%zu", world.t(), cf.x(), cf.y(), dog.x(), dog.y(),
                     to_string(phase), waypoint);
  for (int id = 1; id <= world.sheep_count(); ++id)
    trajectory_.printf(",%.6f,%.6f", world.position(id).x(), world.position(id).y());
  trajectory_.puts("\n");
  // A bounded loss if the world is killed: at most the last 100 rows.
  if (++rows_ % 100 == 0) {
    trajectory_.flush();
    latency_.flush();
  }
}

void RunRecorder::latency(std::uint64_t tick, const std::string& agent, double rtt_us, double agent_us,
                          const char* status) {
  if (rtt_us < 0)
    latency_.printf("%llu,%s,,,%s\n", static_cast<unsigned long long>(tick), agent.c_str(), status);
  else
    latency_.printf("%llu,%s,%.1f,%.2f,%s\n", static_cast<unsigned long long>(tick), agent.c_str(), rtt_us, agent_us,
                    status);
}

void RunRecorder::age(std::uint64_t tick, const std::string& agent, double observation_ms, double command_ms) {
  if (!ages_.is_open()) {
    ages_ = CheckedFile((fs::path(dir_) / "ages.csv").string(), "w");
    ages_.puts("tick,agent,observation_age_ms,command_age_ms\n");
  }
  ages_.printf("%llu,%s,%.3f,%.3f\n", static_cast<unsigned long long>(tick), agent.c_str(), observation_ms, command_ms);
}

void RunRecorder::summary(const nlohmann::json& summary) {
  write_file_atomic((fs::path(dir_) / "summary.json").string(), summary.dump(2) + "\n");
}

void RunRecorder::flush() {
  trajectory_.flush();
  events_.flush();
  latency_.flush();
  if (ages_.is_open()) ages_.flush();
}

void RunRecorder::close() {
  trajectory_.close();
  events_.close();
  latency_.close();
  if (ages_.is_open()) ages_.close();
}

}  // namespace herd
