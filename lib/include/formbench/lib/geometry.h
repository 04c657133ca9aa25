// Footprints (polygons with holes), rectangle unions, obstacles and the geometric queries the
// rest of formbench needs (SPEC §1). Query code is plain double arithmetic; validation,
// rectangle-union conversion and convex decomposition use CGAL's exact kernel.
#pragma once

#include <optional>
#include <vector>

#include "formbench/lib/vec2.h"

namespace formbench {

// A closed ring of vertices, without repeating the first vertex at the end.
using Ring = std::vector<Vec2>;

// Signed area of a ring (positive when counter-clockwise), by the shoelace formula.
double signed_area(const Ring& ring);
// True when p lies inside ring or on its boundary (crossing number with an on-edge test).
bool ring_contains(const Ring& ring, Vec2 p);
// Euclidean distance from p to the closest point of the ring's edges.
double ring_boundary_distance(const Ring& ring, Vec2 p);

// Axis-aligned rectangle [xmin, xmax] x [ymin, ymax].
struct Rect {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  double area() const { return (xmax - xmin) * (ymax - ymin); }
  bool contains(Vec2 p) const { return p.x >= xmin && p.x <= xmax && p.y >= ymin && p.y <= ymax; }
};

// The hit of a ray with a boundary: distance along the (unit) direction, or nothing when the
// boundary is farther than max_range.
using RayHit = std::optional<double>;

// A rigid object's footprint: an outer ring with zero or more holes (cavities). Points on any
// boundary count as inside. Rings are stored with the outer ring counter-clockwise and holes
// clockwise. Construction validates the geometry and throws InputError when the outer ring or
// a hole is not simple, has fewer than 3 vertices or zero area, when a hole is not strictly
// inside the outer ring, or when two holes touch or overlap.
class Footprint {
 public:
  Footprint() = default;
  explicit Footprint(Ring outer, std::vector<Ring> holes = {});

  // The exact polygon with holes of a union of rectangles (computed with CGAL's exact
  // boolean operations). Throws InputError when the union is empty or not connected.
  static Footprint from_rectangles(const std::vector<Rect>& rects);

  const Ring& outer() const { return outer_; }
  const std::vector<Ring>& holes() const { return holes_; }
  // The rectangles this footprint was made from, when it was made from rectangles.
  const std::vector<Rect>& rectangles() const { return rects_; }
  bool is_rectangle_union() const { return !rects_.empty(); }

  // True when p lies in the footprint, boundaries included.
  bool contains(Vec2 p) const;
  // Distance from p to the footprint: 0 inside, else the distance to the closest boundary.
  double distance(Vec2 p) const;
  // Signed distance to the boundary (outer ring and holes): negative inside, positive outside.
  double signed_distance(Vec2 p) const;
  // The closest point of the footprint to p (p itself when inside).
  Vec2 closest_point(Vec2 p) const;
  // Distance from origin along the unit direction dir to the first crossing of any boundary
  // (outer ring or a hole), or nothing when there is none within max_range. A ray starting on
  // the boundary reports 0.
  RayHit ray_cast(Vec2 origin, Vec2 dir, double max_range) const;

  double area() const;    // outer area minus holes
  Vec2 centroid() const;  // area centroid, holes excluded
  Box bounding_box() const;
  Ring convex_hull() const;  // counter-clockwise, no collinear vertices
  // Convex pieces (counter-clockwise rings) whose union is the footprint and whose interiors
  // are disjoint. Uses CGAL's triangulation-based decomposition of polygons with holes
  // followed by Hertel-Mehlhorn merging, so pieces are few (at most 4x optimal).
  std::vector<Ring> convex_decomposition() const;

  // Same footprint with every vertex shifted by offset (rectangles too).
  Footprint translated(Vec2 offset) const;

 private:
  Ring outer_;
  std::vector<Ring> holes_;
  std::vector<Rect> rects_;
  Box bbox_{};
};

// Exact area and centroid from CGAL's exact kernel (GMP rationals), rounded to double at the
// end. An independent oracle for Footprint::area() and centroid() in tests.
struct ExactMoments {
  double area;
  Vec2 centroid;
};
ExactMoments exact_moments(const Footprint& footprint);

// Area and centroid of the intersection of a simple ring with the footprint (exact, via CGAL
// booleans), used for density regions. Area 0 and centroid (0,0) when they do not overlap.
ExactMoments intersection_moments(const Footprint& footprint, const Ring& region);

// ---------------------------------------------------------------------------------------------
// Obstacles (SPEC §1, paper Table I): circles and rotated rectangles.

struct Circle {
  Vec2 center;
  double radius = 0;
};

// A rectangle of full width x height centred at center, rotated by angle (radians, CCW).
struct OrientedBox {
  Vec2 center;
  double width = 0;
  double height = 0;
  double angle = 0;
  Ring corners() const;  // counter-clockwise
};

struct Obstacle {
  enum class Kind { kCircle, kBox };
  Kind kind = Kind::kCircle;
  Circle circle;    // valid when kind == kCircle
  OrientedBox box;  // valid when kind == kBox

  static Obstacle make_circle(Vec2 c, double r) {
    Obstacle o;
    o.kind = Kind::kCircle;
    o.circle = {c, r};
    return o;
  }
  static Obstacle make_box(Vec2 c, double w, double h, double angle) {
    Obstacle o;
    o.kind = Kind::kBox;
    o.box = {c, w, h, angle};
    return o;
  }
  // Distance from p to the obstacle's boundary when outside, 0 inside.
  double distance(Vec2 p) const;
  // First hit along the unit direction dir within max_range (0 when origin is inside).
  RayHit ray_cast(Vec2 origin, Vec2 dir, double max_range) const;
};

// Ray against a circle: first non-negative hit distance within max_range.
RayHit ray_cast_circle(Vec2 origin, Vec2 dir, const Circle& c, double max_range);
// Ray against a segment [a, b].
RayHit ray_cast_segment(Vec2 origin, Vec2 dir, Vec2 a, Vec2 b, double max_range);
// Distance from p to segment [a, b].
double segment_distance(Vec2 p, Vec2 a, Vec2 b);
// Closest point of segment [a, b] to p.
Vec2 segment_closest_point(Vec2 p, Vec2 a, Vec2 b);

// True when the (closed) obstacle and the (closed) footprint share a point, or when they are
// closer than clearance.
bool obstacle_intersects_footprint(const Obstacle& o, const Footprint& f, double clearance = 0);

}  // namespace formbench
