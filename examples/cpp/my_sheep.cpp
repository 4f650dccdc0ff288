// A sheep written against the herd C++ SDK: the paper's leader, coleader and follower laws as
// one function from observation to velocity, composed from the library's law primitives
// (herd/laws.hpp), so that its arithmetic, and a lockstep trajectory, are herd-sheep's own.
#include <herd/agent.hpp>
#include <herd/laws.hpp>

namespace {

/// Where target `id` is in this observation; nullptr when the world did not send it.
const herd::Vec2* find_target(const herd::SheepObservation& obs, int id) {
  for (const auto& [target, position] : obs.targets)
    if (target == id) return &position;
  return nullptr;
}

herd::Vec2 my_law(const herd::SheepObservation& obs, const herd::SheepContext& me) {
  // psi: the push away from the sheepdog, seen only by a leader or coleader inside 2 R_F.
  const herd::Vec2 push = (obs.sheepdog && obs.c_F) ? herd::psi(*obs.c_F, *obs.sheepdog, me.params.eta)
                                                    : herd::Vec2::Zero().eval();
  std::vector<const herd::Vec2*> p;
  for (const herd::SheepTarget& t : me.targets) {
    p.push_back(find_target(obs, t.to));
    if (!p.back()) return herd::Vec2::Zero();  // a target out of sight: stand still
  }
  switch (me.targets.size()) {
    case 0:  // the leader: 2 degrees of freedom
      return herd::leader_velocity(push, me.v_max);
    case 1:  // a coleader (or first follower) keeps d_ij to its one target
      return herd::one_dof_velocity(obs.self, *p[0], me.targets[0].d, push, me.params.eps_d, me.v_max);
    default: {  // an ordinary follower goes to the point at d_ij and d_il from its two targets
      const herd::Vec2 target =
          herd::follower_target(*p[0], me.targets[0].d, *p[1], me.targets[1].d, me.side);
      return herd::follower_velocity(obs.self, target, me.params.eps_f, me.v_max);
    }
  }
}

}  // namespace

// The same flags as herd-sheep: --id N --domain D [--run-id R] [--transport udp] ...
int main(int argc, char** argv) { return herd::run_sheep(argc, argv, my_law, "my-sheep"); }
