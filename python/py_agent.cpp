// The agent a Python law drives: joins a run through AgentSession, turns each observation into a
// Python object, and the law's answer into the command. DDS waits run without the GIL; the
// callback takes it. A law that raises ends the agent (exit 3) instead of answering on.
#include "py_herd.hpp"

#include "herd/dds/agent_session.hpp"
#include "herd/dds/convert.hpp"
#include "herd/dds/fault_transport.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <pybind11/stl.h>

#include <atomic>

namespace herd::py {

namespace {

/// One tick's observation, built once under the GIL: its attributes are ready Python objects.
struct Observation {
  std::uint64_t tick = 0, seq = 0;
  double t = 0.0;
  pb::object self, neighbours, sheepdog, c_F;
  Phase resume_phase = Phase::Positioning;
  std::uint32_t resume_waypoint = 1;
};

Observation make_observation(const msg::Observation& o) {
  Observation out;
  out.tick = o.tick();
  out.seq = o.seq();
  out.t = o.t();
  out.self = point(dds::from_msg(o.self()));
  pb::list neighbours;
  for (const auto& n : o.neighbours()) neighbours.append(pb::make_tuple(n.id(), point(dds::from_msg(n.position()))));
  out.neighbours = neighbours;
  // p_s and c_F come together: to a leader or coleader inside 2 R_F, and always to the sheepdog.
  const bool sees = o.sees_sheepdog();
  out.sheepdog = sees ? pb::object(point(dds::from_msg(o.sheepdog()))) : pb::object(pb::none());
  out.c_F = sees ? pb::object(point(dds::from_msg(o.c_F()))) : pb::object(pb::none());
  out.resume_phase = dds::from_msg(o.resume_phase());
  out.resume_waypoint = o.resume_waypoint();
  return out;
}

Phase to_phase(const pb::handle& value) {
  if (pb::isinstance<Phase>(value)) return value.cast<Phase>();
  throw pb::type_error("the sheepdog's phase: expected a herd.Phase, got " +
                       pb::str(pb::type::of(value)).cast<std::string>());
}

/// The law's answer into the command: a velocity for a sheep; (velocity, phase, waypoint) for
/// the sheepdog. Throws pb::type_error saying what was expected.
void fill_command(const pb::object& answer, int id, msg::Command& cmd) {
  if (id != kSheepdogId) {
    cmd.velocity(dds::to_msg(to_vec2(answer, "the law's velocity")));
    return;
  }
  if (!pb::isinstance<pb::tuple>(answer) || pb::len(answer) != 3)
    throw pb::type_error("the sheepdog's law must return (velocity, phase, waypoint)");
  const pb::tuple t = answer.cast<pb::tuple>();
  cmd.velocity(dds::to_msg(to_vec2(t[0], "the sheepdog's velocity")));
  cmd.phase(dds::to_msg(to_phase(t[1])));
  cmd.waypoint(t[2].cast<std::uint32_t>());
}

class Agent {
 public:
  Agent(std::unique_ptr<dds::AgentSession> session, int id)
      : session_(std::move(session)), scenario_(std::make_shared<Scenario>(session_->scenario())), id_(id) {}
  // DDS callbacks take the GIL: the participant must be closed without holding it.
  ~Agent() {
    pb::gil_scoped_release release;
    session_.reset();
  }

  ScenarioView scenario() const { return {scenario_, id_}; }
  std::string run_id() const { return run_id_or_throw(); }
  int run(pb::object law);

 private:
  std::string run_id_or_throw() const {
    if (!session_) throw std::runtime_error("this agent has left its run");
    return session_->run_id();
  }
  void answer(const msg::Observation& o, msg::Command& cmd);
  void fail(std::uint64_t tick, const std::string& message);

