#include "formbench/lib/geometry.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "formbench/lib/error.h"
#include "formbench/lib/generators.h"
#include "formbench/lib/scene.h"
#include "tests/test_util.h"

namespace formbench {
namespace {

// Winding number of ring around p (nonzero: inside), an oracle independent of the crossing
// test the library uses.
int winding_number(const Ring& r, Vec2 p) {
  int wn = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    const Vec2 a = r[i], b = r[(i + 1) % r.size()];
    const double side = cross(b - a, p - a);
    if (a.y <= p.y) {
      if (b.y > p.y && side > 0) ++wn;
    } else if (b.y <= p.y && side < 0) {
      --wn;
    }
  }
  return wn;
}

bool winding_contains(const Footprint& f, Vec2 p) {
  if (winding_number(f.outer(), p) == 0) return false;
  for (const Ring& h : f.holes())
    if (winding_number(h, p) != 0) return false;
  return true;
}

// Brute-force ray cast: every edge as a 2x2 linear system solved by Eigen's LU.
std::optional<double> brute_ray(const Footprint& f, Vec2 o, Vec2 d, double range) {
  std::optional<double> best;
  auto edges = [&](const Ring& r) {
    for (size_t i = 0; i < r.size(); ++i) {
      const Vec2 a = r[i], b = r[(i + 1) % r.size()];
      Eigen::Matrix2d m;
      m << d.x, a.x - b.x, d.y, a.y - b.y;
      if (std::abs(m.determinant()) < 1e-14) continue;
      const Eigen::Vector2d tu = m.partialPivLu().solve(Eigen::Vector2d(a.x - o.x, a.y - o.y));
      if (tu(0) >= 0 && tu(0) <= range && tu(1) >= 0 && tu(1) <= 1 && (!best || tu(0) < *best))
        best = tu(0);
    }
  };
  edges(f.outer());
  for (const Ring& h : f.holes()) edges(h);
  return best;
}

std::vector<Footprint> sample_footprints() {
  std::vector<Footprint> fs;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    fs.push_back(generate_scene(Env::kE5, 3, seed).footprint);
    fs.push_back(generate_scene(Env::kE1, 3, seed).footprint);
    fs.push_back(generate_scene(Env::kTable4, 10, seed).footprint);
  }
  return fs;
}

TEST(Footprint, AreaAndCentroidMatchCgalExactKernel) {
  for (const Footprint& f : sample_footprints()) {
    const ExactMoments m = exact_moments(f);
    EXPECT_NEAR(f.area(), m.area, 1e-12);
    EXPECT_NEAR(f.centroid().x, m.centroid.x, 1e-12);
    EXPECT_NEAR(f.centroid().y, m.centroid.y, 1e-12);
  }
}

TEST(Footprint, ContainsMatchesWindingNumber) {
  Rng rng(42);
  int inside = 0, total = 0;
  for (const Footprint& f : sample_footprints()) {
    const Box b = f.bounding_box();
    for (int k = 0; k < 2000; ++k) {
      const Vec2 p{rng.uniform(b.min.x - 0.05, b.max.x + 0.05),
                   rng.uniform(b.min.y - 0.05, b.max.y + 0.05)};
      ASSERT_EQ(f.contains(p), winding_contains(f, p)) << p.x << "," << p.y;
      inside += f.contains(p);
      ++total;
    }
  }
  EXPECT_GT(inside, total / 5);  // the sample really probes both sides
  EXPECT_LT(inside, total);
}

TEST(Footprint, BoundaryCountsAsInside) {
  const Footprint f({{0, 0}, {1, 0}, {1, 1}, {0, 1}},
                    {{{0.25, 0.25}, {0.75, 0.25}, {0.75, 0.75}, {0.25, 0.75}}});
  EXPECT_TRUE(f.contains({0.5, 0}));
  EXPECT_TRUE(f.contains({1, 1}));
  EXPECT_TRUE(f.contains({0.25, 0.5}));  // on the hole's edge
  EXPECT_FALSE(f.contains({0.5, 0.5}));  // inside the hole
  EXPECT_FALSE(f.contains({1.0001, 0.5}));
  EXPECT_DOUBLE_EQ(f.area(), 0.75);
  EXPECT_NEAR(f.distance({0.5, 0.5}), 0.25, 1e-15);
  EXPECT_NEAR(f.signed_distance({0.1, 0.5}), -0.1, 1e-15);
  EXPECT_NEAR(f.signed_distance({1.5, 0.5}), 0.5, 1e-15);
  EXPECT_EQ(f.distance({0.1, 0.1}), 0.0);
}

