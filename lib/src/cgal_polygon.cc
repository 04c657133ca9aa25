// The CGAL translation unit of lib: footprint validation, rectangle-union conversion, convex
// decomposition and exact moments, all on the exact kernel (GMP rationals underneath). Kept in
// one file because CGAL headers dominate build time.
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_triangulation_decomposition_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <list>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "formbench/lib/error.h"
#include "formbench/lib/geometry.h"

namespace formbench {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using Segment = K::Segment_2;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;

Polygon to_cgal(const Ring& r) {
  Polygon p;
  for (const Vec2& v : r) p.push_back(Point(v.x, v.y));
  return p;
}

Ring to_ring(const Polygon& p) {
  Ring r;
  r.reserve(p.size());
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
    r.push_back({CGAL::to_double(it->x()), CGAL::to_double(it->y())});
  return r;
}

// Drops vertices where the boundary goes straight on (exact test), in one pass with a stack:
// linear in the vertex count (erasing from a vector and rescanning was quadratic, minutes for
// the union of 10^4 rectangles).
Polygon without_collinear(const Polygon& p) {
  std::vector<Point> out;
  out.reserve(p.size());
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it) {
    if (!out.empty() && out.back() == *it) continue;
    while (out.size() >= 2 && CGAL::collinear(out[out.size() - 2], out.back(), *it)) out.pop_back();
    out.push_back(*it);
  }
  // Where the ring closes: the last and first vertices may still be straight-on.
  bool changed = true;
  while (changed && out.size() > 3) {
    changed = false;
    if (out.front() == out.back() ||
        CGAL::collinear(out[out.size() - 2], out.back(), out.front())) {
      out.pop_back();
      changed = true;
    } else if (CGAL::collinear(out.back(), out.front(), out[1])) {
      out.erase(out.begin());
      changed = true;
    }
  }
  return Polygon(out.begin(), out.end());
}

bool rings_cross(const Polygon& a, const Polygon& b) {
  for (auto ea = a.edges_begin(); ea != a.edges_end(); ++ea)
    for (auto eb = b.edges_begin(); eb != b.edges_end(); ++eb)
      if (CGAL::do_intersect(*ea, *eb)) return true;
  return false;
}

void check_ring(const Ring& r, const std::string& what) {
  require(r.size() >= 3,
          what + " has " + std::to_string(r.size()) + " vertices (needs at least 3)");
  for (const Vec2& v : r) require(is_finite(v), what + " has a non-finite coordinate");
  const Polygon p = to_cgal(r);
  require(p.is_simple(), what + " is self-intersecting (not a simple polygon)");
  require(p.area() != 0, what + " has zero area");
  // The queries run in double arithmetic (shoelace area, centroid): coordinates so large that the
  // cross products overflow, or so small that the area underflows, would silently give an
  // infinite or NaN CoM. Reject them here, where the file is named.
  double a = 0, cx = 0, cy = 0;
  double xmin = r[0].x, xmax = r[0].x, ymin = r[0].y, ymax = r[0].y;
  for (size_t i = 0; i < r.size(); ++i) {
    const Vec2 s = r[i], t = r[(i + 1) % r.size()];
    const double c = cross(s, t);
    a += c;
    cx += (s.x + t.x) * c;
    cy += (s.y + t.y) * c;
    xmin = std::min(xmin, s.x);
    xmax = std::max(xmax, s.x);
    ymin = std::min(ymin, s.y);
    ymax = std::max(ymax, s.y);
  }
  const Vec2 centroid{cx / (3 * a), cy / (3 * a)};
  // The exact centroid lies in the bounding box; allow rounding slack of a millionth of it.
  const double sx = 1e-6 * (xmax - xmin), sy = 1e-6 * (ymax - ymin);
  require(std::isfinite(a) && a != 0 && is_finite(centroid) && centroid.x >= xmin - sx &&
              centroid.x <= xmax + sx && centroid.y >= ymin - sy && centroid.y <= ymax + sy,
          what +
              " is out of the range of double-precision geometry (coordinates too large or "
              "too small for its area and centroid)");
}

}  // namespace

