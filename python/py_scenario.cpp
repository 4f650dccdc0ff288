// The scenario as a Python law sees it: its own role and targets, the gains, and for the
// sheepdog the map, the goal and the planned path; plus the planner helpers (A*, waypoints).
#include "py_herd.hpp"

#include "herd/local_run.hpp"

#include <pybind11/stl.h>

#include <cmath>

namespace herd::py {

Vec2 to_vec2(const pb::handle& value, const char* what) {
  // Any sequence of two numbers: a tuple, a list or a numpy array (no numpy header needed).
  if (!pb::isinstance<pb::sequence>(value) && !pb::hasattr(value, "__getitem__"))
    throw pb::type_error(std::string(what) + ": expected (x, y), got " + pb::str(pb::type::of(value)).cast<std::string>());
  if (pb::len(value) != 2)
    throw pb::type_error(std::string(what) + ": expected two numbers (x, y), got " + std::to_string(pb::len(value)));
  return {pb::float_(value[pb::int_(0)]).cast<double>(), pb::float_(value[pb::int_(1)]).cast<double>()};
}

namespace {

pb::list cell_list(const std::vector<CellIndex>& cells) {
  pb::list out;
  for (const CellIndex& c : cells) out.append(pb::make_tuple(c.i, c.j));
  return out;
}

std::vector<CellIndex> cells_of(const std::vector<std::pair<int, int>>& cells) {
  std::vector<CellIndex> out;
  for (const auto& [i, j] : cells) out.push_back({i, j});
  return out;
}

pb::tuple rect(const Rect& r) { return pb::make_tuple(r.x, r.y, r.l, r.w); }

void bind_map(pb::module_& m) {
  pb::class_<GridMap>(m, "Map", "The 0.1 m grid map: white cells are free for the formation's centre")
      .def_property_readonly("nx", &GridMap::nx)
      .def_property_readonly("ny", &GridMap::ny)
      .def_property_readonly("eps", &GridMap::eps, "margin, metres")
      .def_property_readonly("arena", [](const GridMap& g) { return rect(g.arena()); }, "(x, y, length, width)")
      .def_property_readonly("obstacles", [](const GridMap& g) {
        pb::list out;
        for (const Rect& r : g.obstacles()) out.append(rect(r));
        return out;
      })
      .def("is_blocked", [](const GridMap& g, const pb::object& p) { return g.is_blocked(to_vec2(p, "is_blocked")); },
           "outside the arena or inside an obstacle")
      .def("clearance", [](const GridMap& g, const pb::object& p) { return g.clearance(to_vec2(p, "clearance")); })
      .def("is_white", [](const GridMap& g, int i, int j) { return g.is_white({i, j}); })
      .def("centre", [](const GridMap& g, int i, int j) { return point(g.centre({i, j})); })
      .def("cell_of", [](const GridMap& g, const pb::object& p) -> pb::object {
        const auto c = g.cell_of(to_vec2(p, "cell_of"));
        return c ? pb::object(pb::make_tuple(c->i, c->j)) : pb::object(pb::none());
      });
  m.def("astar", [](const GridMap& g, std::pair<int, int> start, std::pair<int, int> goal) {
    return cell_list(astar(g, {start.first, start.second}, {goal.first, goal.second}));
  }, "optimal 8-connected path of white cells (i, j), start and goal included");
  m.def("make_waypoints", [](const GridMap& g, const std::vector<std::pair<int, int>>& path) {
    return cell_list(make_waypoints(g, cells_of(path)));
  }, "the waypoint loop over an A* path: the cells the sheepdog pushes the centre through");
}

void bind_control(pb::module_& m) {
  pb::class_<ControlParams>(m, "Control", "the gains and tolerances of the scenario's control: section")
      .def_readonly("eta", &ControlParams::eta)
      .def_readonly("eta_bar", &ControlParams::eta_bar)
      .def_readonly("eps_d", &ControlParams::eps_d)
      .def_readonly("eps_f", &ControlParams::eps_f)
      .def_readonly("tol_position", &ControlParams::tol_position)
      .def_readonly("tol_waypoint", &ControlParams::tol_waypoint);
}

const Scenario& sc(const ScenarioView& v) { return *v.scenario; }

void bind_formation(pb::class_<ScenarioView>& c) {
  c.def_property_readonly("id", [](const ScenarioView& v) { return v.id; })
      .def_property_readonly("name", [](const ScenarioView& v) { return sc(v).def.name; })
      .def_property_readonly("source", [](const ScenarioView& v) { return sc(v).def.source; })
      .def_property_readonly("role", [](const ScenarioView& v) -> std::string {
        return v.id == kSheepdogId ? "sheepdog" : to_string(sc(v).formation.role_of(v.id));
      }, "leader, first follower, coleader, follower, or sheepdog")
      .def_property_readonly("targets", [](const ScenarioView& v) {
        pb::list out;  // this sheep's out-edges: (j, d_ij), in the order the scenario gives them
        for (const Edge& e : sc(v).formation.out_edges(v.id)) out.append(pb::make_tuple(e.to, e.d));
        return out;
      })
      .def_property_readonly("max_speed", [](const ScenarioView& v) {
        return v.id == kSheepdogId ? sc(v).def.dog_speed : sc(v).def.max_speed_of(v.id);
      }, "this agent's speed limit, m/s (the sheepdog's is its gain k)")
      .def_property_readonly("control", [](const ScenarioView& v) { return sc(v).def.control; })
      .def_property_readonly("R_F", [](const ScenarioView& v) { return sc(v).formation.R_F; })
      .def_property_readonly("sheep", [](const ScenarioView& v) { return sc(v).formation.ids; })
      .def_property_readonly("shape", [](const ScenarioView& v) {
        pb::dict out;  // id -> desired (initial) position
        const Formation& f = sc(v).formation;
        for (std::size_t k = 0; k < f.ids.size(); ++k) out[pb::int_(f.ids[k])] = point(f.shape[k]);
        return out;
      })
      .def_property_readonly("edges", [](const ScenarioView& v) {
        pb::list out;
        for (const Edge& e : sc(v).formation.edges) out.append(pb::make_tuple(e.from, e.to, e.d));
        return out;
      }, "(i, j, d_ij): sheep i keeps distance d_ij to sheep j")
      .def_property_readonly("dt", [](const ScenarioView& v) { return sc(v).def.simulation.dt; })
      .def_property_readonly("max_time", [](const ScenarioView& v) { return sc(v).def.simulation.max_time; });
}

void bind_sheepdog_part(pb::class_<ScenarioView>& c) {
  c.def_property_readonly("goal", [](const ScenarioView& v) { return point(sc(v).def.goal); }, "c_FF")
      .def_property_readonly("c_F0", [](const ScenarioView& v) { return point(sc(v).c_F0); })
      .def_property_readonly("eps", [](const ScenarioView& v) { return sc(v).eps; })
      .def_property_readonly("map", [](const ScenarioView& v) -> const GridMap& { return sc(v).map; },
                             pb::return_value_policy::reference_internal)
      .def_property_readonly("path", [](const ScenarioView& v) { return cell_list(sc(v).plan.path); })
      .def_property_readonly("path_length", [](const ScenarioView& v) { return sc(v).plan.path_length_m; })
      .def_property_readonly("waypoints", [](const ScenarioView& v) {
        pb::list out;  // centres, start first, as herd's own sheepdog is given them
        for (const Vec2& w : sheepdog_config(sc(v)).waypoints) out.append(point(w));
        return out;
      })
      .def_property_readonly("stall_after_s", [](const ScenarioView&) { return SheepdogConfig{}.stall_after_s; })
      .def_property_readonly("strategy", [](const ScenarioView& v) { return sc(v).def.dog_strategy; })
      .def_property_readonly("law", [](const ScenarioView& v) { return sc(v).def.sheep_law; });
}

}  // namespace

void bind_scenario(pb::module_& m) {
  bind_map(m);
  bind_control(m);
  pb::class_<ScenarioView> c(m, "Scenario", "the run's scenario, as one agent sees it");
  bind_formation(c);
  bind_sheepdog_part(c);
}

}  // namespace herd::py
