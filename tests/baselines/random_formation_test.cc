#include "formbench/baselines/random_formation.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>

#include "baselines/test_helpers.h"
#include "formbench/lib/error.h"

namespace formbench::baselines {
namespace {

// Pearson's chi-square test of points against the uniform density on footprint, over the
// cells of a k x k grid on its bounding box; expected counts from the exact (CGAL) areas of
// cell-footprint intersections, cells with fewer than 5 expected points pooled. Returns the
// p-value.
double uniformity_p_value(const Footprint& f, const std::vector<Vec2>& pts, int k) {
  const Box b = f.bounding_box();
  const double total_area = exact_moments(f).area;
  std::vector<double> expected, observed;
  double pooled_e = 0, pooled_o = 0;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      const double x0 = b.min.x + b.width() * i / k, x1 = b.min.x + b.width() * (i + 1) / k;
      const double y0 = b.min.y + b.height() * j / k, y1 = b.min.y + b.height() * (j + 1) / k;
      const double a = intersection_moments(f, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}).area;
      double o = 0;
      for (const Vec2& p : pts)
        // Half-open cells (the last ones closed), so every point counts once.
        if (p.x >= x0 && (p.x < x1 || i == k - 1) && p.y >= y0 && (p.y < y1 || j == k - 1)) ++o;
      const double e = pts.size() * a / total_area;
      if (e < 5) {
        pooled_e += e;
        pooled_o += o;
      } else {
        expected.push_back(e);
        observed.push_back(o);
      }
    }
  if (pooled_e > 0) expected.push_back(pooled_e), observed.push_back(pooled_o);
  double chi2 = 0;
  for (size_t c = 0; c < expected.size(); ++c)
    chi2 += (observed[c] - expected[c]) * (observed[c] - expected[c]) / expected[c];
  const boost::math::chi_squared dist(static_cast<double>(expected.size() - 1));
  return boost::math::cdf(boost::math::complement(dist, chi2));
}

TEST(RandomFormation, AllInsideAndNoneInACavity) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng rng(7);
  const std::vector<Vec2> pts = random_formation(f, 20000, rng);
  ASSERT_EQ(pts.size(), 20000u);
  for (const Vec2& p : pts) {
    ASSERT_TRUE(f.contains(p));
    for (const Ring& hole : f.holes())
      // Inside a cavity means inside the hole ring and off its boundary.
      ASSERT_FALSE(ring_contains(hole, p) && ring_boundary_distance(hole, p) > 0);
  }
}

TEST(RandomFormation, IsUniformByChiSquare) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng rng(2024);
  const std::vector<Vec2> pts = random_formation(f, 20000, rng);
  const double p = uniformity_p_value(f, pts, 10);
  RecordProperty("p_value", std::to_string(p));
  EXPECT_GT(p, 0.001);
}

TEST(RandomFormation, ChiSquareDetectsANonUniformSampler) {
  // The test has power: squaring the uniform coordinates (density ~ 1/sqrt(x y) toward the
  // corner) on the unit square is rejected.
  const Footprint f({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  Rng rng(2024);
  std::vector<Vec2> pts = random_formation(f, 20000, rng);
  for (Vec2& p : pts) p = {std::pow(p.x, 1.1), std::pow(p.y, 1.1)};
  EXPECT_LT(uniformity_p_value(f, pts, 10), 0.001);
}

TEST(RandomFormation, DeterministicForASeed) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng a(5), b(5), c(6);
  const std::vector<Vec2> pa = random_formation(f, 50, a);
  EXPECT_EQ(pa, random_formation(f, 50, b));
  EXPECT_NE(pa, random_formation(f, 50, c));
}

TEST(RandomFormation, RejectsBadCounts) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  Rng rng(1);
  EXPECT_THROW(random_formation(f, -1, rng), InputError);
  EXPECT_TRUE(random_formation(f, 0, rng).empty());
  RandomSettings tight;
  tight.max_tries_per_robot = 0;
  EXPECT_THROW(random_formation(f, 1, rng, tight), InputError);
}

}  // namespace
}  // namespace formbench::baselines
