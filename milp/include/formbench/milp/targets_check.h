// What a user's own checks say about printed double targets (issue 11: the doubles of a
// certified optimum must themselves be usable). The certificate of closest_balanced_formation
// is about its exact rational targets; the double `targets` are those rounded into the
// footprint, and these checks say, exactly (GMP rationals over the doubles' exact values), how
// far the doubles are from the constraints.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "formbench/lib/instance.h"

namespace formbench::milp {

struct TargetsCheck {
  int n = 0;
  int inside = 0;          // targets inside F by lib's Footprint::contains (what `load` uses)
  int exactly_inside = 0;  // targets inside F in exact rational point-in-polygon
  // Exact values of these doubles, rounded outward to a double:
  double l1_cost = 0;            // sum_i |x_i - X_i| + |y_i - Y_i| from the robots (nearest)
  double centroid_error = 0;     // max(|mean X - c_x|, |mean Y - c_y|) (rounded up)
  double spacing_shortfall = 0;  // max over pairs of s - (best facet separation), 0 if all apart
                                 // (rounded up)
};

// Checks targets (robot order) against the instance: F membership both ways, the centroid and
// the K-facet spacing (K = 4: L-infinity) in exact arithmetic over the doubles.
TargetsCheck check_targets(const Instance& instance, const std::vector<Vec2>& targets,
                           int spacing_facets = 4);

// The exact L1 cost from the instance's robots to targets given as decimal or "p/q" strings, as
// a canonical "p/q" string (an integer as "p"). Empty when a target does not parse.
std::string exact_l1_cost(const Instance& instance,
                          const std::vector<std::pair<std::string, std::string>>& targets);

}  // namespace formbench::milp
