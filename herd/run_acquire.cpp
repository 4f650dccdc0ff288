// herd run, step 2: the domain lease, the run id, the keys and the run directory's own files.
#include "run_steps.hpp"

#include "keys.hpp"

#include "herd/dds/process.hpp"
#include "herd/file_io.hpp"
#include "herd/run_files.hpp"

#include <filesystem>
#include <system_error>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {

/// --domain, else $HERD_DOMAIN, else a free one (domain_lock.hpp): this run's alone while it lasts.
DomainLease lease(const ValidRun& v, const RunEnvironment& env) {
  std::optional<int> requested = v.o.domain;
  try {
    if (!requested && env.domain_set) requested = resolve_domain(CommonOptions{});
    return lease_domain(requested);
  } catch (const DomainBusy& e) {
    throw RunError(kExitRuntime, e.what());
  } catch (const LockDirUnsafe& e) {
    throw RunError(kExitRuntime, e.what());
  } catch (const std::invalid_argument& e) {
    throw RunError(kExitBadInput, e.what());
  }
}

}  // namespace

Acquired acquire(const ValidRun& v, const RunEnvironment& env) {
  std::error_code ec;
  fs::create_directories(v.dir / "logs", ec);
  if (ec) throw RunError(kExitRuntime, "cannot create " + (v.dir / "logs").string() + ": " + ec.message());
  Acquired a;
  a.lease = lease(v, env);
  a.run_id = v.resume ? v.resume->run_id : new_run_id();
  if (v.secure) {
    try {
      a.keys = run_keystore(v.scenario, v.o.keys, v.dir.string());
    } catch (const std::exception& e) {
      throw RunError(kExitRuntime, e.what());
    }
  }
  // The scenario as the world reads it, for herd run --resume RUN_DIR (whose checkpoint holds the
  // hash of these bytes) and for a world that a fault plan restarts.
  a.scenario_file = (v.dir / "scenario.yaml").string();
  if (!v.resume || !fs::exists(a.scenario_file)) write_file_atomic(a.scenario_file, v.scenario_text);
  if (v.plan) {
    a.fault_file = (v.dir / "fault_plan.yaml").string();  // the plan in force; never the input file itself
    write_file_atomic(a.fault_file, to_yaml(*v.plan));
  }
  return a;
}

}  // namespace herd::cli
