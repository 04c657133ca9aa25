// Double-precision geometric queries. CGAL-based validation, conversion and decomposition live
// in cgal_polygon.cc, the only CGAL translation unit of lib.
#include "formbench/lib/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formbench/lib/error.h"

namespace formbench {

double signed_area(const Ring& ring) {
  double a = 0;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) a += cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * a;
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  return distance(p, segment_closest_point(p, a, b));
}

Vec2 segment_closest_point(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = squared_norm(ab);
  if (len2 == 0) return a;
  const double t = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
  return a + ab * t;
}

namespace {

bool on_segment(Vec2 p, Vec2 a, Vec2 b) {
  if (cross(b - a, p - a) != 0) return false;
  return p.x >= std::min(a.x, b.x) && p.x <= std::max(a.x, b.x) && p.y >= std::min(a.y, b.y) &&
         p.y <= std::max(a.y, b.y);
}

// Strict crossing-number test for p not on the ring.
bool crossing_inside(const Ring& ring, Vec2 p) {
  bool inside = false;
  const size_t n = ring.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = ring[j], b = ring[i];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

Vec2 ring_closest_point(const Ring& ring, Vec2 p, double* dist) {
  double best = std::numeric_limits<double>::infinity();
  Vec2 best_q = p;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 q = segment_closest_point(p, ring[i], ring[(i + 1) % n]);
    const double d = distance(p, q);
    if (d < best) {
      best = d;
      best_q = q;
    }
  }
  *dist = best;
  return best_q;
}

RayHit ring_ray_cast(const Ring& ring, Vec2 origin, Vec2 dir, double max_range) {
  RayHit best;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const RayHit h = ray_cast_segment(origin, dir, ring[i], ring[(i + 1) % n], max_range);
    if (h && (!best || *h < *best)) best = h;
  }
  return best;
}

bool on_ring(const Ring& ring, Vec2 p) {
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i)
    if (on_segment(p, ring[i], ring[(i + 1) % n])) return true;
  return false;
}

}  // namespace

bool ring_contains(const Ring& ring, Vec2 p) {
  return on_ring(ring, p) || crossing_inside(ring, p);
}

double ring_boundary_distance(const Ring& ring, Vec2 p) {
  double d;
  ring_closest_point(ring, p, &d);
  return d;
}

RayHit ray_cast_segment(Vec2 origin, Vec2 dir, Vec2 a, Vec2 b, double max_range) {
  // Solve origin + t*dir = a + u*(b - a), t >= 0, u in [0, 1].
  const Vec2 e = b - a;
  const double denom = cross(dir, e);
  const Vec2 w = a - origin;
  if (denom == 0) {
    // Parallel: a hit only when collinear; then the nearest endpoint ahead (or 0 if on it).
    if (cross(w, dir) != 0) return std::nullopt;
    const double ta = dot(a - origin, dir), tb = dot(b - origin, dir);
    if (ta <= 0 && tb >= 0) return 0.0;
    if (tb <= 0 && ta >= 0) return 0.0;
    const double t = std::min(ta, tb);
    if (t >= 0 && t <= max_range) return t;
    return std::nullopt;
  }
  const double t = cross(w, e) / denom;
  const double u = cross(w, dir) / denom;
  if (t < 0 || t > max_range || u < 0 || u > 1) return std::nullopt;
  return t;
}

RayHit ray_cast_circle(Vec2 origin, Vec2 dir, const Circle& c, double max_range) {
  const Vec2 m = origin - c.center;
  const double b = dot(m, dir);
  const double cc = squared_norm(m) - c.radius * c.radius;
  if (cc <= 0) return 0.0;  // origin inside or on the circle
  if (b > 0) return std::nullopt;
  const double disc = b * b - cc;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t < 0 || t > max_range) return std::nullopt;
  return t;
}

// ---------------------------------------------------------------------------------------------

bool Footprint::contains(Vec2 p) const {
  if (!bbox_.contains(p)) return false;
  if (!ring_contains(outer_, p)) return false;
  // Strictly inside a hole is outside the footprint; a hole's boundary still counts as inside.
  for (const Ring& h : holes_)
    if (crossing_inside(h, p) && !on_ring(h, p)) return false;
  return true;
}

Vec2 Footprint::closest_point(Vec2 p) const {
  if (contains(p)) return p;
  double best = std::numeric_limits<double>::infinity();
  Vec2 best_q = p;
  auto consider = [&](const Ring& r) {
    double d;
    const Vec2 q = ring_closest_point(r, p, &d);
    if (d < best) {
      best = d;
      best_q = q;
    }
  };
  consider(outer_);
  for (const Ring& h : holes_) consider(h);
  return best_q;
}

double Footprint::distance(Vec2 p) const {
  if (contains(p)) return 0.0;
  return formbench::distance(p, closest_point(p));
}

