// Conversions between the IDL messages and the core library's plain types.
#include "herd/dds/convert.hpp"

#include <stdexcept>
#include <string>

namespace herd::dds {

msg::Vec2 to_msg(const Vec2& v) {
  msg::Vec2 m;
  m.x(v.x());
  m.y(v.y());
  return m;
}

Vec2 from_msg(const msg::Vec2& v) { return {v.x(), v.y()}; }

namespace {
msg::Neighbour neighbour(int id, const Vec2& p) {
  msg::Neighbour n;
  n.id(id);
  n.position(to_msg(p));
  return n;
}
}  // namespace

void fill_sheep_observation(const SheepObservation& obs, msg::Observation& out) {
  out.self(to_msg(obs.self));
  out.neighbours().clear();
  for (const auto& [id, p] : obs.targets) out.neighbours().push_back(neighbour(id, p));
  out.sees_sheepdog(obs.sheepdog.has_value());
  out.sheepdog(to_msg(obs.sheepdog.value_or(Vec2::Zero())));
  out.c_F(to_msg(obs.c_F.value_or(Vec2::Zero())));
}

void fill_sheepdog_observation(const WorldModel& world, msg::Observation& out) {
  out.self(to_msg(world.position(kSheepdogId)));
  out.neighbours().clear();
  for (int id = 1; id <= world.sheep_count(); ++id)
    out.neighbours().push_back(neighbour(id, world.position(id)));
  out.sees_sheepdog(true);
  out.sheepdog(to_msg(world.position(kSheepdogId)));
  out.c_F(to_msg(world.c_F()));
}

SheepObservation sheep_observation(const msg::Observation& in) {
  SheepObservation obs;
  obs.self = from_msg(in.self());
  for (const msg::Neighbour& n : in.neighbours()) obs.targets.emplace_back(n.id(), from_msg(n.position()));
  if (in.sees_sheepdog()) {
    obs.sheepdog = from_msg(in.sheepdog());
    obs.c_F = from_msg(in.c_F());
  }
  return obs;
}

msg::Phase to_msg(herd::Phase p) { return static_cast<msg::Phase>(static_cast<int>(p)); }

std::optional<herd::Phase> phase_from_msg(msg::Phase p) {
  const int k = static_cast<int>(p);
  if (k < 0 || k > static_cast<int>(herd::Phase::Blocked)) return std::nullopt;
  return static_cast<herd::Phase>(k);
}

herd::Phase from_msg(msg::Phase p) {
  if (const auto phase = phase_from_msg(p)) return *phase;
  throw std::invalid_argument("a phase this herd does not know (" + std::to_string(static_cast<int>(p)) + ")");
}

const char* to_string(msg::FaultKind k) {
  switch (k) {
    case msg::FAULT_CRASH: return "crash";
    case msg::FAULT_RESTART: return "restart";
    case msg::FAULT_PARTITION: return "partition";
    case msg::FAULT_HEAL: return "heal";
  }
  return "?";
}

msg::FaultKind fault_kind(const std::string& word) {
  for (msg::FaultKind k : {msg::FAULT_CRASH, msg::FAULT_RESTART, msg::FAULT_PARTITION, msg::FAULT_HEAL})
    if (word == to_string(k)) return k;
  throw std::invalid_argument("no fault kind '" + word + "' (crash, restart, partition, heal)");
}

}  // namespace herd::dds
