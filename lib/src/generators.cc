#include "formbench/lib/generators.h"

#include <algorithm>
#include <cmath>

#include "formbench/lib/error.h"

namespace formbench {

Ring star_polygon(Rng& rng, Vec2 center, double size, int vertices, double concavity, double phi0) {
  require(vertices >= 3, "star polygon needs at least 3 vertices");
  require(size > 0 && std::isfinite(size), "star polygon needs a positive size");
  require(concavity >= 0 && concavity <= 1, "star polygon concavity must lie in [0, 1]");
  Ring ring;
  ring.reserve(static_cast<size_t>(vertices));
  for (int k = 0; k < vertices; ++k) {
    const double angle = phi0 + 2.0 * M_PI * k / vertices;
    // Draw even when concavity is 0, so the stream does not depend on P_c.
    const double u = rng.uniform(-1.0, 1.0);
    const double radius = 0.5 * size * (1.0 + 0.9 * concavity * u);
    ring.push_back(center + Vec2{std::cos(angle), std::sin(angle)} * radius);
  }
  return ring;
}

Ring star_polygon(Rng& rng, Vec2 center, double size, int vertices, double concavity) {
  const double phi0 = rng.uniform(0.0, 2.0 * M_PI);
  return star_polygon(rng, center, size, vertices, concavity, phi0);
}

Ring random_star_polygon(Rng& rng, Vec2 center, const StarSettings& s) {
  const int v = static_cast<int>(rng.uniform_int(s.min_vertices, s.max_vertices));
  return star_polygon(rng, center, s.size, v, s.concavity);
}

namespace {

double min_ring_distance(const Ring& a, const Ring& b) {
  double d = INFINITY;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      const Vec2 p = a[i], q = a[(i + 1) % a.size()];
      const Vec2 u = b[j], v = b[(j + 1) % b.size()];
      d = std::min({d, segment_distance(p, u, v), segment_distance(q, u, v),
                    segment_distance(u, p, q), segment_distance(v, p, q)});
    }
  return d;
}

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool rings_cross(const Ring& a, const Ring& b) {
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      if (segments_cross(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return false;
}

}  // namespace

std::vector<Ring> random_cavities(Rng& rng, const Ring& outer, double object_size,
                                  const StarSettings& star, const CavitySettings& s) {
  const int count = static_cast<int>(rng.uniform_int(s.min_count, s.max_count));
  Box box{outer[0], outer[0]};
  for (const Vec2& v : outer) {
    box.min = {std::min(box.min.x, v.x), std::min(box.min.y, v.y)};
    box.max = {std::max(box.max.x, v.x), std::max(box.max.y, v.y)};
  }
  std::vector<Ring> cavities;
  for (int c = 0; c < count; ++c) {
    const double k = rng.uniform(s.min_scale, s.max_scale);
    StarSettings cs = star;
    cs.size = k * object_size;
    bool placed = false;
    for (int t = 0; t < s.max_tries && !placed; ++t) {
      const Vec2 center{rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)};
      Ring cav = random_star_polygon(rng, center, cs);
      bool ok = true;
      for (const Vec2& v : cav) ok = ok && ring_contains(outer, v);
      ok = ok && !rings_cross(outer, cav) && min_ring_distance(outer, cav) > s.clearance;
      for (const Ring& other : cavities) {
        if (!ok) break;
        ok = !rings_cross(other, cav) && min_ring_distance(other, cav) > s.clearance &&
             !ring_contains(other, cav[0]) && !ring_contains(cav, other[0]);
      }
      if (ok) {
        cavities.push_back(std::move(cav));
        placed = true;
      }
    }
    require(placed, "could not place cavity " + std::to_string(c) + " inside the object after " +
                        std::to_string(s.max_tries) + " tries");
  }
  return cavities;
}

std::vector<Rect> random_rectangle_union(Rng& rng, Vec2 center, const RectUnionSettings& s) {
  const int count = static_cast<int>(rng.uniform_int(s.min_count, s.max_count));
  std::vector<Rect> rects;
  const double w0 = rng.uniform(s.first_min, s.first_max) * s.size;
  const double h0 = rng.uniform(s.first_min, s.first_max) * s.size;
  rects.push_back({center.x - w0 / 2, center.y - h0 / 2, center.x + w0 / 2, center.y + h0 / 2});
  for (int i = 1; i < count; ++i) {
    // A uniform point of the current union: rejection from the union's bounding box.
    Box box{{rects[0].xmin, rects[0].ymin}, {rects[0].xmax, rects[0].ymax}};
    for (const Rect& r : rects) {
      box.min = {std::min(box.min.x, r.xmin), std::min(box.min.y, r.ymin)};
      box.max = {std::max(box.max.x, r.xmax), std::max(box.max.y, r.ymax)};
    }
    Vec2 c;
    for (;;) {
      c = {rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)};
      if (std::any_of(rects.begin(), rects.end(), [&](const Rect& r) { return r.contains(c); }))
        break;
    }
    const double w = rng.uniform(s.other_min, s.other_max) * s.size;
    const double h = rng.uniform(s.other_min, s.other_max) * s.size;
    rects.push_back({c.x - w / 2, c.y - h / 2, c.x + w / 2, c.y + h / 2});
  }
  return rects;
}

Vec2 uniform_point_in(const Footprint& f, Rng& rng, int max_tries) {
  const Box b = f.bounding_box();
  for (int t = 0; t < max_tries; ++t) {
    const Vec2 p{rng.uniform(b.min.x, b.max.x), rng.uniform(b.min.y, b.max.y)};
    if (f.contains(p)) return p;
  }
  throw InputError("could not sample a point inside the footprint");
}

}  // namespace formbench