double Footprint::signed_distance(Vec2 p) const {
  double d = ring_boundary_distance(outer_, p);
  for (const Ring& h : holes_) d = std::min(d, ring_boundary_distance(h, p));
  return contains(p) ? -d : d;
}

RayHit Footprint::ray_cast(Vec2 origin, Vec2 dir, double max_range) const {
  RayHit best = ring_ray_cast(outer_, origin, dir, max_range);
  for (const Ring& h : holes_) {
    const RayHit r = ring_ray_cast(h, origin, dir, max_range);
    if (r && (!best || *r < *best)) best = r;
  }
  return best;
}

double Footprint::area() const {
  double a = signed_area(outer_);
  for (const Ring& h : holes_) a += signed_area(h);  // holes are clockwise: negative
  return a;
}

Vec2 Footprint::centroid() const {
  // Sum of signed ring moments; holes are clockwise, so they subtract.
  double a = 0, cx = 0, cy = 0;
  auto add = [&](const Ring& r) {
    const size_t n = r.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 p = r[i], q = r[(i + 1) % n];
      const double c = cross(p, q);
      a += c;
      cx += (p.x + q.x) * c;
      cy += (p.y + q.y) * c;
    }
  };
  add(outer_);
  for (const Ring& h : holes_) add(h);
  return {cx / (3.0 * a), cy / (3.0 * a)};
}

Box Footprint::bounding_box() const { return bbox_; }

Ring Footprint::convex_hull() const {
  // Andrew's monotone chain on the outer ring (holes lie inside it).
  Ring pts = outer_;
  std::sort(pts.begin(), pts.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Ring hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i - 1] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

Footprint Footprint::translated(Vec2 offset) const {
  Footprint f = *this;
  for (Vec2& p : f.outer_) p += offset;
  for (Ring& h : f.holes_)
    for (Vec2& p : h) p += offset;
  for (Rect& r : f.rects_) {
    r.xmin += offset.x;
    r.xmax += offset.x;
    r.ymin += offset.y;
    r.ymax += offset.y;
  }
  f.bbox_.min += offset;
  f.bbox_.max += offset;
  return f;
}

// ---------------------------------------------------------------------------------------------

Ring OrientedBox::corners() const {
  const Vec2 hx = rotate({width / 2, 0}, angle), hy = rotate({0, height / 2}, angle);
  return {center - hx - hy, center + hx - hy, center + hx + hy, center - hx + hy};
}

double Obstacle::distance(Vec2 p) const {
  if (kind == Kind::kCircle)
    return std::max(0.0, formbench::distance(p, circle.center) - circle.radius);
  const Ring c = box.corners();
  if (ring_contains(c, p)) return 0.0;
  return ring_boundary_distance(c, p);
}

RayHit Obstacle::ray_cast(Vec2 origin, Vec2 dir, double max_range) const {
  if (kind == Kind::kCircle) return ray_cast_circle(origin, dir, circle, max_range);
  const Ring c = box.corners();
  if (ring_contains(c, origin)) return 0.0;
  return ring_ray_cast(c, origin, dir, max_range);
}

bool obstacle_intersects_footprint(const Obstacle& o, const Footprint& f, double clearance) {
  // They share a point (or come within clearance) when the obstacle's boundary comes within
  // clearance of the footprint, or the footprint lies wholly inside the obstacle.
  if (o.kind == Obstacle::Kind::kCircle) {
    if (f.distance(o.circle.center) <= o.circle.radius + clearance) return true;
    return false;
  }
  const Ring c = o.box.corners();
  for (const Vec2& p : c)
    if (f.contains(p)) return true;
  // A footprint vertex inside the box, or boundaries closer than clearance.
  auto ring_near = [&](const Ring& r) {
    for (const Vec2& p : r)
      if (ring_contains(c, p)) return true;
    for (size_t i = 0; i < r.size(); ++i) {
      const Vec2 a = r[i], b = r[(i + 1) % r.size()];
      for (size_t k = 0; k < 4; ++k) {
        const Vec2 u = c[k], v = c[(k + 1) % 4];
        // Segment-segment distance (0 when they cross).
        const double d1 = cross(b - a, u - a), d2 = cross(b - a, v - a);
        const double d3 = cross(v - u, a - u), d4 = cross(v - u, b - u);
        if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return true;
        const double d = std::min({segment_distance(a, u, v), segment_distance(b, u, v),
                                   segment_distance(u, a, b), segment_distance(v, a, b)});
        if (d <= clearance) return true;
      }
    }
    return false;
  };
  if (ring_near(f.outer())) return true;
  for (const Ring& h : f.holes())
    if (ring_near(h)) return true;
  return false;
}

}  // namespace formbench