Footprint::Footprint(Ring outer, std::vector<Ring> holes) {
  check_ring(outer, "outer ring");
  if (signed_area(outer) < 0) std::reverse(outer.begin(), outer.end());
  const Polygon outer_poly = to_cgal(outer);
  std::vector<Polygon> hole_polys;
  for (size_t k = 0; k < holes.size(); ++k) {
    const std::string name = "hole " + std::to_string(k);
    check_ring(holes[k], name);
    if (signed_area(holes[k]) > 0) std::reverse(holes[k].begin(), holes[k].end());
    Polygon h = to_cgal(holes[k]);
    for (auto it = h.vertices_begin(); it != h.vertices_end(); ++it)
      require(outer_poly.bounded_side(*it) == CGAL::ON_BOUNDED_SIDE,
              name + " is not strictly inside the outer ring");
    require(!rings_cross(outer_poly, h), name + " crosses the outer ring");
    for (size_t j = 0; j < hole_polys.size(); ++j) {
      const std::string pair = "holes " + std::to_string(j) + " and " + std::to_string(k);
      require(!rings_cross(hole_polys[j], h), pair + " touch or overlap");
      require(hole_polys[j].bounded_side(*h.vertices_begin()) == CGAL::ON_UNBOUNDED_SIDE &&
                  h.bounded_side(*hole_polys[j].vertices_begin()) == CGAL::ON_UNBOUNDED_SIDE,
              pair + " overlap (one inside the other)");
    }
    hole_polys.push_back(std::move(h));
  }
  outer_ = std::move(outer);
  holes_ = std::move(holes);
  bbox_ = {outer_[0], outer_[0]};
  for (const Vec2& v : outer_) {
    bbox_.min = {std::min(bbox_.min.x, v.x), std::min(bbox_.min.y, v.y)};
    bbox_.max = {std::max(bbox_.max.x, v.x), std::max(bbox_.max.y, v.y)};
  }
}

Footprint Footprint::from_rectangles(const std::vector<Rect>& rects) {
  require(!rects.empty(), "rectangle union is empty");
  std::vector<Polygon> polys;
  polys.reserve(rects.size());
  for (size_t i = 0; i < rects.size(); ++i) {
    const Rect& r = rects[i];
    const std::string name = "rectangle " + std::to_string(i);
    require(std::isfinite(r.xmin) && std::isfinite(r.ymin) && std::isfinite(r.xmax) &&
                std::isfinite(r.ymax),
            name + " has a non-finite coordinate");
    require(r.xmin < r.xmax && r.ymin < r.ymax,
            name + " is empty or inverted (needs xmin < xmax and ymin < ymax)");
    Polygon p;
    p.push_back(Point(r.xmin, r.ymin));
    p.push_back(Point(r.xmax, r.ymin));
    p.push_back(Point(r.xmax, r.ymax));
    p.push_back(Point(r.xmin, r.ymax));
    polys.push_back(std::move(p));
  }
  // One aggregated join (CGAL's divide-and-conquer sweep over all rectangles) instead of joining
  // them one by one, which rebuilt the growing arrangement each time: 1000 rectangles took 30 s.
  CGAL::Polygon_set_2<K> set;
  set.join(polys.begin(), polys.end());
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  require(parts.size() == 1,
          "rectangle union is not connected (" + std::to_string(parts.size()) + " separate parts)");
  const PolygonWithHoles& pwh = parts.front();
  // Union vertices lie on the input coordinates, so the conversion to double is exact.
  Ring outer = to_ring(without_collinear(pwh.outer_boundary()));
  // Checked before the catch below, which would misreport its errors as a pinched cavity.
  check_ring(outer, "rectangle union");
  std::vector<Ring> holes;
  for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h)
    holes.push_back(to_ring(without_collinear(*h)));
  Footprint f;
  try {
    f = Footprint(std::move(outer), std::move(holes));
  } catch (const InputError&) {
    // Holes of a rectangle union can touch the outer ring at a vertex (a pinched hole), which
    // the strict polygon-with-holes model rejects.
    throw InputError("rectangle union has a cavity that touches its outer boundary");
  }
  f.rects_ = rects;
  return f;
}

