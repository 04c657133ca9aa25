// Mass models of rigid objects (SPEC §1): uniform density, density regions, shifted CoM.
#pragma once

#include <vector>

#include "formbench/lib/geometry.h"
#include "formbench/lib/random.h"

namespace formbench {

// A sub-polygon with its own density; where it overlaps the footprint, density replaces the
// object's base density of 1. Regions must not overlap each other.
struct DensityRegion {
  Ring ring;
  double density = 1.0;
};

// Centre of mass of the footprint with base density 1 and the given density regions (exact
// intersection areas through CGAL). Throws InputError on a zero or negative total mass.
Vec2 center_of_mass(const Footprint& footprint, const std::vector<DensityRegion>& regions = {});

// The paper's shifted CoM (E4, E5, Table IV): base + N(0, sigma^2 I), resampled until the
// result lies inside the footprint (at most max_tries draws, else InputError).
Vec2 shifted_center_of_mass(const Footprint& footprint, Vec2 base, double sigma, Rng& rng,
                            int max_tries = 10000);

}  // namespace formbench
