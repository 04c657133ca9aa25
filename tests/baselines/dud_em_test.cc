#include "formbench/baselines/dud_em.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/test_helpers.h"
#include "formbench/baselines/random_formation.h"
#include "formbench/lib/error.h"
#include "formbench/lib/scene.h"

namespace formbench::baselines {
namespace {

using test_helpers::nearest_neighbour_cv;

// Brute-force discrete Lloyd energy: sum over the density points of pixel^2 * min_i |x-p_i|^2.
double lloyd_energy(const std::vector<Vec2>& points, const std::vector<Vec2>& robots,
                    double pixel) {
  double e = 0;
  for (const Vec2& x : points) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& p : robots) best = std::min(best, squared_norm(x - p));
    e += best;
  }
  return e * pixel * pixel;
}

TEST(DudEm, RobotsStartingOutsideEndInside) {
  // Table IV objects (rectangle unions) and E5 objects (stars with cavities); the scenes'
  // starts are uniform in the arena, so nearly all of them lie outside the footprint.
  int outside_starts = 0, runs = 0;
  for (Env env : {Env::kTable4, Env::kE5})
    for (int n : {3, 10, 20})
      for (std::uint64_t seed = 0; seed < 4; ++seed) {
        const Scene sc = generate_scene(env, n, seed);
        for (const Vec2& p : sc.starts) outside_starts += !sc.footprint.contains(p);
        Rng rng(seed);
        const DudEmResult r = dud_em(sc.footprint, sc.starts, DudEmSettings{}, rng);
        ASSERT_EQ(r.positions.size(), static_cast<size_t>(n));
        for (const Vec2& p : r.positions)
          EXPECT_TRUE(sc.footprint.contains(p)) << env_name(env) << " n=" << n << " seed=" << seed;
        // The DUD phase itself brings every robot in (no fallback move needed).
        EXPECT_EQ(r.unfinished, 0) << env_name(env) << " n=" << n << " seed=" << seed;
        EXPECT_TRUE(r.dud_stalled);
        ++runs;
      }
  EXPECT_GT(outside_starts, runs * 3 / 2);
}

TEST(DudEm, FarOutsideStartsEndInside) {
  // All robots start in one far corner, outside the footprint and on top of each other.
  const Footprint f = test_helpers::l_shape_with_cavities();
  const std::vector<Vec2> starts(8, Vec2{2.5, -1.5});
  Rng rng(3);
  const DudEmResult r = dud_em(f, starts, DudEmSettings{}, rng);
  for (const Vec2& p : r.positions) EXPECT_TRUE(f.contains(p));
  EXPECT_EQ(r.unfinished, 0);
  // The coincident robots were separated.
  EXPECT_GT(nearest_neighbour_cv(r.positions), 0.0);
  for (size_t i = 0; i < r.positions.size(); ++i)
    for (size_t j = i + 1; j < r.positions.size(); ++j)
      EXPECT_GT(distance(r.positions[i], r.positions[j]), 0.05);
}

TEST(DudEm, NearUniformComparedWithRandom) {
  // Nearest-neighbour distances of a Poisson (Random) pattern have CV ~0.52 (Rayleigh); a
  // centroidal Voronoi pattern is close to a hexagonal lattice (CV 0), its boundary cells
  // adding some spread. Measured at the defaults: DUD+EM 0.072, Random 0.58 over these 20
  // footprints. Bound: mean CV < 0.15 (twice the measured value, well below any Poisson-like
  // pattern) and below 0.3 x Random's on the same footprints.
  double cv_dud = 0, cv_random = 0;
  int count = 0;
  for (Env env : {Env::kTable4, Env::kE1})
    for (int n : {10, 20})
      for (std::uint64_t seed = 0; seed < 5; ++seed) {
        const Scene sc = generate_scene(env, n, seed);
        Rng rng(seed), rng2(seed);
        cv_dud +=
            nearest_neighbour_cv(dud_em(sc.footprint, sc.starts, DudEmSettings{}, rng).positions);
        cv_random += nearest_neighbour_cv(random_formation(sc.footprint, n, rng2));
        ++count;
      }
  cv_dud /= count;
  cv_random /= count;
  RecordProperty("cv_dud_em", std::to_string(cv_dud));
  RecordProperty("cv_random", std::to_string(cv_random));
  std::cout << "mean nearest-neighbour CV: DUD+EM " << cv_dud << ", Random " << cv_random << "\n";
  EXPECT_LT(cv_dud, 0.15);
  EXPECT_LT(cv_dud, 0.3 * cv_random);
}

TEST(DudEm, LloydEnergyNeverIncreases) {
  DudEmSettings s;
  s.record_em_history = true;
  int projected = 0;
  for (Env env : {Env::kTable4, Env::kE5})
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const Scene sc = generate_scene(env, 10, seed);
      Rng rng(seed);
      const DudEmResult r = dud_em(sc.footprint, sc.starts, s, rng);
      projected += r.em_projected;
      ASSERT_EQ(r.em_history.size(), r.em_energy.size());
      ASSERT_EQ(static_cast<int>(r.em_energy.size()), r.em_iterations + 1);
      ASSERT_GE(r.em_iterations, 2);
      ASSERT_EQ(static_cast<int>(r.em_density_points.size()), r.footprint_pixels);
      double previous = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < r.em_history.size(); ++k) {
        const double e = lloyd_energy(r.em_density_points, r.em_history[k], r.pixel);
        EXPECT_NEAR(e, r.em_energy[k], 1e-12 * e);
        EXPECT_LE(e, previous * (1 + 1e-12)) << env_name(env) << " seed " << seed << " it " << k;
        previous = e;
      }
      EXPECT_EQ(r.em_history.back(), r.positions);
      EXPECT_EQ(r.em_history.front(), r.dud_positions);
    }
  RecordProperty("em_projected", projected);
}

TEST(DudEm, DeterministicForASeed) {
  const Scene sc = generate_scene(Env::kTable4, 10, 11);
  Rng a(11), b(11);
  const DudEmResult ra = dud_em(sc.footprint, sc.starts, DudEmSettings{}, a);
  const DudEmResult rb = dud_em(sc.footprint, sc.starts, DudEmSettings{}, b);
  EXPECT_EQ(ra.positions, rb.positions);
  EXPECT_EQ(ra.em_energy, rb.em_energy);
  EXPECT_EQ(ra.dud_steps, rb.dud_steps);
}

TEST(DudEm, RasterMeetsTheRequestedResolution) {
  const Scene sc = generate_scene(Env::kTable4, 20, 2);
  Rng rng(2);
  const DudEmResult r = dud_em(sc.footprint, sc.starts, DudEmSettings{}, rng);
  // At least pixels_per_robot inside pixels per robot, up to boundary rounding.
  EXPECT_GT(r.footprint_pixels, 0.95 * 400 * 20);
  EXPECT_NEAR(r.repulsion_range, 2 * std::sqrt(sc.footprint.area() / (M_PI * 20)), 1e-15);
}

TEST(DudEm, RejectsBadInput) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng rng(1);
  EXPECT_THROW(dud_em(f, {}, DudEmSettings{}, rng), InputError);
  EXPECT_THROW(dud_em(f, {{std::nan(""), 0.0}}, DudEmSettings{}, rng), InputError);
  EXPECT_THROW(dud_em(f, {{1e5, 0.0}}, DudEmSettings{}, rng), InputError);  // raster too big
  DudEmSettings bad;
  bad.filter = 0;
  EXPECT_THROW(dud_em(f, {{0.3, 0.3}}, bad, rng), InputError);
}

}  // namespace
}  // namespace formbench::baselines
