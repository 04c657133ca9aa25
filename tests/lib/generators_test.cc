#include "formbench/lib/generators.h"

#include <cmath>

#include <gtest/gtest.h>

#include "formbench/lib/instance.h"
#include "formbench/lib/mass_model.h"
#include "formbench/lib/scene.h"

namespace formbench {
namespace {

TEST(StarPolygon, ZeroConcavityIsRegular) {
  Rng rng(1);
  for (int v = 5; v <= 25; ++v) {
    const Ring r = star_polygon(rng, {0.2, -0.1}, 0.4, v, 0.0);
    ASSERT_EQ(r.size(), static_cast<size_t>(v));
    const double edge = distance(r[0], r[1]);
    for (size_t i = 0; i < r.size(); ++i) {
      EXPECT_NEAR(distance(r[i], {0.2, -0.1}), 0.2, 1e-12);
      EXPECT_NEAR(distance(r[i], r[(i + 1) % r.size()]), edge, 1e-12);
    }
  }
}

TEST(StarPolygon, RadiiStayWithinTheConcavityBand) {
  Rng rng(2);
  for (int t = 0; t < 100; ++t) {
    const Ring r = random_star_polygon(rng, {0, 0});
    EXPECT_GE(r.size(), 5u);
    EXPECT_LE(r.size(), 25u);
    for (const Vec2& v : r) {
      EXPECT_GE(norm(v), 0.2 * (1 - 0.9 * 0.2) - 1e-12);
      EXPECT_LE(norm(v), 0.2 * (1 + 0.9 * 0.2) + 1e-12);
    }
    EXPECT_NO_THROW(Footprint{r});  // always simple
  }
}

TEST(Cavities, InsideTheOuterRingAndApart) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const Scene s = generate_scene(Env::kE5, 5, seed);
    const auto& holes = s.footprint.holes();
    ASSERT_GE(holes.size(), 1u);
    ASSERT_LE(holes.size(), 2u);
    for (const Ring& h : holes) {
      for (const Vec2& v : h) {
        EXPECT_TRUE(ring_contains(s.footprint.outer(), v));
        EXPECT_GT(ring_boundary_distance(s.footprint.outer(), v), 0);
      }
      const double size = 2 * std::sqrt(std::abs(signed_area(h)) / M_PI);
      EXPECT_LT(size, 0.25 * 0.4 * 1.3);  // k_cav <= 0.25 (radii vary by +-18%)
    }
    if (holes.size() == 2) {
      for (const Vec2& v : holes[0]) EXPECT_FALSE(ring_contains(holes[1], v));
    }
  }
}

TEST(Scenes, ShiftedComsLieInside) {
  for (Env env : {Env::kE4, Env::kE5, Env::kTable4})
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
      const Scene s = generate_scene(env, 5, seed);
      EXPECT_TRUE(s.footprint.contains(s.com));
      EXPECT_GT(distance(s.com, s.footprint.centroid()), 0);  // really shifted
    }
  // Unshifted environments keep the area centroid.
  const Scene e1 = generate_scene(Env::kE1, 5, 3);
  EXPECT_EQ(e1.com, e1.footprint.centroid());
}

TEST(Scenes, ObstaclesNeverTouchTheFootprint) {
  Rng rng(4);
  for (Env env : {Env::kE2, Env::kE3, Env::kE4, Env::kE5})
    for (std::uint64_t seed = 0; seed < 25; ++seed) {
      const Scene s = generate_scene(env, 5, seed);
      EXPECT_EQ(s.obstacles.size(), 10u);
      for (const Obstacle& o : s.obstacles) {
        // Independent check: footprint vertices are outside the obstacle, and sampled points of
        // the obstacle are outside the footprint.
        for (const Vec2& v : s.footprint.outer()) EXPECT_GT(o.distance(v), 0);
        for (int k = 0; k < 200; ++k) {
          Vec2 p;
          if (o.kind == Obstacle::Kind::kCircle) {
            const double a = rng.uniform(0, 2 * M_PI),
                         r = o.circle.radius * std::sqrt(rng.uniform());
            p = o.circle.center + Vec2{std::cos(a), std::sin(a)} * r;
          } else {
            p = o.box.center + rotate({rng.uniform(-0.5, 0.5) * o.box.width,
                                       rng.uniform(-0.5, 0.5) * o.box.height},
                                      o.box.angle);
          }
          EXPECT_FALSE(s.footprint.contains(p));
        }
      }
      if (env == Env::kE2) {
        for (const Obstacle& o : s.obstacles) EXPECT_DOUBLE_EQ(o.circle.radius, 0.05);
      }
    }
}

TEST(Scenes, StartsAreCollisionFreeAndInTheArena) {
  for (Env env : {Env::kE1, Env::kE3, Env::kE5})
    for (int n : {3, 5, 10, 20})
      for (std::uint64_t seed = 0; seed < 10; ++seed) {
        const Scene s = generate_scene(env, n, seed);
        ASSERT_EQ(s.starts.size(), static_cast<size_t>(n));
        EXPECT_DOUBLE_EQ(s.agent_radius, n <= 5 ? 0.05 : 0.02);
        for (size_t i = 0; i < s.starts.size(); ++i) {
          const Vec2 p = s.starts[i];
          EXPECT_LE(std::abs(p.x) + s.agent_radius, 1.0);
          EXPECT_LE(std::abs(p.y) + s.agent_radius, 1.0);
          for (size_t j = 0; j < i; ++j) EXPECT_GT(distance(p, s.starts[j]), 2 * s.agent_radius);
          for (const Obstacle& o : s.obstacles) EXPECT_GT(o.distance(p), s.agent_radius);
        }
      }
}

