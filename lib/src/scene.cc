#include "formbench/lib/scene.h"

#include <algorithm>
#include <cmath>

#include "formbench/lib/error.h"
#include "formbench/lib/limits.h"
#include "formbench/lib/mass_model.h"

namespace formbench {

Env parse_env(const std::string& name) {
  std::string s = name;
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  if (s == "E1") return Env::kE1;
  if (s == "E2") return Env::kE2;
  if (s == "E3") return Env::kE3;
  if (s == "E4") return Env::kE4;
  if (s == "E5") return Env::kE5;
  if (s == "TABLE4") return Env::kTable4;
  throw InputError("unknown environment '" + name + "' (expected E1..E5 or table4)");
}

std::string env_name(Env env) {
  switch (env) {
    case Env::kE1:
      return "E1";
    case Env::kE2:
      return "E2";
    case Env::kE3:
      return "E3";
    case Env::kE4:
      return "E4";
    case Env::kE5:
      return "E5";
    case Env::kTable4:
      return "table4";
  }
  return "?";
}

double default_agent_radius(int n) { return n <= 5 ? 0.05 : 0.02; }

namespace {

double obstacle_point_distance(const Obstacle& o, Vec2 p) { return o.distance(p); }

// Clearance between two obstacles is not required by the paper; they may overlap.
Obstacle draw_obstacle(Env env, Rng& rng, const SceneSettings& s, Vec2 c) {
  if (env == Env::kE2) return Obstacle::make_circle(c, s.e2_obstacle_radius);
  if (rng.uniform() < 0.5)
    return Obstacle::make_circle(c, rng.uniform(s.e3_circle_min, s.e3_circle_max));
  const double w = rng.uniform(s.e3_box_w_min, s.e3_box_w_max);
  const double h = rng.uniform(s.e3_box_h_min, s.e3_box_h_max);
  const double angle = rng.uniform(0.0, M_PI);
  return Obstacle::make_box(c, w, h, angle);
}

}  // namespace

namespace {

// The footprint rotated about the origin by a uniform angle, then translated uniformly within
// object_center_range per axis, narrowed to keep its bounding box in the arena (no translation
// on an axis where the object is wider than that allows).
Footprint random_pose(const Footprint& f, Rng& rng, const SceneSettings& s) {
  const double angle = rng.uniform(-M_PI, M_PI);
  const auto turn = [angle](Ring ring) {
    for (Vec2& p : ring) p = rotate(p, angle);
    return ring;
  };
  std::vector<Ring> holes;
  for (const Ring& h : f.holes()) holes.push_back(turn(h));
  const Footprint turned(turn(f.outer()), std::move(holes));
  const Box b = turned.bounding_box();
  const double r = s.object_center_range, half = s.arena_half_size;
  const auto offset = [&](double lo_edge, double hi_edge) {
    const double lo = std::max(-r, -half - lo_edge), hi = std::min(r, half - hi_edge);
    const double u = rng.uniform(0, 1);          // drawn on every axis, so the stream never depends
    return lo <= hi ? lo + u * (hi - lo) : 0.0;  // on the geometry
  };
  const double dx = offset(b.min.x, b.max.x);
  const double dy = offset(b.min.y, b.max.y);
  return turned.translated({dx, dy});
}

}  // namespace

Scene generate_scene(Env env, int n, std::uint64_t seed, const SceneSettings& s) {
  require(n >= 1, "scene needs at least one robot");
  require(n <= kMaxRobots, "scene supports at most " + std::to_string(kMaxRobots) + " robots");
  Rng rng(seed);
  Scene sc;
  sc.env = env;
  sc.seed = seed;
  sc.n = n;
  sc.agent_radius = s.agent_radius > 0 ? s.agent_radius : default_agent_radius(n);
  const double half = s.arena_half_size;

  if (env == Env::kTable4) {
    RectUnionSettings rs = s.rectangles;
    if (n >= 15) rs.size *= 2.0;  // the paper scales the object by 2 for N in {15, 20}
    sc.object_size = rs.size;
    bool ok = false;
    for (int t = 0; t < 100 && !ok; ++t) {
      try {
        sc.footprint = Footprint::from_rectangles(random_rectangle_union(rng, {0, 0}, rs));
        ok = true;
      } catch (const InputError&) {
        // A pinched cavity: draw again.
      }
    }
    require(ok, "could not draw a valid rectangle union");
    if (s.random_object_pose) sc.footprint = random_pose(sc.footprint, rng, s);
  } else {
    sc.object_size = s.star.size;
    const double r = s.object_center_range;
    const Vec2 center{rng.uniform(-r, r), rng.uniform(-r, r)};
    Ring outer = random_star_polygon(rng, center, s.star);
    std::vector<Ring> holes;
    if (env == Env::kE5) holes = random_cavities(rng, outer, s.star.size, s.star, s.cavities);
    sc.footprint = Footprint(std::move(outer), std::move(holes));
  }

  sc.com = sc.footprint.centroid();
  if (env == Env::kE4 || env == Env::kE5 || env == Env::kTable4) {
    const double sigma = s.com_sigma_factor * (sc.object_size / 2.0);
    sc.com = shifted_center_of_mass(sc.footprint, sc.com, sigma, rng);
  }

  if (env == Env::kE2 || env == Env::kE3 || env == Env::kE4 || env == Env::kE5) {
    for (int k = 0; k < s.num_obstacles; ++k) {
      bool placed = false;
      for (int t = 0; t < s.max_tries && !placed; ++t) {
        const Vec2 c{rng.uniform(-half, half), rng.uniform(-half, half)};
        Obstacle o = draw_obstacle(env, rng, s, c);
        if (!obstacle_intersects_footprint(o, sc.footprint, s.obstacle_clearance)) {
          sc.obstacles.push_back(o);
          placed = true;
        }
      }
      require(placed, "could not place obstacle " + std::to_string(k) + " clear of the object");
    }
  }

  const double ra = sc.agent_radius;
  const double gap = s.start_clearance;
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int t = 0; t < s.max_tries && !placed; ++t) {
      const Vec2 p{rng.uniform(-half + ra, half - ra), rng.uniform(-half + ra, half - ra)};
      bool ok = true;
      for (const Vec2& q : sc.starts) ok = ok && distance(p, q) > 2 * ra + gap;
      for (const Obstacle& o : sc.obstacles) ok = ok && obstacle_point_distance(o, p) > ra + gap;
      if (ok) {
        sc.starts.push_back(p);
        placed = true;
      }
    }
    require(placed, "could not place robot " + std::to_string(i) + " collision-free");
    sc.headings.push_back(rng.uniform(-M_PI, M_PI));
  }
  return sc;
}

}  // namespace formbench
