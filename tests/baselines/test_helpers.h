// Shared helpers of the baselines tests (footprints, statistics); test-only code.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "formbench/lib/geometry.h"

namespace formbench::baselines::test_helpers {

// An L-shaped outer ring with a square cavity and a triangular cavity: non-convex, with holes.
inline Footprint l_shape_with_cavities() {
  const Ring outer{{0, 0}, {1.0, 0}, {1.0, 0.4}, {0.45, 0.4}, {0.45, 1.0}, {0, 1.0}};
  const Ring square{{0.1, 0.1}, {0.1, 0.25}, {0.25, 0.25}, {0.25, 0.1}};
  const Ring triangle{{0.1, 0.55}, {0.1, 0.85}, {0.35, 0.7}};
  return Footprint(outer, {square, triangle});
}

// Coefficient of variation (sd / mean) of the nearest-neighbour distances of points.
inline double nearest_neighbour_cv(const std::vector<Vec2>& p) {
  std::vector<double> d(p.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < p.size(); ++j)
      if (i != j) d[i] = std::min(d[i], distance(p[i], p[j]));
  double mean = 0;
  for (double x : d) mean += x;
  mean /= d.size();
  double var = 0;
  for (double x : d) var += (x - mean) * (x - mean);
  var /= (d.size() - 1);
  return std::sqrt(var) / mean;
}

inline Vec2 mean_of(const std::vector<Vec2>& p) {
  Vec2 s{};
  for (const Vec2& q : p) s += q;
  return s / static_cast<double>(p.size());
}

}  // namespace formbench::baselines::test_helpers
