#include "formbench/baselines/ccvt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "baselines/test_helpers.h"
#include "formbench/baselines/dud_em.h"
#include "formbench/lib/error.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"

namespace formbench::baselines {
namespace {

using test_helpers::mean_of;

TEST(Ccvt, RobotsCentroidEqualsSampleCoMAndCellsHoldEqualMass) {
  for (int n : {3, 5, 10, 20})
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const Scene sc = generate_scene(Env::kTable4, n, seed);
      Rng rng(seed);
      CcvtSettings s;
      const CcvtResult r = equal_mass_cvt(sc.footprint, sc.com, {}, n, s, rng);
      ASSERT_EQ(r.projected, 0) << "n=" << n << " seed=" << seed;
      // Capacity m = max(samples_per_robot, ceil(min_total_samples / N)).
      const int m = std::max(s.samples_per_robot, (s.min_total_samples + n - 1) / n);
      ASSERT_EQ(r.capacity, m);
      ASSERT_EQ(r.samples.size(), static_cast<size_t>(n * m));
      const double size = std::sqrt(sc.footprint.area());
      // The robots' mean against the samples' mean, both recomputed here.
      const Vec2 sample_mean = mean_of(r.samples);
      EXPECT_LT(distance(mean_of(r.positions), sample_mean), 1e-9 * size);
      EXPECT_LT(distance(r.sample_com, sample_mean), 1e-12 * size);
      // Equal capacity: every robot's cell holds exactly m samples.
      std::vector<int> count(n, 0);
      for (int a : r.assignment) {
        ASSERT_GE(a, 0);
        ASSERT_LT(a, n);
        ++count[a];
      }
      for (int c : count) EXPECT_EQ(c, m);
      // Every robot sits at its cell's centroid.
      for (int i = 0; i < n; ++i) {
        Vec2 c{};
        for (size_t k = 0; k < r.samples.size(); ++k)
          if (r.assignment[k] == i) c += r.samples[k];
        EXPECT_LT(distance(c / m, r.positions[i]), 1e-12 * size);
      }
      EXPECT_TRUE(r.stable);
    }
}

TEST(Ccvt, NoSwapLowersTheEnergyAtTheEnd) {
  // Balzer's stopping rule, checked by brute force over every pair of samples in different
  // cells: swapping them never lowers sum |x - s|^2.
  const Scene sc = generate_scene(Env::kTable4, 6, 4);
  Rng rng(4);
  CcvtSettings s;
  s.samples_per_robot = 64;
  s.min_total_samples = 0;
  const CcvtResult r = equal_mass_cvt(sc.footprint, sc.com, {}, 6, s, rng);
  ASSERT_EQ(r.projected, 0);
  const double tol = 1e-12 * sc.footprint.area();
  for (size_t a = 0; a < r.samples.size(); ++a)
    for (size_t b = 0; b < r.samples.size(); ++b) {
      const int i = r.assignment[a], j = r.assignment[b];
      if (i >= j) continue;
      const Vec2 x = r.samples[a], y = r.samples[b], si = r.positions[i], sj = r.positions[j];
      const double gain =
          squared_norm(x - si) + squared_norm(y - sj) - squared_norm(x - sj) - squared_norm(y - si);
      ASSERT_LE(gain, tol);
    }
}

TEST(Ccvt, DensityHasTheRequestedCoM) {
  // A shifted CoM: the tilted density's CoM equals it to rounding, and the M samples' mean
  // is within a small fraction of the object's size.
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const int n = seed % 2 ? 3 : 10;
    const Scene sc = generate_scene(Env::kTable4, n, seed);
    Rng rng(seed);
    const CcvtResult r = equal_mass_cvt(sc.footprint, sc.com, {}, n, CcvtSettings{}, rng);
    const double size = std::sqrt(sc.footprint.area());
    EXPECT_LT(distance(r.density_com, sc.com), 1e-10 * size);
    EXPECT_LT(distance(r.sample_com, sc.com), 1e-3 * size);
    for (const Vec2& x : r.samples) ASSERT_TRUE(sc.footprint.contains(x));
  }
}

TEST(Ccvt, UntiltedWhenTheCoMIsTheDensitysOwn) {
  // With density regions and com = their exact CoM (CGAL), the tilt is ~0 and the samples
  // follow the regions: the heavy half holds 3/4 of them.
  const Footprint f({{0, 0}, {1, 0}, {1, 0.5}, {0, 0.5}});
  const std::vector<DensityRegion> regions{{{{0.5, -1}, {2, -1}, {2, 2}, {0.5, 2}}, 3.0}};
  const Vec2 com = center_of_mass(f, regions);
  EXPECT_NEAR(com.x, (0.25 * 1 + 0.75 * 3) / 4, 1e-12);
  Rng rng(9);
  const CcvtResult r = equal_mass_cvt(f, com, regions, 8, CcvtSettings{}, rng);
  EXPECT_LT(norm(r.tilt), 0.05);
  int heavy = 0;
  for (const Vec2& x : r.samples) heavy += x.x > 0.5;
  EXPECT_NEAR(static_cast<double>(heavy) / r.samples.size(), 0.75, 0.01);
  EXPECT_LT(distance(mean_of(r.positions), com), 2e-3);
}

