// Geometry of the `routed` sheepdog: free space for the dog, pushing points, the dog's own A*.
#pragma once

#include "herd/grid_map.hpp"
#include "herd/routed_field.hpp"

#include <optional>
#include <vector>

namespace herd {

/// The parameters of `routed` (docs/strategies.md derives each default).
struct RoutedParams {
  double clearance = 0.1;        ///< the dog keeps this far from obstacles and the arena's edges, m
  double push_factor = 1.9;      ///< preferred pushing distance ||p_s - c_F||, in R_F
  double gap = 0.1;              ///< the dog stays at least R_F + gap from c_F, m
  double zone_margin = 0.2;      ///< routes avoid the disc of radius 2 R_F + zone_margin around c_F, m
  double zone_cost = 8.0;        ///< cost factor of a route's cell inside that disc
  double max_turn_deg = 80.0;    ///< largest angle between the push direction and the path's direction
  double cross_track_gain = 2.0; ///< 1/m: how hard the push direction pulls c_F back onto the path
  double push_gain = 3.0;        ///< 1/m: how hard the dog holds its pushing point
  double push_speed = 1.0;       ///< the dog's speed while pushing, in k: the formation flees at its full speed
  double distortion_soft = 0.02; ///< above this distortion the push slows down ...
  double distortion_hard = 0.04; ///< ... to a stop here, so that the followers catch up
  double engage = 0.3;           ///< positioning -> pushing within this of the pushing point, m
  double release = 0.6;          ///< pushing -> positioning beyond this from it, m
  double align_deg = 25.0;       ///< pushing only while unit(c_F - p_s) is this near the push direction
  double push_step = 0.3;        ///< m: how far ahead a push direction's gain is measured
  double steer_deg = 20.0;       ///< a push in force may turn this far without leaving the disc
  double turn_rate_deg = 60.0;   ///< deg/s: how fast a push in force turns to a new direction
  double ramp_s = 1.0;           ///< s: a push starts at 0.3 k and reaches full speed in this time
  double sheep_margin = 0.15;    ///< m: a push may not bring a sheep nearer than this to an obstacle
  double stage_margin = 0.15;    ///< m: a radial approach starts this far outside the sensing disc
  double replan_s = 0.25;        ///< the route is replanned at least this often while positioning, s
  double no_progress_s = 30.0;   ///< c_F gaining nothing along the path this long -> Stalled, s
};

/// Distance from p to the nearest obstacle or arena edge; <= 0 outside the arena or inside an obstacle.
double free_distance(const GridMap& map, const Vec2& p);

/// Where the dog pushes from and which way c_F then moves (unit(c_F - point)).
struct PushChoice {
  Vec2 point{0.0, 0.0};
  Vec2 direction{0.0, 0.0};
  Vec2 staging{0.0, 0.0};  ///< radial: where the dog enters the sensing disc, behind c_F on -direction
  bool radial = false;     ///< the dog can come in along -direction from outside the sensing disc
  double gain = 0.0;       ///< how much the potential falls when c_F moves push_step along direction
};

/// What a push is chosen from.
struct PushInputs {
  const GridMap& map;
  const FormationField& field;
  Vec2 c_F, p_s;
  double R_F = 0.0;
  const DogReach* outside = nullptr;  ///< reach outside the sensing disc; null when the dog is inside it
  const DogReach* around = nullptr;   ///< reach outside the formation's disc (R_F + gap)
  const Vec2* current = nullptr;      ///< the push in force, when the dog is pushing
  const std::vector<Vec2>* sheep = nullptr;  ///< every sheep's position: none may be pushed into a wall
};

/// The push that brings c_F furthest down the potential: among directions every 10 degrees whose
/// first push_step keeps the formation where the potential is finite and falls, the radial ones
/// (the dog enters the sensing disc behind c_F, so its approach already pushes the right way), the
/// push in force turned by up to steer_deg, else (no such push gains) any pushing point the dog can
/// stand on and reach around the formation. nullopt when no push gains.
std::optional<PushChoice> choose_push_point(const PushInputs& in, const RoutedParams& p);

/// The dog's route from `from` to `to` over 0.1 m cells with its own clearance, around the disc of
/// radius `solid` about c_F (R_F + gap when <= 0) and the sensing disc 2 R_F + zone_margin (costly).
/// Cell centres, `to` last; empty when there is none.
std::vector<Vec2> dog_route(const GridMap& map, const Vec2& from, const Vec2& to, const Vec2& c_F, double R_F,
                            const RoutedParams& p, double solid = 0.0);

/// How near to c_F the route of a dog at distance r from it may come: `solid` (R_F + gap when <= 0),
/// or a little less than r for a dog already nearer (so that it may leave). A dog outside a given
/// `solid` disc stays out of it all the way: no leeway to cut in.
double route_keep_out(double r, double solid, double R_F, const RoutedParams& p);

/// True when the straight segment a-b keeps `clearance` from obstacles and edges and `keep_out` from c.
bool segment_free(const GridMap& map, const Vec2& a, const Vec2& b, double clearance, const Vec2& c,
                  double keep_out);

/// v turned (by up to 90 degrees either way) so that a short step along it keeps the dog out of
/// obstacles; zero when no such direction exists.
Vec2 safe_velocity(const GridMap& map, const Vec2& p_s, const Vec2& v, double clearance);

/// Rotates v by angle a (radians).
Vec2 rotate(const Vec2& v, double a);

}  // namespace herd
