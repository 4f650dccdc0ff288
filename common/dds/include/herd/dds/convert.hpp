// Conversions between the IDL messages and the core library's plain types.
#pragma once

#include "herd/sheep_controller.hpp"
#include "herd/world_model.hpp"

#include "herd.h"

namespace herd::dds {

msg::Vec2 to_msg(const Vec2& v);
Vec2 from_msg(const msg::Vec2& v);

/// Fills the sensing part of an observation for sheep `id` (tick and stamps are the caller's).
void fill_sheep_observation(const SheepObservation& obs, msg::Observation& out);
/// The sheepdog sees everything: every sheep, itself and c_F.
void fill_sheepdog_observation(const WorldModel& world, msg::Observation& out);

SheepObservation sheep_observation(const msg::Observation& in);

}  // namespace herd::dds
