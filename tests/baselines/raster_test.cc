#include "formbench/baselines/raster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/test_helpers.h"
#include "formbench/lib/error.h"

namespace formbench::baselines {
namespace {

TEST(Raster, InsidePixelsMatchThePolygonAndItsArea) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  const Raster r = rasterize_footprint(f, {{-0.2, -0.2}, {1.2, 1.2}}, 0.005);
  int inside = 0;
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) {
      EXPECT_EQ(r.inside[r.index(i, j)] != 0, f.contains(r.center(i, j)));
      inside += r.inside[r.index(i, j)];
    }
  EXPECT_EQ(inside, r.inside_count());
  // Pixel count times pixel area approaches the exact (CGAL) area; the error is of the order
  // of perimeter * pixel.
  EXPECT_NEAR(inside * 0.005 * 0.005, exact_moments(f).area, 4.0 * 0.005);
  EXPECT_TRUE(r.inside_at({0.3, 0.05}));
  EXPECT_FALSE(r.inside_at({0.17, 0.17}));  // in the square cavity
  EXPECT_FALSE(r.inside_at({5, 5}));        // off the grid
}

TEST(Raster, DistanceTransformEqualsBruteForce) {
  const Footprint f = test_helpers::l_shape_with_cavities();
  const Raster r = rasterize_footprint(f, {{-0.3, -0.1}, {1.1, 1.05}}, 0.03);
  const std::vector<double> d = distance_transform(r);
  const std::vector<Vec2> centers = r.inside_centers();
  ASSERT_FALSE(centers.empty());
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec2& c : centers) best = std::min(best, distance(c, r.center(i, j)));
      ASSERT_NEAR(d[r.index(i, j)], best, 1e-12) << "pixel " << i << "," << j;
    }
}

TEST(Raster, EmptyRasterGivesInfiniteDistances) {
  const Footprint f({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const Raster r = rasterize_footprint(f, {{3, 3}, {4, 4}}, 0.25);
  EXPECT_EQ(r.inside_count(), 0);
  for (double x : distance_transform(r)) EXPECT_TRUE(std::isinf(x));
}

TEST(Raster, RejectsBadPixelSizes) {
  const Footprint f({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_THROW(rasterize_footprint(f, {{0, 0}, {1, 1}}, 0.0), InputError);
  EXPECT_THROW(rasterize_footprint(f, {{0, 0}, {1, 1}}, std::nan("")), InputError);
  EXPECT_THROW(rasterize_footprint(f, {{0, 0}, {1, 1}}, 1e-6), InputError);  // > 4e7 pixels
}

}  // namespace
}  // namespace formbench::baselines
