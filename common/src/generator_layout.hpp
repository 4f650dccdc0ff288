// Inside `herd generate`: the layout of a generated scenario in decimetres, and the cluttered-map drawer.
#pragma once

#include "herd/generator.hpp"

#include <random>
#include <vector>

namespace herd::gen_detail {

// Whole decimetres (the map's 0.1 m cells): integers, so that the numbers written are exactly the
// numbers every later computation used.
using Dm = long long;

struct DmRect {
  Dm x, y, l, w;
};

/// Where everything goes, in decimetres from the arena's lower-left corner at (0, 0).
struct Layout2D {
  Dm eps = 0;
  Dm lx = 0, ly = 0;           // arena size
  Dm start_x = 0, start_y = 0;  // where c_F(0) is placed
  Dm goal_x = 0, goal_y = 0;
  Dm dog_x = 0, dog_y = 0;
  std::vector<DmRect> obstacles;
};

/// One draw of a cluttered map: a 16-24 m arena, K (or 2-7) rectangles of several shapes, c_F(0) placed
/// as options.start says, the goal far from it, the sheepdog outside the sensing disc. Not yet checked.
Layout2D lay_out_cluttered(double R_F, const GenerateOptions& o, std::mt19937_64& rng);

}  // namespace herd::gen_detail