TEST(Scenes, Table4ObjectsAreScaledForLargeTeams) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Scene small = generate_scene(Env::kTable4, 10, seed);
    const Scene large = generate_scene(Env::kTable4, 15, seed);
    EXPECT_DOUBLE_EQ(small.object_size, 0.4);
    EXPECT_DOUBLE_EQ(large.object_size, 0.8);
    EXPECT_TRUE(small.footprint.is_rectangle_union());
    EXPECT_GE(small.footprint.rectangles().size(), 2u);
    EXPECT_LE(small.footprint.rectangles().size(), 5u);
    const Rect& first = small.footprint.rectangles()[0];
    EXPECT_NEAR(first.xmin + first.xmax, 0, 1e-15);  // first rectangle centred at the origin
    EXPECT_GE(first.xmax - first.xmin, 0.4 * 0.4 - 1e-12);
    EXPECT_LE(first.xmax - first.xmin, 1.0 * 0.4 + 1e-12);
  }
}

// Table IV's random object pose: a rigid motion of the same rectangle union (area and the
// distances between outer vertices kept), inside the arena, CoM inside the moved object; the
// object differs from the unposed one.
TEST(Scenes, Table4RandomObjectPoseIsARigidMotionInsideTheArena) {
  SceneSettings posed;
  posed.random_object_pose = true;
  int moved = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    for (int n : {3, 20}) {
      const Scene a = generate_scene(Env::kTable4, n, seed);
      const Scene b = generate_scene(Env::kTable4, n, seed, posed);
      EXPECT_NEAR(a.footprint.area(), b.footprint.area(), 1e-12);
      ASSERT_EQ(a.footprint.outer().size(), b.footprint.outer().size());
      const Ring &ra = a.footprint.outer(), &rb = b.footprint.outer();
      for (size_t i = 0; i < ra.size(); ++i)
        EXPECT_NEAR(distance(ra[i], ra[(i + 1) % ra.size()]),
                    distance(rb[i], rb[(i + 1) % rb.size()]), 1e-12);
      const Box box = b.footprint.bounding_box();
      if (a.footprint.bounding_box().width() <= 2 && a.footprint.bounding_box().height() <= 2) {
        EXPECT_GE(box.min.x, -1 - 1e-12);
        EXPECT_LE(box.max.x, 1 + 1e-12);
      }
      EXPECT_TRUE(b.footprint.contains(b.com));
      EXPECT_FALSE(b.footprint.is_rectangle_union());  // rotated: a general polygon
      moved += distance(a.footprint.centroid(), b.footprint.centroid()) > 1e-3;
    }
  }
  EXPECT_GE(moved, 30);
}

TEST(Scenes, SameSeedSameJsonDifferentSeedDifferent) {
  for (Env env : {Env::kE1, Env::kE2, Env::kE3, Env::kE4, Env::kE5, Env::kTable4}) {
    const std::string a = scene_to_json(generate_scene(env, 5, 77)).dump();
    const std::string b = scene_to_json(generate_scene(env, 5, 77)).dump();
    const std::string c = scene_to_json(generate_scene(env, 5, 78)).dump();
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
  }
}

TEST(Scenes, JsonRoundTripsThroughTheInstanceParser) {
  const Scene s = generate_scene(Env::kE5, 5, 12);
  const Instance inst = parse_instance(scene_to_json(s), "scene");
  EXPECT_EQ(inst.robots.size(), 5u);
  EXPECT_EQ(inst.com, s.com);
  EXPECT_DOUBLE_EQ(inst.spacing, 0.1);
  EXPECT_EQ(inst.obstacles.size(), s.obstacles.size());
  EXPECT_DOUBLE_EQ(inst.footprint.area(), s.footprint.area());
}

TEST(MassModel, DensityRegionShiftsTheCom) {
  const Footprint f({{0, 0}, {2, 0}, {2, 1}, {0, 1}});
  EXPECT_EQ(center_of_mass(f), Vec2(1.0, 0.5));
  // The right half three times as dense: mass 1 + 3, moment 0.5*1 + 1.5*3 -> x = 5/4.
  const Vec2 c = center_of_mass(f, {{{{1, 0}, {2, 0}, {2, 1}, {1, 1}}, 3.0}});
  EXPECT_NEAR(c.x, 1.25, 1e-12);
  EXPECT_NEAR(c.y, 0.5, 1e-12);
  // A region sticking out of the footprint only counts where they overlap.
  const Vec2 d = center_of_mass(f, {{{{1, -5}, {7, -5}, {7, 5}, {1, 5}}, 3.0}});
  EXPECT_NEAR(d.x, 1.25, 1e-12);
}

TEST(MassModel, ShiftedComIsResampledInside) {
  const Footprint f({{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}});
  Rng rng(5);
  for (int t = 0; t < 200; ++t)
    EXPECT_TRUE(f.contains(shifted_center_of_mass(f, {0.05, 0.05}, 0.2, rng)));
}

}  // namespace
}  // namespace formbench
