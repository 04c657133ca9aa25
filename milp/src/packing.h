// Packing bound (presolve): how far the centroid of N spaced robots in F can reach.
//
// With L-infinity spacing s (K = 4), robots whose x lie in one half-open strip
// [a, a + s) are pairwise closer than s in x, so they must be s apart in y: a strip holds at
// most sum over the merged y-intervals I of F's cover in that strip of floor(|I| / s) + 1
// robots. Filling the strips from F's left edge gives the least possible sum of X_i; if the
// centroid row needs N c_x below it (or above the same bound from the right, or the same along
// y), no formation exists. F is covered by the boxes of its regions (rectangles or convex
// pieces), so the bound holds for any footprint. Computed in GMP rationals over the exact
// model data: an infeasibility found here is a proof, like a Farkas ray.
#pragma once

#include <string>

#include "model.h"

namespace formbench::milp::detail {

// Whether the packing bound proves the model infeasible (always false unless K = 4); *why says
// which bound (e.g. "x: N c_x = -41.8 < -35.9, the least sum the strips allow").
bool packing_infeasible(const Model& m, std::string* why);

}  // namespace formbench::milp::detail
