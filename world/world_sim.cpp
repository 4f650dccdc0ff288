// One lockstep tick of the world with its links in simulated time: each observation of this
// tick's state sets off through the model, each agent is sent the newest one that reached it,
// its answer sets off back, and the engine applies the newest command arrived by this tick. The
// world waits only for the answers to what it sent, so the run goes at the DDS round trip.
#include "world_app.hpp"

#include "herd/dds/process.hpp"

namespace herd::world {

std::vector<bool> WorldApp::show_simulated() {
  std::vector<std::optional<DelayLine<msg::Observation>::Taken>> due(agents_);
  std::vector<bool> waiting(agents_, false);
  const std::vector<bool> up = ledger_.up();
  for (int id = 0; id < agents_; ++id) {
    if (!up[id]) continue;
    fill_observation(id);
    if (const auto at = engine_.observation_arrival(id)) sim_observations_[id].send(tick(), *at, observation_);
    due[id] = sim_observations_[id].take(tick());
    waiting[id] = due[id].has_value();
  }
  inbox_.expect(tick(), waiting);
  wall_.tick_sent_ns = now_ns();
  for (int id = 0; id < agents_; ++id) {
    if (!due[id]) continue;
    msg::Observation& o = due[id]->payload;
    o.tick(tick());  // the tick it is sent at, which the answer names; t stays that of its state
    o.seq(ledger_.next_observation(id));
    o.world_sent_ns(now_ns());
    shown_state_tick_[id] = due[id]->sent;
    if (sent(writers_.observation[id]->write(o), *writers_.observation[id], "observation")) ledger_.observation_sent(id);
  }
  return waiting;
}

void WorldApp::collect_simulated() {
  settle_arrivals(show_simulated());
  for (int id : engine_.apply_arrived(ledger_.up())) reject(id, "that is not finite");
}

}  // namespace herd::world
