// Equal-mass centroidal Voronoi formation: Balzer, Schloemer and Deussen (2009),
// "Capacity-constrained point distributions: a variant of Lloyd's method". formbench's
// mass-aware geometric baseline (SPEC §4): every robot's cell holds the same share of the
// object's mass, so the robots' mean equals the CoM of the samples, and with all robots inside
// the loads are equal exactly when that mean is the CoM (SPEC §2).
#pragma once

#include <cstdint>
#include <vector>

#include "formbench/lib/geometry.h"
#include "formbench/lib/mass_model.h"
#include "formbench/lib/random.h"

namespace formbench::baselines {

// Parameters of the equal-mass CVT. The object's density is
//   rho(x) = base(x) * exp(lambda . (x - com) / ell),   ell = sqrt(area),
// where base is 1 or a density region's density, and lambda is fitted so that the density's
// centre of mass is the requested CoM. This exponential tilt is the density closest to the
// base one in relative entropy among all with that CoM; unlike a linear density it stays
// positive for any CoM strictly inside the footprint's convex hull. With com equal to the base
// density's own CoM, lambda = 0 and the density is the base one.
struct CcvtSettings {
  // Capacity m: samples per robot (M = m*N samples in all). Balzer et al. use a few hundred;
  // 256 keeps a cell's centroid within ~1/16 of its diameter of the continuous one.
  int samples_per_robot = 256;
  // Floor on M for small teams: m is raised to ceil(min_total_samples / N), so that the sample
  // CoM stays within ~3e-4 of the object's size of the CoM even for N = 3 (at M = 768 it was
  // ~1e-3), at no noticeable cost (few pairs to swap).
  int min_total_samples = 4096;
  // Candidates per sample: the density is discretised on a jittered grid of about
  // candidate_factor * M points of the footprint, tilted, then M samples are drawn from it by
  // systematic resampling (scan order), which keeps the sample CoM within a fraction of a grid
  // cell of the density's CoM. 8 leaves room for densities up to 8x the mean without repeats.
  int candidate_factor = 8;
  // Swap sweeps (all site pairs, then sites to centroids) before giving up on stability.
  int max_sweeps = 1000;
  // Newton's method for lambda: stop when the tilted CoM is within this distance of com,
  // relative to ell.
  double tilt_tolerance = 1e-12;
  int max_newton_iterations = 100;
};

// The defaults above, spelled out for callers that prefer a function.
CcvtSettings default_ccvt_settings();

// What equal_mass_cvt computed: the formation and everything needed to check it.
struct CcvtResult {
  std::vector<Vec2> positions;  // final formation: the cells' centroids (projected if outside)
  int capacity = 0;             // m: samples per cell
  std::vector<Vec2> samples;    // the M = m*N samples of the object's density
  std::vector<int> assignment;  // cell (robot) of every sample; each robot holds exactly m
  Vec2 sample_com;              // mean of the samples, = mean of positions when none projected
  Vec2 density_com;             // CoM of the fitted (discretised) density, = com to tolerance
  Vec2 tilt;                    // lambda
  int sweeps = 0;               // swap sweeps run
  bool stable = false;          // the last sweep swapped nothing (Balzer's stopping rule)
  std::int64_t swaps = 0;       // swaps made in all
  int projected = 0;            // centroids outside the footprint moved to their nearest sample
};

// Equal-mass CVT of n robots for the object of footprint with centre of mass com and optional
// density regions. Positions satisfy footprint.contains: a cell's centroid outside the
// footprint (possible in non-convex shapes) moves to the cell's nearest sample and is counted
// in projected; the robots' mean then differs from sample_com. Throws InputError when n < 1,
// when com is not finite or lies outside the footprint, or when the tilt cannot reach com.
CcvtResult equal_mass_cvt(const Footprint& footprint, Vec2 com,
                          const std::vector<DensityRegion>& regions, int n,
                          const CcvtSettings& settings, Rng& rng);

}  // namespace formbench::baselines
