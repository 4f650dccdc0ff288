// Conversions between the IDL messages and the core library's plain types.
#pragma once

#include "herd/sheep_controller.hpp"
#include "herd/sheepdog_controller.hpp"
#include "herd/world_model.hpp"

#include "herd.h"

#include <optional>

namespace herd::dds {

msg::Vec2 to_msg(const Vec2& v);
Vec2 from_msg(const msg::Vec2& v);

/// Fills the sensing part of an observation for sheep `id` (tick and stamps are the caller's).
void fill_sheep_observation(const SheepObservation& obs, msg::Observation& out);
/// The sheepdog sees everything: every sheep, itself and c_F.
void fill_sheepdog_observation(const WorldModel& world, msg::Observation& out);

SheepObservation sheep_observation(const msg::Observation& in);

/// The sheepdog's phase on the wire and in the core library (the same order).
msg::Phase to_msg(herd::Phase p);
/// A phase the world does not know: nullopt (a command that carries one is rejected).
std::optional<herd::Phase> phase_from_msg(msg::Phase p);
/// As phase_from_msg, for a phase that comes from the world; throws std::invalid_argument for
/// one this herd does not know.
herd::Phase from_msg(msg::Phase p);

/// "crash", "restart", "partition", "heal": the words of fault plans, events.log and summary.json.
const char* to_string(msg::FaultKind k);
/// Throws std::invalid_argument for a word that is no fault kind.
msg::FaultKind fault_kind(const std::string& word);

}  // namespace herd::dds
