#include "formbench/baselines/random_formation.h"

#include <string>

#include "formbench/lib/error.h"

namespace formbench::baselines {

std::vector<Vec2> random_formation(const Footprint& footprint, int n, Rng& rng,
                                   const RandomSettings& s) {
  require(n >= 0, "random formation: negative robot count");
  require(s.max_tries_per_robot >= 1, "random formation: max_tries_per_robot must be >= 1");
  const Box b = footprint.bounding_box();
  std::vector<Vec2> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int t = 0; t < s.max_tries_per_robot && !placed; ++t) {
      const double x = rng.uniform(b.min.x, b.max.x);
      const double y = rng.uniform(b.min.y, b.max.y);
      if (footprint.contains({x, y})) {
        out.push_back({x, y});
        placed = true;
      }
    }
    require(placed, "random formation: no point inside the footprint after " +
                        std::to_string(s.max_tries_per_robot) + " draws");
  }
  return out;
}

}  // namespace formbench::baselines