TEST(Footprint, RayCastMatchesBruteForce) {
  Rng rng(9);
  int hits = 0, rays = 0;
  for (const Footprint& f : sample_footprints()) {
    const Box b = f.bounding_box();
    for (int k = 0; k < 300; ++k) {
      const Vec2 o{rng.uniform(b.min.x - 0.3, b.max.x + 0.3),
                   rng.uniform(b.min.y - 0.3, b.max.y + 0.3)};
      const double a = rng.uniform(0, 2 * M_PI);
      const Vec2 d{std::cos(a), std::sin(a)};
      const double range = rng.uniform(0.05, 1.4);
      const RayHit h = f.ray_cast(o, d, range);
      const auto ref = brute_ray(f, o, d, range);
      ASSERT_EQ(h.has_value(), ref.has_value());
      if (h) {
        EXPECT_NEAR(*h, *ref, 1e-9);
        ++hits;
      }
      ++rays;
    }
  }
  EXPECT_GT(hits, rays / 4);
}

TEST(Footprint, ConvexDecompositionCoversExactly) {
  Rng rng(17);
  for (const Footprint& f : sample_footprints()) {
    const std::vector<Ring> pieces = f.convex_decomposition();
    ASSERT_FALSE(pieces.empty());
    double sum = 0;
    for (const Ring& p : pieces) {
      const double a = signed_area(p);
      EXPECT_GT(a, 0);  // counter-clockwise, non-degenerate
      sum += a;
      for (size_t i = 0; i < p.size(); ++i) {  // convex: every turn is a left turn
        const Vec2 u = p[i], v = p[(i + 1) % p.size()], w = p[(i + 2) % p.size()];
        EXPECT_GT(cross(v - u, w - v), -1e-15);
      }
      for (const Vec2& v : p) EXPECT_LE(f.distance(v), 1e-12);  // vertices in the footprint
    }
    // Areas sum to the footprint's: with pieces inside it, overlaps have measure zero.
    EXPECT_NEAR(sum, f.area(), 1e-12);
    // Coverage: every sampled point of the footprint is in some piece, outside points in none.
    const Box b = f.bounding_box();
    for (int k = 0; k < 500; ++k) {
      const Vec2 q{rng.uniform(b.min.x, b.max.x), rng.uniform(b.min.y, b.max.y)};
      const bool in_piece = std::any_of(pieces.begin(), pieces.end(),
                                        [&](const Ring& p) { return ring_contains(p, q); });
      EXPECT_EQ(in_piece, f.contains(q));
    }
    // Far fewer pieces than triangles: Hertel-Mehlhorn merging happened.
    size_t verts = f.outer().size();
    for (const Ring& h : f.holes()) verts += h.size();
    EXPECT_LT(pieces.size(), verts);
  }
}

// Issue 11: the Hertel-Mehlhorn merging rescanned every pair of pieces after each merge (cubic):
// a 20,000-vertex star polygon ran for minutes. Merged on a half-edge structure it is linear;
// the pieces must still be convex, cover the polygon exactly and stay within Hertel-Mehlhorn's
// bound: at most 4x the optimum, which needs at least ceil(r/2) + 1 pieces for r reflex vertices
// (each piece boundary resolves at most two reflex vertices).
TEST(Footprint, ConvexDecompositionOfA20000VertexStarIsConvexAndComplete) {
  Rng rng(11);
  const Footprint f(star_polygon(rng, {0, 0}, 2.0, 20000, 0.5));
  const std::vector<Ring> pieces = f.convex_decomposition();
  double sum = 0;
  for (const Ring& p : pieces) {
    ASSERT_GE(p.size(), 3u);
    sum += signed_area(p);
    for (size_t i = 0; i < p.size(); ++i) {
      const Vec2 u = p[i], v = p[(i + 1) % p.size()], w = p[(i + 2) % p.size()];
      ASSERT_GT(cross(v - u, w - v), -1e-15);
    }
  }
  EXPECT_NEAR(sum, f.area(), 1e-9);
  const Ring& r = f.outer();
  size_t reflex = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    const Vec2 u = r[(i + r.size() - 1) % r.size()], v = r[i], w = r[(i + 1) % r.size()];
    reflex += cross(v - u, w - v) < 0;
  }
  EXPECT_GT(reflex, 1000u);  // a real star, not a convex polygon
  EXPECT_LE(pieces.size(), 4 * (reflex / 2 + 2));
  EXPECT_GE(pieces.size(), reflex / 2 + 1);
}