TEST(Ccvt, HigherLoadSimilarityThanDudEmOnShiftedCoMObjects) {
  // 50 seeded Table IV objects (shifted CoM) per team size; DUD+EM is mass-unaware, CCVT puts
  // the robots' mean at the (sample) CoM.
  for (int n : {3, 10}) {
    double s_ccvt = 0, s_dud = 0;
    int succ_ccvt = 0, succ_dud = 0;
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      const Scene sc = generate_scene(Env::kTable4, n, seed);
      Rng r1(seed), r2(seed);
      const CcvtResult c = equal_mass_cvt(sc.footprint, sc.com, {}, n, CcvtSettings{}, r1);
      const DudEmResult d = dud_em(sc.footprint, sc.starts, DudEmSettings{}, r2);
      const LoadResult lc = evaluate_loads(sc.footprint, sc.com, c.positions);
      const LoadResult ld = evaluate_loads(sc.footprint, sc.com, d.positions);
      s_ccvt += lc.s_load / 50;
      s_dud += ld.s_load / 50;
      succ_ccvt += lc.success;
      succ_dud += ld.success;
    }
    RecordProperty("s_load_ccvt_n" + std::to_string(n), std::to_string(s_ccvt));
    RecordProperty("s_load_dud_em_n" + std::to_string(n), std::to_string(s_dud));
    std::cout << "N=" << n << ": mean S_load CCVT " << s_ccvt << " (success " << succ_ccvt
              << "/50), DUD+EM " << s_dud << " (success " << succ_dud << "/50)\n";
    EXPECT_GT(s_ccvt, s_dud);
    EXPECT_GE(succ_ccvt, succ_dud);
  }
}

TEST(Ccvt, OutputsInsideNonConvexFootprintsWithCavities) {
  int projected = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const Scene sc = generate_scene(Env::kE5, 10, seed);
    Rng rng(seed);
    const CcvtResult r = equal_mass_cvt(sc.footprint, sc.com, {}, 10, CcvtSettings{}, rng);
    for (const Vec2& p : r.positions) EXPECT_TRUE(sc.footprint.contains(p));
    projected += r.projected;
  }
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng rng(1);
  const CcvtResult r = equal_mass_cvt(f, {0.2, 0.45}, {}, 7, CcvtSettings{}, rng);
  for (const Vec2& p : r.positions) EXPECT_TRUE(f.contains(p));
  RecordProperty("projected", projected + r.projected);
}

TEST(Ccvt, DeterministicForASeed) {
  const Scene sc = generate_scene(Env::kTable4, 5, 8);
  Rng a(8), b(8);
  EXPECT_EQ(equal_mass_cvt(sc.footprint, sc.com, {}, 5, CcvtSettings{}, a).positions,
            equal_mass_cvt(sc.footprint, sc.com, {}, 5, CcvtSettings{}, b).positions);
}

// A uniform ring or U has its area centroid in the hole or the gap: a CoM its mass does have.
// CCVT refused it ("the CoM lies outside the footprint"); the tilted density reaches any point
// strictly inside the footprint's convex hull. The positions stay inside the footprint and
// balance the object.
TEST(Ccvt, SupportsTheCoMOfARingAndAUWhereItLiesOutsideTheFootprint) {
  const Footprint ring(Ring{{0, 0}, {3, 0}, {3, 3}, {0, 3}},
                       {Ring{{1, 1}, {1, 2}, {2, 2}, {2, 1}}});
  const Footprint u = Footprint::from_rectangles({{0, 0, 3, 0.4}, {0, 0, 0.5, 3}, {2.5, 0, 3, 3}});
  const Footprint l = test_helpers::l_shape_with_cavities();
  const struct {
    const char* name;
    Footprint f;
    Vec2 com;
  } cases[] = {{"ring", ring, ring.centroid()},
               {"U", u, u.centroid()},
               {"U, shifted CoM", u, {1.2, 1.6}},
               {"L, CoM in a cavity", l, {0.17, 0.17}}};
  for (const auto& c : cases) {
    ASSERT_FALSE(c.f.contains(c.com)) << c.name;  // the case the issue is about
    const double size = std::sqrt(c.f.area());
    for (int n : {3, 5, 10}) {
      Rng rng(7);
      const CcvtResult r = equal_mass_cvt(c.f, c.com, {}, n, CcvtSettings{}, rng);
      EXPECT_LT(distance(r.density_com, c.com), 1e-10 * size) << c.name << " N=" << n;
      // sampling error of the tilted density (measured up to 2.4e-3 here)
      EXPECT_LT(distance(r.sample_com, c.com), 5e-3 * size) << c.name << " N=" << n;
      ASSERT_EQ(r.positions.size(), static_cast<size_t>(n));
      for (const Vec2& p : r.positions) EXPECT_TRUE(c.f.contains(p)) << c.name << " N=" << n;
      const LoadResult loads = evaluate_loads(c.f, c.com, r.positions);
      EXPECT_TRUE(loads.all_inside) << c.name << " N=" << n;
      if (r.projected == 0) {
        EXPECT_LT(distance(mean_of(r.positions), c.com), 1e-3 * size) << c.name << " N=" << n;
        EXPECT_TRUE(loads.success) << c.name << " N=" << n << " S_load " << loads.s_load;
      }
    }
  }
}

TEST(Ccvt, RejectsBadInput) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng rng(1);
  EXPECT_THROW(equal_mass_cvt(f, {0.3, 0.05}, {}, 0, CcvtSettings{}, rng), InputError);
  EXPECT_THROW(equal_mass_cvt(f, {0.8, 0.8}, {}, 3, CcvtSettings{}, rng), InputError);  // notch
  EXPECT_THROW(equal_mass_cvt(f, {std::nan(""), 0.1}, {}, 3, CcvtSettings{}, rng), InputError);
}

}  // namespace
}  // namespace formbench::baselines
