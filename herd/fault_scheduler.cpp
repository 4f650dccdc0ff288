// The supervisor's side of a fault plan: on the world's simulated clock it kills and restarts
// processes and cuts them off (partitions), and tells the world what it did.
#include "fault_scheduler.hpp"

#include "herd/dds/convert.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include <signal.h>

#include <algorithm>

namespace herd::cli {

namespace {
// How long after the world's restart an agent that gave up on it is still started again: an agent
// waits 5 s for a vanished world (agent_session.cpp), the new one needs some to start.
constexpr auto kReviveGrace = std::chrono::seconds(10);
constexpr const char* kWorld = "world";
}  // namespace

FaultScheduler::FaultScheduler(const FaultPlan& plan, RunParticipant& herd, std::map<std::string, Child> templates,
                               std::string run_id, double start_t)
    : templates_(std::move(templates)), herd_(herd), run_id_(std::move(run_id)) {
  for (const CrashFault& c : plan.crashes) {
    if (c.process == kWorld) {
      actions_.push_back({c.at, c.process, "crash", c.restart_after.value_or(1.0)});
      continue;
    }
    actions_.push_back({c.at, c.process, "crash"});
    if (c.restart_after) actions_.push_back({c.at + *c.restart_after, c.process, "restart"});
  }
  for (const PartitionFault& p : plan.partitions)
    for (const std::string& name : p.processes) {
      actions_.push_back({p.from, name, "partition"});
      actions_.push_back({p.to, name, "heal"});
    }
  std::stable_sort(actions_.begin(), actions_.end(), [](const Action& a, const Action& b) { return a.at < b.at; });
  while (next_ < actions_.size() && actions_[next_].at <= start_t) ++next_;
  notices_ = &herd_.node().writer<msg::FaultNoticePubSubType>(dds::kFaultNoticeTopic, dds::kNoticeWriter);
}

void FaultScheduler::notify(const Action& a) {
  msg::FaultNotice n;
  n.run_id(run_id_);
  n.process(a.process);
  n.kind(dds::fault_kind(a.kind));
  n.t(clock());
  if (!notices_->write(n)) spdlog::warn("DDS refused the fault notice for {} ({})", a.process, notices_->last_failure());
}

bool FaultScheduler::planned_death(const std::string& name) const {
  if (killed_.count(name)) return true;
  return name != kWorld && (world_restart_at_ || WallClock::now() < revive_until_);
}

Child FaultScheduler::again(const std::string& name) {
  Child c = templates_.at(name);
  const int n = ++restarts_[name];
  if (!c.log_file.empty())
    c.log_file = c.log_file.substr(0, c.log_file.size() - 4) + ".restart" + std::to_string(n) + ".log";
  return c;
}

void FaultScheduler::restart_world(Supervisor& sup) {
  Child world = again(kWorld);
  world.argv.push_back("--resume");
  sup.wait_ended(kWorld, 2000);
  sup.start(world);
  killed_.erase(kWorld);
  world_restart_at_.reset();
  revive_until_ = WallClock::now() + kReviveGrace;
  spdlog::info("fault: restart world from its last checkpoint (herd-world --resume)");
  notify({clock(), kWorld, "restart"});
}

void FaultScheduler::revive_agents(Supervisor& sup) {
  if (!world_restart_at_ && WallClock::now() >= revive_until_) return;
  for (const auto& [name, c] : sup.children()) {
    if (name == kWorld || c.running || killed_.count(name)) continue;
    if (exited_cleanly(c.status)) continue;  // it saw the end of the run
    spdlog::info("{} gave up on the world while it was down: starting it again", name);
    sup.start(again(name));
    break;  // children() changed under the loop
  }
}

bool FaultScheduler::poll(Supervisor& sup) {
  if (world_restart_at_ && WallClock::now() >= *world_restart_at_) restart_world(sup);
  // Agents started again only once the new world is there: before, they would wait for it too.
  if (!world_restart_at_) revive_agents(sup);
  const double t = clock();
  while (next_ < actions_.size() && t >= actions_[next_].at) {
    const Action& a = actions_[next_++];
    const auto& children = sup.children();
    const auto it = children.find(a.process);
    if (it == children.end()) {
      spdlog::warn("fault plan: no process named {}", a.process);
      continue;
    }
    const Child& c = it->second;
    spdlog::info("t={:.2f} fault: {} {}", t, a.kind, a.process);
    if (a.kind == "crash" && a.process == kWorld) {
      if (!c.running) continue;  // the run is over
      killed_.insert(a.process);
      kill(c.pid, SIGKILL);
      // Its clock died with it: the restart is on the wall clock, from what was last heard.
      world_restart_at_ = WallClock::now() + std::chrono::milliseconds(long(a.restart_after * 1000));
      spdlog::info("t={:.2f} the world is down; herd run starts it again in {:.1f} s of wall time", t, a.restart_after);
    } else if (a.kind == "crash" && c.running) {
      killed_.insert(a.process);
      kill(c.pid, SIGKILL);
    } else if (a.kind == "restart") {
      if (c.running) continue;  // a resumed run started it already
      sup.wait_ended(a.process, 2000);  // the killed process must be reaped before its name is reused
      sup.start(again(a.process));
      killed_.erase(a.process);
    } else if (a.kind == "partition" && c.running) {
      kill(c.pid, SIGUSR1);
    } else if (a.kind == "heal" && c.running) {
      kill(c.pid, SIGUSR2);
    }
    notify(a);
  }
  return next_ < actions_.size() || world_restart_at_.has_value();
}

}  // namespace herd::cli
