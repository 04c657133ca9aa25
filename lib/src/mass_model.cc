#include "formbench/lib/mass_model.h"

#include "formbench/lib/error.h"

namespace formbench {

Vec2 center_of_mass(const Footprint& footprint, const std::vector<DensityRegion>& regions) {
  const double a = footprint.area();
  const Vec2 c = footprint.centroid();
  double mass = a;
  Vec2 moment = c * a;
  for (const DensityRegion& r : regions) {
    require(std::isfinite(r.density) && r.density >= 0, "density region has an invalid density");
    const ExactMoments m = intersection_moments(footprint, r.ring);
    // The region replaces base density 1 by r.density where it overlaps the footprint.
    mass += (r.density - 1.0) * m.area;
    moment += m.centroid * ((r.density - 1.0) * m.area);
  }
  require(mass > 0, "object has zero or negative total mass");
  return moment / mass;
}

Vec2 shifted_center_of_mass(const Footprint& footprint, Vec2 base, double sigma, Rng& rng,
                            int max_tries) {
  for (int t = 0; t < max_tries; ++t) {
    const double dx = rng.normal(), dy = rng.normal();
    const Vec2 c{base.x + sigma * dx, base.y + sigma * dy};
    if (footprint.contains(c)) return c;
  }
  throw InputError("could not draw a shifted CoM inside the footprint");
}

}  // namespace formbench
