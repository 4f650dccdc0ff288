// herd run, step 4: the watch loop over the run's processes, the fault plan and the tick start.
#include "run_steps.hpp"

#include "fault_scheduler.hpp"

#include "herd/dds/process.hpp"

#include <spdlog/spdlog.h>

#include <sys/wait.h>

#include <fstream>
#include <thread>

namespace herd::cli {

namespace {
// The lines the world writes to events.log as it starts ticking, and as a resumed world goes on
// (world/world_app.cpp).
constexpr const char* kTickZeroEvent = "all agents present; tick 0";
constexpr const char* kGoingOnEvent = "all agents present again; going on at tick ";
}  // namespace

bool TickStartWatch::is_tick_start(const std::string& line) {
  return line.find(kTickZeroEvent) != std::string::npos || line.find(kGoingOnEvent) != std::string::npos;
}

bool TickStartWatch::seen() {
  if (seen_) return true;
  std::ifstream in(path_, std::ios::binary);
  if (!in || !in.seekg(static_cast<std::streamoff>(offset_))) return false;
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  offset_ += chunk.size();
  partial_ += chunk;
  std::size_t start = 0;
  for (std::size_t end; (end = partial_.find('\n', start)) != std::string::npos; start = end + 1)
    if (is_tick_start(partial_.substr(start, end - start))) seen_ = true;
  partial_.erase(0, start);  // a line still being written waits for its end
  return seen_;
}

Verdict judge_exit(const Child& c, bool planned, bool world_restarts) {
  Verdict v;
  if (c.name == "world" && planned && world_restarts) {
    v.note = "the world ended as the fault plan says (" + describe_status(c.status) +
             "); it goes on from its checkpoint";
  } else if (c.name == "world") {
    v.world_done = true;
    v.code = WIFEXITED(c.status) ? WEXITSTATUS(c.status) : kExitRuntime;
    if (!WIFEXITED(c.status)) v.failure = "the world died: " + describe_status(c.status);
  } else if (planned && !exited_cleanly(c.status)) {
    v.note = c.name + " ended as the fault plan says: " + describe_status(c.status);
  } else if (!exited_cleanly(c.status)) {
    // Status 0 is an agent that saw the world's end announcement before the world exited.
    v.failure = c.name + " died: " + describe_status(c.status);
  }
  return v;
}

namespace {

/// One pass over the children that ended; true when the loop is over.
bool judge_ended(Supervisor& sup, FaultScheduler* faults, Outcome& out) {
  for (const Child& c : sup.reap()) {
    const bool planned = faults && faults->planned_death(c.name);
    const Verdict v = judge_exit(c, planned, faults != nullptr);
    if (!v.note.empty()) spdlog::info("{}", v.note);
    if (v.world_done) {
      out.code = v.code;
      if (out.failure.empty()) out.failure = v.failure;
      return true;
    }
    if (!v.failure.empty() && out.failure.empty()) {
      out.failure = v.failure;
      spdlog::error("{}", out.failure);
    }
  }
  return !out.failure.empty();
}

}  // namespace

/// Watches until the world ends, a process dies unplanned, or a signal stops the run.
Outcome monitor(Supervisor& sup, FaultScheduler* faults, TickStartWatch& tick_start) {
  Outcome out;
  while (true) {
    const bool faults_ahead = faults && faults->poll(sup);
    if (!out.at_tick_start && tick_start.seen()) out.at_tick_start = sup.usage_now();
    if (stop_requested()) {
      out.failure = "stopped by a signal";
      spdlog::warn("stopping every process");
      break;
    }
    if (judge_ended(sup, faults, out)) break;
    // Faults act on the simulated clock, which runs fast in lockstep: look often while any is ahead.
    std::this_thread::sleep_for(std::chrono::milliseconds(faults_ahead ? 1 : 20));
  }
  if (!out.failure.empty()) out.code = kExitRuntime;
  return out;
}

}  // namespace herd::cli