std::vector<Ring> Footprint::convex_decomposition() const {
  PolygonWithHoles pwh(to_cgal(outer_));
  for (const Ring& h : holes_) pwh.add_hole(to_cgal(h));
  std::vector<Polygon> tris;
  CGAL::Polygon_triangulation_decomposition_2<K>()(pwh, std::back_inserter(tris));

  // Hertel-Mehlhorn on a half-edge structure: the triangles' edges are half-edges with next/prev
  // links; each interior diagonal is visited once and removed when both its endpoints stay convex
  // in the merged piece (two convex polygons sharing an edge merge into a convex one exactly
  // then). Each step is O(1), so the merging is linear in the triangle count after an
  // O(n log n) vertex index. The earlier pairwise rescan of all pieces after every merge was
  // cubic: minutes for a 20,000-vertex star polygon (issue 11).
  std::vector<Point> pts;
  std::map<Point, int, bool (*)(const Point&, const Point&)> index(
      [](const Point& a, const Point& b) { return CGAL::compare_xy(a, b) == CGAL::SMALLER; });
  const auto id_of = [&](const Point& p) {
    const auto [it, fresh] = index.emplace(p, static_cast<int>(pts.size()));
    if (fresh) pts.push_back(p);
    return it->second;
  };
  const size_t nh = 3 * tris.size();
  std::vector<int> origin(nh), next(nh), prev(nh), twin(nh, -1);
  std::vector<char> alive(nh, 1);
  std::unordered_map<std::uint64_t, int> by_ends;
  by_ends.reserve(nh);
  const auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
           static_cast<std::uint32_t>(b);
  };
  for (size_t t = 0; t < tris.size(); ++t) {
    Polygon c = tris[t];
    if (c.orientation() == CGAL::CLOCKWISE) c.reverse_orientation();
    for (int k = 0; k < 3; ++k) {
      const size_t h = 3 * t + static_cast<size_t>(k);
      origin[h] = id_of(c.vertex(k));
      next[h] = static_cast<int>(3 * t + static_cast<size_t>((k + 1) % 3));
      prev[h] = static_cast<int>(3 * t + static_cast<size_t>((k + 2) % 3));
    }
  }
  for (size_t h = 0; h < nh; ++h) {
    const int u = origin[h], v = origin[static_cast<size_t>(next[h])];
    const auto it = by_ends.find(key(v, u));
    if (it != by_ends.end()) {
      twin[h] = it->second;
      twin[static_cast<size_t>(it->second)] = static_cast<int>(h);
    } else {
      by_ends.emplace(key(u, v), static_cast<int>(h));
    }
  }
  const auto convex_at = [&](int a, int b, int c) {
    return CGAL::orientation(pts[static_cast<size_t>(a)], pts[static_cast<size_t>(b)],
                             pts[static_cast<size_t>(c)]) != CGAL::RIGHT_TURN;
  };
  for (size_t h = 0; h < nh; ++h) {
    const int t = twin[h];
    if (t < static_cast<int>(h) || !alive[h]) continue;  // boundary edge, or visited from t
    const auto ht = static_cast<size_t>(t);
    // h: u -> v in piece A, t: v -> u in piece B. Merged: p -> u -> q and r -> v -> s.
    const int u = origin[h], v = origin[ht];
    const int p = origin[static_cast<size_t>(prev[h])];
    const int q = origin[static_cast<size_t>(next[static_cast<size_t>(next[ht])])];
    const int r = origin[static_cast<size_t>(prev[ht])];
    const int sv = origin[static_cast<size_t>(next[static_cast<size_t>(next[h])])];
    if (!convex_at(p, u, q) || !convex_at(r, v, sv)) continue;
    const int ph = prev[h], nh_ = next[h], pt = prev[ht], nt = next[ht];
    next[static_cast<size_t>(ph)] = nt;
    prev[static_cast<size_t>(nt)] = ph;
    next[static_cast<size_t>(pt)] = nh_;
    prev[static_cast<size_t>(nh_)] = pt;
    alive[h] = alive[ht] = 0;
  }
  // Each remaining cycle of half-edges is one convex piece; straight-on vertices are dropped.
  std::vector<Ring> out;
  std::vector<char> seen(nh, 0);
  for (size_t h = 0; h < nh; ++h) {
    if (!alive[h] || seen[h]) continue;
    std::vector<Point> piece;
    for (size_t e = h; !seen[e]; e = static_cast<size_t>(next[e])) {
      seen[e] = 1;
      piece.push_back(pts[static_cast<size_t>(origin[e])]);
    }
    out.push_back(to_ring(without_collinear(Polygon(piece.begin(), piece.end()))));
  }
  return out;
}

namespace {

// Exact area and first moments of a polygon with holes.
void exact_accumulate(const Polygon& p, K::FT* a, K::FT* mx, K::FT* my) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const Point& s = p.vertex(static_cast<int>(i));
    const Point& t = p.vertex(static_cast<int>((i + 1) % n));
    const K::FT c = s.x() * t.y() - t.x() * s.y();
    *a += c;
    *mx += (s.x() + t.x()) * c;
    *my += (s.y() + t.y()) * c;
  }
}

ExactMoments moments_of(const std::vector<PolygonWithHoles>& parts) {
  K::FT a = 0, mx = 0, my = 0;
  for (const PolygonWithHoles& pwh : parts) {
    Polygon outer = pwh.outer_boundary();
    if (outer.orientation() == CGAL::CLOCKWISE) outer.reverse_orientation();
    exact_accumulate(outer, &a, &mx, &my);
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) {
      Polygon hole = *h;
      if (hole.orientation() == CGAL::COUNTERCLOCKWISE) hole.reverse_orientation();
      exact_accumulate(hole, &a, &mx, &my);
    }
  }
  if (a == 0) return {0.0, {0.0, 0.0}};
  return {CGAL::to_double(a / 2), {CGAL::to_double(mx / (3 * a)), CGAL::to_double(my / (3 * a))}};
}

PolygonWithHoles to_cgal(const Footprint& f) {
  PolygonWithHoles pwh(to_cgal(f.outer()));
  for (const Ring& h : f.holes()) pwh.add_hole(to_cgal(h));
  return pwh;
}

}  // namespace

ExactMoments exact_moments(const Footprint& footprint) { return moments_of({to_cgal(footprint)}); }

ExactMoments intersection_moments(const Footprint& footprint, const Ring& region) {
  check_ring(region, "density region");
  Polygon r = to_cgal(region);
  if (r.orientation() == CGAL::CLOCKWISE) r.reverse_orientation();
  std::vector<PolygonWithHoles> parts;
  CGAL::intersection(to_cgal(footprint), r, std::back_inserter(parts));
  return moments_of(parts);
}

}  // namespace formbench