TEST(Footprint, ConvexHullContainsEveryVertex) {
  for (const Footprint& f : sample_footprints()) {
    const Ring hull = f.convex_hull();
    EXPECT_GT(signed_area(hull), 0);
    EXPECT_GE(signed_area(hull), f.area() - 1e-12);
    for (const Vec2& v : f.outer())
      EXPECT_TRUE(ring_contains(hull, v) || ring_boundary_distance(hull, v) < 1e-12);
  }
}

// Union area by coordinate compression: an oracle independent of CGAL's boolean operations.
double union_area(const std::vector<Rect>& rs) {
  std::vector<double> xs, ys;
  for (const Rect& r : rs) {
    xs.insert(xs.end(), {r.xmin, r.xmax});
    ys.insert(ys.end(), {r.ymin, r.ymax});
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  double a = 0;
  for (size_t i = 0; i + 1 < xs.size(); ++i)
    for (size_t j = 0; j + 1 < ys.size(); ++j) {
      const Vec2 c{(xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2};
      if (std::any_of(rs.begin(), rs.end(), [&](const Rect& r) { return r.contains(c); }))
        a += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
    }
  return a;
}

TEST(RectangleUnion, ConvertsExactly) {
  Rng rng(23);
  for (int t = 0; t < 60; ++t) {
    const auto rects = random_rectangle_union(rng, {0, 0});
    Footprint f;
    try {
      f = Footprint::from_rectangles(rects);
    } catch (const InputError&) {
      continue;  // a pinched cavity, rejected by design
    }
    EXPECT_NEAR(f.area(), union_area(rects), 1e-12);
    EXPECT_TRUE(f.is_rectangle_union());
    for (int k = 0; k < 300; ++k) {
      const Vec2 p{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4)};
      const bool in_rects =
          std::any_of(rects.begin(), rects.end(), [&](const Rect& r) { return r.contains(p); });
      EXPECT_EQ(f.contains(p), in_rects);
    }
  }
}

// Many rectangles at once (the union is one aggregated CGAL join and a linear collinear-vertex
// pass): the area against the grid oracle, no straight-on vertex left, membership.
TEST(RectangleUnion, ManyRectanglesMatchTheGridOracle) {
  std::vector<Rect> rects;
  for (int i = 0; i < 150; ++i) {
    const double y = (i * 7) % 5;
    rects.push_back({double(i), y, i + 2.0 + (i % 3), y + 4});
  }
  const Footprint f = Footprint::from_rectangles(rects);
  EXPECT_DOUBLE_EQ(f.area(), union_area(rects));
  std::vector<Ring> rings = f.holes();
  rings.push_back(f.outer());
  for (const Ring& r : rings)
    for (std::size_t i = 0; i < r.size(); ++i) {  // integer coordinates: exact cross products
      const Vec2 a = r[(i + r.size() - 1) % r.size()], b = r[i], c = r[(i + 1) % r.size()];
      EXPECT_NE((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x), 0.0) << i;
    }
  Rng rng(5);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{rng.uniform(-1, 155), rng.uniform(-1, 9)};
    const bool in_rects =
        std::any_of(rects.begin(), rects.end(), [&](const Rect& r) { return r.contains(p); });
    EXPECT_EQ(f.contains(p), in_rects) << p.x << " " << p.y;
  }
}

TEST(RectangleUnion, RingWithCavityKeepsTheHole) {
  // Four bars around a square cavity.
  const Footprint f =
      Footprint::from_rectangles({{0, 0, 3, 1}, {0, 2, 3, 3}, {0, 0, 1, 3}, {2, 0, 3, 3}});
  EXPECT_EQ(f.holes().size(), 1u);
  EXPECT_DOUBLE_EQ(f.area(), 8.0);
  EXPECT_FALSE(f.contains({1.5, 1.5}));
  EXPECT_EQ(f.outer().size(), 4u);  // collinear vertices removed
}

