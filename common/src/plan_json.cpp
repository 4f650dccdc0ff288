// The sheepdog's plan as JSON (what `herd plan` prints and plan.json holds).
#include "herd/plan_json.hpp"

namespace herd {

nlohmann::json to_json(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

namespace {
nlohmann::json centres(const GridMap& map, const std::vector<CellIndex>& cells) {
  auto out = nlohmann::json::array();
  for (const CellIndex& c : cells) out.push_back(to_json(map.centre(c)));
  return out;
}
nlohmann::json rect_json(const Rect& r) { return nlohmann::json::array({r.x, r.y, r.l, r.w}); }
}  // namespace

nlohmann::json plan_json(const Scenario& s) {
  nlohmann::json j;
  j["scenario"] = s.def.name;
  j["R_F"] = s.formation.R_F;
  j["eps"] = s.eps;
  j["structure"] = to_string(s.formation.structure);
  j["start"] = to_json(s.c_F0);
  j["goal"] = to_json(s.def.goal);
  j["path"] = centres(s.map, s.plan.path);
  j["path_length_m"] = s.plan.path_length_m;
  j["waypoints"] = centres(s.map, s.plan.waypoints);
  auto edges = nlohmann::json::array();
  for (const Edge& e : s.formation.edges) edges.push_back({e.from, e.to});
  j["edges"] = edges;
  j["arena"] = rect_json(s.def.arena);
  auto obstacles = nlohmann::json::array();
  for (const Rect& r : s.def.obstacles) obstacles.push_back(rect_json(r));
  j["obstacles"] = obstacles;
  return j;
}

}  // namespace herd