  std::unique_ptr<dds::AgentSession> session_;
  std::shared_ptr<const Scenario> scenario_;
  int id_;
  pb::object law_;
  std::atomic<bool> failed_{false};
};

void Agent::fail(std::uint64_t tick, const std::string& message) {
  spdlog::error("the law failed at tick {}, leaving the run (exit 3): {}", tick, message.substr(0, message.find('\n')));
  failed_ = true;
  session_->leave();
}

void Agent::answer(const msg::Observation& o, msg::Command& cmd) {
  if (failed_) return;  // the session sends nothing once it has left
  pb::gil_scoped_acquire gil;
  try {
    fill_command(law_(make_observation(o)), id_, cmd);
  } catch (pb::error_already_set& e) {
    const std::string what = e.what();
    e.restore();
    PyErr_Print();  // the traceback, on stderr
    fail(o.tick(), what);
  } catch (const std::exception& e) {
    fail(o.tick(), e.what());
  }
}

int Agent::run(pb::object law) {
  if (!session_) throw std::runtime_error("this agent has already run: join again for another run");
  if (!PyCallable_Check(law.ptr())) throw pb::type_error("Agent.run: the law must be callable (observation -> velocity)");
  law_ = std::move(law);
  session_->start([this](const msg::Observation& o, msg::Command& cmd) { answer(o, cmd); });
  int status = kExitRuntime;
  {
    pb::gil_scoped_release release;
    status = session_->serve();
    session_.reset();  // no callback after this: law_ may go
  }
  return failed_ ? kExitRuntime : status;
}

struct JoinOptions {
  int id = 0;
  std::optional<int> domain;
  std::string run_id, qos, transport, keys, faults, discovery, static_endpoints, hub, log_level = "info";
  double wait_s = 60.0;
};

std::unique_ptr<Agent> join(const JoinOptions& j) {
  CommonOptions common;
  common.domain = j.domain;
  common.run_id = j.run_id;
  common.qos = j.qos;
  common.transport = j.transport;
  common.keys = j.keys;
  common.faults = j.faults;
  common.discovery = j.discovery;
  common.static_endpoints = j.static_endpoints;
  common.hub = j.hub;
  common.log_level = j.log_level;
  const std::string name = dds::agent_name(j.id);
  setup_logging(name, common.log_level);
  install_stop_signals();  // Ctrl-C and SIGTERM end serve() as they end herd-sheep
  dds::install_partition_signals();
  const int domain = resolve_domain(common);
  const dds::NodeOptions options = resolve_node_options(common, name);
  std::unique_ptr<dds::AgentSession> session;
  {
    pb::gil_scoped_release release;
    session = dds::AgentSession::join(domain, j.id, options, common.run_id,
                                      std::chrono::milliseconds(long(j.wait_s * 1000)));
  }
  return std::make_unique<Agent>(std::move(session), j.id);
}

void bind_observation(pb::module_& m) {
  pb::enum_<Phase>(m, "Phase", "the sheepdog's guidance phase")
      .value("POSITIONING", Phase::Positioning)
      .value("PUSHING", Phase::Pushing)
      .value("DONE", Phase::Done)
      .value("STALLED", Phase::Stalled)
      .value("BLOCKED", Phase::Blocked);
  pb::class_<Observation>(m, "Observation", "what the world lets this agent see at one tick")
      .def_readonly("tick", &Observation::tick)
      .def_readonly("seq", &Observation::seq)
      .def_readonly("t", &Observation::t, "simulated time, seconds")
      .def_readonly("self", &Observation::self, "own position (x, y), metres")
      .def_readonly("neighbours", &Observation::neighbours,
                    "[(id, (x, y))]: a sheep's targets it may sense; for the sheepdog every sheep")
      .def_readonly("sheepdog", &Observation::sheepdog, "p_s (x, y), or None when not sensed")
      .def_readonly("c_F", &Observation::c_F, "the centroid (x, y), sent together with p_s, else None")
      .def_readonly("resume_phase", &Observation::resume_phase, "sheepdog: the phase the world last heard")
      .def_readonly("resume_waypoint", &Observation::resume_waypoint, "sheepdog: the waypoint the world last heard");
}

}  // namespace

void bind_agent(pb::module_& m) {
  pb::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  pb::register_exception<dds::DdsError>(m, "DdsError", PyExc_RuntimeError);
  bind_observation(m);
  pb::class_<Agent>(m, "Agent", "one sheep or the sheepdog in a run: herd.join(...) makes one")
      .def_property_readonly("scenario", &Agent::scenario)
      .def_property_readonly("run_id", &Agent::run_id)
      .def("run", &Agent::run, pb::arg("law"),
           "Calls law(observation) for every tick until the world ends the run; returns the exit status "
           "(0 run ended, 3 the world vanished or the law raised)");
  m.def("join", [](int id, std::optional<int> domain, std::string run_id, double wait, std::string qos,
                   std::string transport, std::string keys, std::string faults, std::string discovery,
                   std::string static_endpoints, std::string log_level, std::string hub) {
    return join({id, domain, run_id, qos, transport, keys, faults, discovery, static_endpoints, hub, log_level, wait});
  }, pb::arg("id"), pb::arg("domain") = pb::none(), pb::arg("run_id") = "", pb::arg("wait") = 60.0,
        pb::arg("qos") = "", pb::arg("transport") = "", pb::arg("keys") = "", pb::arg("faults") = "",
        pb::arg("discovery") = "", pb::arg("static_endpoints") = "", pb::arg("log_level") = "info",
        pb::arg("hub") = "",
        "Joins the run on `domain` (else $HERD_DOMAIN, else 0) as sheep `id` (0: the sheepdog); "
        "blocks until the world's scenario arrives, at most `wait` seconds");
}

}  // namespace herd::py