TEST(RectangleUnion, RejectsDisconnectedAndEmpty) {
  EXPECT_THROW_MSG(Footprint::from_rectangles({{0, 0, 1, 1}, {2, 2, 3, 3}}), InputError,
                   "not connected");
  EXPECT_THROW_MSG(Footprint::from_rectangles({{0, 0, 0, 1}}), InputError, "empty or inverted");
  EXPECT_THROW_MSG(Footprint::from_rectangles({}), InputError, "empty");
}

TEST(Footprint, ValidationNamesTheProblem) {
  EXPECT_THROW_MSG(Footprint({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), InputError, "self-intersecting");
  EXPECT_THROW_MSG(Footprint({{0, 0}, {1, 0}}), InputError, "at least 3");
  const Ring sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW_MSG(Footprint(sq, {{{2, 2}, {3, 2}, {3, 3}}}), InputError, "not strictly inside");
  EXPECT_THROW_MSG(Footprint(sq, {{{0.5, 0.5}, {1.5, 0.5}, {0.5, 0.7}}}), InputError, "hole 0");
  EXPECT_THROW_MSG(
      Footprint(sq, {{{0.1, 0.1}, {0.5, 0.1}, {0.1, 0.5}}, {{{0.2, 0.2}, {0.6, 0.2}, {0.2, 0.6}}}}),
      InputError, "holes 0 and 1");
}

// Coordinates whose double-precision area or centroid overflow or underflow would give a NaN or
// infinite CoM further on (and crashed the MILP); they must be rejected when the file is read.
TEST(Footprint, RejectsCoordinatesOutsideDoubleGeometry) {
  EXPECT_THROW_MSG(Footprint({{0, 0}, {1e300, 0}, {1e300, 1e300}, {0, 1e300}}), InputError,
                   "outer ring is out of the range of double-precision geometry");
  EXPECT_THROW_MSG(Footprint({{0, 0}, {1e-300, 0}, {1e-300, 1e-300}, {0, 1e-300}}), InputError,
                   "out of the range");
  // Far from the origin: the shoelace cross products overflow although the area (1e290) does not.
  EXPECT_THROW_MSG(Footprint({{1e155, 1e155}, {1e155 + 1e145, 1e155}, {1e155, 1e155 + 1e145}}),
                   InputError, "out of the range");
  EXPECT_THROW_MSG(Footprint::from_rectangles({{0, 0, 1e200, 1e200}}), InputError,
                   "rectangle union is out of the range");
  const Ring sq{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  EXPECT_THROW_MSG(Footprint(sq, {{{1e-200, 1e-200}, {2e-200, 1e-200}, {1e-200, 2e-200}}}),
                   InputError, "hole 0 is out of the range");
  // Ordinary small and large objects stay valid, and their centroid is right.
  const Footprint big({{-1e6, -1e6}, {3e6, -1e6}, {3e6, 1e6}, {-1e6, 1e6}});
  EXPECT_NEAR(big.centroid().x, 1e6, 1e-6);
  const Footprint tiny({{1e-6, 1e-6}, {2e-6, 1e-6}, {2e-6, 2e-6}, {1e-6, 2e-6}});
  EXPECT_NEAR(tiny.centroid().x, 1.5e-6, 1e-18);
}

TEST(Obstacles, RayCastsMatchBruteForce) {
  Rng rng(31);
  for (int t = 0; t < 2000; ++t) {
    const Vec2 o{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double a = rng.uniform(0, 2 * M_PI);
    const Vec2 d{std::cos(a), std::sin(a)};
    const Vec2 c{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    // Circle: march along the ray in tiny steps (brute force), compare the first hit.
    const Obstacle circ = Obstacle::make_circle(c, rng.uniform(0.05, 0.3));
    const Obstacle box =
        Obstacle::make_box(c, rng.uniform(0.1, 0.4), rng.uniform(0.05, 0.3), rng.uniform(0, M_PI));
    for (const Obstacle& ob : {circ, box}) {
      const RayHit h = ob.ray_cast(o, d, 0.35);
      std::optional<double> ref;
      for (double s = 0; s <= 0.35; s += 1e-4)
        if (ob.distance(o + d * s) == 0) {
          ref = s;
          break;
        }
      ASSERT_EQ(h.has_value(), ref.has_value()) << t;
      if (h) {
        EXPECT_NEAR(*h, *ref, 1.5e-4);
      }
    }
  }
}

}  // namespace
}  // namespace formbench
