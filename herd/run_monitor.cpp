// herd run, step 4: the watch loop over the run's processes, the fault plan and the world's
// announcements.
#include "run_steps.hpp"

#include "fault_scheduler.hpp"

#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <sys/wait.h>

#include <thread>

namespace herd::cli {

Verdict judge_exit(const Child& c, bool planned, bool world_restarts, const std::optional<AnnouncedEnd>& announced) {
  Verdict v;
  if (c.name == "world" && planned && world_restarts) {
    v.note = "the world ended as the fault plan says (" + describe_status(c) +
             "); it goes on from its checkpoint";
  } else if (c.name == "world") {
    v.world_done = true;
    v.code = WIFEXITED(c.status) ? WEXITSTATUS(c.status) : kExitRuntime;
    if (!WIFEXITED(c.status) && announced)
      v.failure = "the world died after it announced its end (" + announced->reason + ", exit status " +
                  std::to_string(announced->exit_code) + "): " + describe_status(c);
    else if (!WIFEXITED(c.status))
      v.failure = "the world died: " + describe_status(c);
    else if (announced && v.code != announced->exit_code)
      v.failure = "the world announced its end with exit status " + std::to_string(announced->exit_code) + " (" +
                  announced->reason + ") but exited with " + std::to_string(v.code);
  } else if (planned && !exited_cleanly(c.status)) {
    v.note = c.name + " ended as the fault plan says: " + describe_status(c);
  } else if (!exited_cleanly(c.status) && announced) {
    // The run is over and its outputs are the world's: an agent that dies as it leaves (Fast DDS
    // 2.9.1 can abort while it removes the world's participant) takes nothing from them.
    v.after_end = c.name + ": " + describe_status(c);
  } else if (!announced) {
    // Before the end, any status: the world goes on without it (it marks it lost), and the run's
    // outputs say so. A status other than 0 fails the run as well. (Status 0 after the
    // announcement is an agent that saw the end.)
    v.ended_early = c.name + ": " + describe_status(c);
    if (!exited_cleanly(c.status)) v.failure = c.name + " died: " + describe_status(c);
  }
  return v;
}

namespace {

/// One pass over the children that ended; true when the loop is over.
bool judge_ended(Supervisor& sup, FaultScheduler* faults, const RunAnnouncements& world, Outcome& out) {
  for (const Child& c : sup.reap()) {
    const bool planned = faults && faults->planned_death(c.name);
    const Verdict v = judge_exit(c, planned, faults != nullptr, world.ended());
    if (!v.note.empty()) spdlog::info("{}", v.note);
    if (!v.ended_early.empty()) {
      if (v.failure.empty())
        spdlog::warn("{} before the world announced the end of the run; the world goes on without it "
                     "(summary.json ended_early)", v.ended_early);
      out.ended_early.push_back(v.ended_early);
    }
    if (!v.after_end.empty()) {
      spdlog::warn("{} after the world announced the end of the run; the outputs are complete "
                   "(summary.json died_after_end; docs/troubleshooting.md)", v.after_end);
      out.died_after_end.push_back(v.after_end);
    }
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

Outcome monitor(Supervisor& sup, FaultScheduler* faults, const RunAnnouncements& world) {
  Outcome out;
  bool told_end = false;
  while (true) {
    if (const auto end = world.ended(); end && !told_end) {
      spdlog::info("the world announced the end of the run: {} (exit status {})", end->reason, end->exit_code);
      told_end = true;
    }
    const bool faults_ahead = faults && faults->poll(sup);
    if (!out.at_tick_start && world.ticking()) out.at_tick_start = sup.usage_now();
    if (stop_requested()) {
      out.failure = "stopped by a signal";
      spdlog::warn("stopping every process");
      break;
    }
    if (judge_ended(sup, faults, world, out)) break;
    // Faults act on the simulated clock, which runs fast in lockstep: look often while any is ahead.
    std::this_thread::sleep_for(std::chrono::milliseconds(faults_ahead ? 1 : 20));
  }
  if (!out.failure.empty()) out.code = kExitRuntime;
  return out;
}

}  // namespace herd::cli
