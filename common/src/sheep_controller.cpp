// One sheep's law, chosen by its role: turns its observation into a velocity command.
#include "herd/sheep_controller.hpp"

namespace herd {

SheepController::SheepController(const Formation& formation, int id, const ControlParams& params,
                                 double v_max)
    : id_(id), role_(formation.role_of(id)), params_(params), v_max_(v_max) {
  for (const Edge& e : formation.out_edges(id)) targets_.push_back({e.to, e.d});
  if (targets_.size() == 2) {
    const Vec2& p_i = formation.shape[formation.index_of(id)];
    const Vec2& p_j = formation.shape[formation.index_of(targets_[0].id)];
    const Vec2& p_l = formation.shape[formation.index_of(targets_[1].id)];
    side_ = cross(p_l - p_j, p_i - p_j) >= 0.0 ? 1 : -1;
  }
}

Vec2 SheepController::command(const SheepObservation& obs) const {
  const Vec2 push = (obs.sheepdog && obs.c_F) ? psi(*obs.c_F, *obs.sheepdog, params_.eta)
                                              : Vec2::Zero().eval();
  auto position_of = [&obs](int id) -> const Vec2* {
    for (const auto& [tid, p] : obs.targets)
      if (tid == id) return &p;
    return nullptr;
  };
  std::vector<const Vec2*> p;
  for (const Target& t : targets_) {
    p.push_back(position_of(t.id));
    if (!p.back()) return Vec2::Zero();
  }
  switch (targets_.size()) {
    case 0:
      return leader_velocity(push, v_max_);
    case 1:
      return one_dof_velocity(obs.self, *p[0], targets_[0].d, push, params_.eps_d, v_max_);
    default: {
      const Vec2 target = follower_target(*p[0], targets_[0].d, *p[1], targets_[1].d, side_);
      return follower_velocity(obs.self, target, params_.eps_f, v_max_);
    }
  }
}

}  // namespace herd
