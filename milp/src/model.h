// The MILP of formation.h as data shared by the branch-and-bound, the exact certification and
// the big-M export: regions, decisions, and the node LP built over any scalar (double or GMP
// rational), so the exact LP is the same LP, not an approximation of it.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <vector>

#include "formbench/lib/instance.h"

namespace formbench::milp::detail {

// One disjunct of "q_i in F": an axis-aligned box plus, for a convex piece, its ring (edges
// that are not axis-aligned become rows; axis-aligned ones coincide with box sides).
struct Region {
  Box box;
  Ring ring;  // empty for a rectangle of a rectangle union
  // |ring[e + 1] - ring[e]| per edge (with_edge_lengths; region_violation computes it when
  // empty): every node tests every robot against every region.
  std::vector<double> edge_length;
};

// r with its edge lengths filled in.
inline Region with_edge_lengths(Region r) {
  r.edge_length.clear();
  for (size_t e = 0; e < r.ring.size(); ++e) {
    r.edge_length.push_back(norm(r.ring[(e + 1) % r.ring.size()] - r.ring[e]));
  }
  return r;
}

// Q_hi,c >= Q_lo,c (c: 0 x, 1 y): a symmetry-breaking order of two interchangeable robots
// (symmetry.h).
struct OrderRow {
  int lo, hi, c;
};

// A cluster cut (cluster_cuts.h): sum over robots of (|p_i - q_i|_1 - lambda . q_i) >= rhs.
struct ClusterCut {
  std::vector<int> robots;
  Vec2 lambda;
  double rhs;
};

struct Model {
  int n = 0;
  double spacing = 0;
  Vec2 com;
  std::vector<Vec2> start;
  Box bbox;
  std::vector<Region> regions;
  // Tiered membership for polygons with holes (cheaper disjunctions than the pieces of F):
  // q in F implies q in one convex piece of the outer ring, and, for every convex piece P of
  // every hole, q on the closed outer side of one edge of P. Both are valid relaxations; the
  // exact membership is still decided by `regions` when they are not enough (a point on a
  // diagonal inside a hole satisfies them).
  std::vector<Region> outer_pieces;  // empty unless F has holes
  std::vector<Ring> hole_pieces;     // convex, counter-clockwise
  // Outward normals of the K-facet spacing polygon: pair (i, j) is apart along facet k when
  // n_k . (q_i - q_j) >= s. K = 4 is L-infinity, in the order +x, -x, +y, -y.
  std::vector<Vec2> facets;
  // Convex hull of F (counter-clockwise, computed with exact orientation tests, so every vertex
  // of F lies exactly on its inner side) and the root cuts "q_i in hull" chosen by the root's
  // cut loop (cuts.h): (robot, hull edge), rows of every node LP after the centroid rows.
  Ring hull;
  std::vector<std::pair<int, int>> hull_cuts;
  // The offset m of X = m + a - b: the start clamped into the bounding box (fixed per model).
  std::vector<Vec2> anchor;
  // Symmetry-breaking orders (symmetry.h), rows of every node LP right after the centroid rows
  // (before the hull cuts); empty unless the search sets them (Settings::symmetry).
  std::vector<OrderRow> order_rows;
  // Cluster cuts (cluster_cuts.h), rows of every node LP after the hull cuts.
  std::vector<ClusterCut> cluster_cuts;
  // A cluster's subproblem (cluster_cuts.h) has no centroid rows and the objective
  // sum_i |p_i - q_i|_1 - lambda . q_i; the formation's model has centroid rows and lambda 0.
  bool centroid_rows = true;
  Vec2 lambda{0, 0};
};

// Unit normals of a regular K-gon (K >= 3): angle 2 pi k / K, components within 1e-15 of 0 or
// +-1 snapped, so that axis-aligned facets are exact. K = 4 gives +x, -x, +y, -y.
inline std::vector<Vec2> spacing_normals(int k_facets) {
  if (k_facets == 4) return {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  std::vector<Vec2> n;
  auto snap = [](double v) {
    if (std::fabs(v) < 1e-15) return 0.0;
    if (std::fabs(std::fabs(v) - 1) < 1e-15) return v > 0 ? 1.0 : -1.0;
    return v;
  };
  for (int k = 0; k < k_facets; ++k) {
    const double a = 2 * M_PI * k / k_facets;
    n.push_back({snap(std::cos(a)), snap(std::sin(a))});
  }
  return n;
}

Model make_model(const Instance& inst, int k_facets = 4);

// Convex hull of pts, counter-clockwise, collinear vertices dropped, with exact orientation
// tests: every point of pts lies exactly on the inner side of (or on) every edge.
Ring exact_convex_hull(Ring pts);

// A branching decision: robot i in region k; robot i in outer piece k (kOuter); robot i on the
// outer side of edge j of hole piece k (kHoleEdge); or pair (i, j) apart along facet k
// (n_k . (q_i - q_j) >= s; for K = 4: X_i - X_j, X_j - X_i, Y_i - Y_j, Y_j - Y_i >= s).
// kColumnBound is a bound on one LP column (not a disjunction): column i's upper bound (j = 0)
// or lower bound (j = 1) becomes v. Propagation (reduced-cost tightening) and the optimal-face
// heuristic add them.
struct Decision {
  enum Kind : int { kRegion, kSpacing, kOuter, kHoleEdge, kColumnBound } kind;
  int i, j, k;
  double v = 0;
};

// Column layout: robot i, coordinate c (0 x, 1 y): a at 4i+2c, b at 4i+2c+1, X = m + a - b.
inline int col_a(int i, int c) { return 4 * i + 2 * c; }
inline int col_b(int i, int c) { return 4 * i + 2 * c + 1; }

// Sparse rows in one array (row r is entries [start[r], start[r + 1])): a node LP is built for
// every LP solve and every safe bound, and a vector per row was a malloc per row (malloc and
// free were 10 % of a scene N = 15 run).
template <class T>
class SparseRows {
 public:
  using Entry = std::pair<int, T>;
  struct Row {
    const Entry *b, *e;
    const Entry* begin() const { return b; }
    const Entry* end() const { return e; }
    size_t size() const { return static_cast<size_t>(e - b); }
    bool empty() const { return b == e; }
  };
  size_t size() const { return start_.size() - 1; }
  Row operator[](size_t r) const {
    return {entries_.data() + start_[r], entries_.data() + start_[r + 1]};
  }
  void push_back(std::initializer_list<Entry> row) {
    entries_.insert(entries_.end(), row.begin(), row.end());
    start_.push_back(entries_.size());
  }
  void push_back(const std::vector<Entry>& row) {
    entries_.insert(entries_.end(), row.begin(), row.end());
    start_.push_back(entries_.size());
  }
  // A row entry by entry: add() its entries, then end_row().
  void add(int c, T v) { entries_.emplace_back(c, std::move(v)); }
  void end_row() { start_.push_back(entries_.size()); }
  void reserve(size_t rows, size_t entries) {
    start_.reserve(rows + 1);
    entries_.reserve(entries);
  }

 private:
  std::vector<Entry> entries_;
  std::vector<size_t> start_{0};
};

template <class T>
struct LpData {
  int cols = 0;
  std::vector<T> col_lo, col_hi;
  SparseRows<T> rows;
  std::vector<T> row_lo, row_hi;
  std::vector<bool> row_lo_inf, row_hi_inf;
  std::vector<T> col_cost;  // objective coefficient of every column (1 unless Model::lambda)
  T offset = 0;             // objective constant sum |p - m| (- lambda . m)
  bool empty = false;       // some X interval is empty: the node is infeasible by its bounds
};

// Edge e of a convex counter-clockwise ring as  nx X + ny Y >= h  (norm1 = |nx| + |ny|).
template <class T>
struct EdgeRow {
  T nx, ny, h, norm1;
};

template <class T>
EdgeRow<T> edge_row(const Ring& ring, size_t e) {
  const Vec2 p = ring[e], q = ring[(e + 1) % ring.size()];
  // Inside is to the left: -(qy-py) X + (qx-px) Y >= -(qy-py) px + (qx-px) py.
  const T nx = -(T(q.y) - T(p.y)), ny = T(q.x) - T(p.x);
  const T h = nx * T(p.x) + ny * T(p.y);
  const T norm1 = T(nx < 0 ? T(-nx) : nx) + T(ny < 0 ? T(-ny) : ny);
  return {nx, ny, h, norm1};
}

// The edge as a row of robot i.
template <class T>
void add_edge_row(const EdgeRow<T>& r, int i, const Model& m, T margin, LpData<T>* lp) {
  lp->rows.push_back(
      {{col_a(i, 0), r.nx}, {col_b(i, 0), -r.nx}, {col_a(i, 1), r.ny}, {col_b(i, 1), -r.ny}});
  lp->row_lo.push_back(r.h + margin * r.norm1 - r.nx * T(m.anchor[i].x) - r.ny * T(m.anchor[i].y));
  lp->row_hi.push_back(T(0));
  lp->row_lo_inf.push_back(false);
  lp->row_hi_inf.push_back(true);
}

// Slanted edges of a convex counter-clockwise ring as rows  nx X + ny Y >= h.
template <class T>
void add_ring_rows(const Ring& ring, int i, const Model& m, T margin, LpData<T>* lp) {
  for (size_t e = 0; e < ring.size(); ++e) {
    const Vec2 p = ring[e], q = ring[(e + 1) % ring.size()];
    if (p.x == q.x || p.y == q.y) continue;
    add_edge_row(edge_row<T>(ring, e), i, m, margin, lp);
  }
}

// The columns' costs and the objective constant (decision-independent): |p - q| - lambda q
// with q = m + a - b, so a costs 1 - lambda and b 1 + lambda, and the constant is
// sum |p - m| - lambda . m.
template <class T>
void add_costs_and_offset(const Model& m, LpData<T>* out) {
  LpData<T>& lp = *out;
  lp.col_cost.assign(lp.cols, T(1));
  const bool linear_term = m.lambda.x != 0 || m.lambda.y != 0;
  if (linear_term)
    for (int i = 0; i < m.n; ++i)
      for (int c = 0; c < 2; ++c) {
        // Both rounded to double first so that every scalar type has the same LP
        // (cluster_cuts.h).
        const double l = c == 0 ? m.lambda.x : m.lambda.y;
        lp.col_cost[col_a(i, c)] = T(1.0 - l);
        lp.col_cost[col_b(i, c)] = T(1.0 + l);
        lp.offset -= T(l) * T(c == 0 ? m.anchor[i].x : m.anchor[i].y);
      }
  for (int i = 0; i < m.n; ++i) {
    const double pc[2] = {m.start[i].x, m.start[i].y};
    const double mc[2] = {m.anchor[i].x, m.anchor[i].y};
    for (int c = 0; c < 2; ++c) {
      const T dev = T(pc[c]) - T(mc[c]);
      lp.offset += dev < 0 ? T(-dev) : T(dev);
    }
  }
}

// A robot's X interval (lo[0], hi[0]) and Y interval (lo[1], hi[1]) before any decision: F's
// bounding box.
template <class T>
void box_interval(const Model& m, T* lo, T* hi) {
  lo[0] = T(m.bbox.min.x);
  hi[0] = T(m.bbox.max.x);
  lo[1] = T(m.bbox.min.y);
  hi[1] = T(m.bbox.max.y);
}

// The interval narrowed to the box of region decision d (kRegion or kOuter), shrunk by margin.
template <class T>
void narrow_to_decision(const Model& m, const Decision& d, T margin, T* lo, T* hi) {
  const Box& b = d.kind == Decision::kRegion ? m.regions[d.k].box : m.outer_pieces[d.k].box;
  lo[0] = std::max<T>(lo[0], T(b.min.x) + margin);
  hi[0] = std::min<T>(hi[0], T(b.max.x) - margin);
  lo[1] = std::max<T>(lo[1], T(b.min.y) + margin);
  hi[1] = std::min<T>(hi[1], T(b.max.y) - margin);
}

// Robot i's X and Y intervals: F's bounding box, then the boxes of the region decisions on
// robot i among decisions, in order (shrunk by margin).
template <class T>
void robot_interval(const Model& m, const std::vector<Decision>& decisions, int i, T margin,
                    T lo[2], T hi[2]) {
  box_interval(m, lo, hi);
  for (const Decision& d : decisions)
    if (d.i == i && (d.kind == Decision::kRegion || d.kind == Decision::kOuter))
      narrow_to_decision(m, d, margin, lo, hi);
}

// Robot i's columns a and b in coordinate c for X in [l, u] (X = anchor + a - b); an empty
// interval makes lp empty and fixes them at 0.
template <class T>
void set_robot_columns(const Model& m, int i, int c, const T& l, const T& u, LpData<T>* out) {
  LpData<T>& lp = *out;
  const T mm = T(c == 0 ? m.anchor[i].x : m.anchor[i].y);
  if (l > u) {
    lp.empty = true;
    lp.col_lo[col_a(i, c)] = lp.col_hi[col_a(i, c)] = T(0);
    lp.col_lo[col_b(i, c)] = lp.col_hi[col_b(i, c)] = T(0);
  } else if (mm < l) {
    lp.col_lo[col_a(i, c)] = l - mm;
    lp.col_hi[col_a(i, c)] = u - mm;
    lp.col_lo[col_b(i, c)] = lp.col_hi[col_b(i, c)] = T(0);
  } else if (mm > u) {
    lp.col_lo[col_a(i, c)] = lp.col_hi[col_a(i, c)] = T(0);
    lp.col_lo[col_b(i, c)] = mm - u;
    lp.col_hi[col_b(i, c)] = mm - l;
  } else {
    lp.col_lo[col_a(i, c)] = T(0);
    lp.col_hi[col_a(i, c)] = u - mm;
    lp.col_lo[col_b(i, c)] = T(0);
    lp.col_hi[col_b(i, c)] = mm - l;
  }
}

// The column-bound decisions on lp's columns (then an empty column makes lp empty).
template <class T>
void apply_column_bounds(const std::vector<Decision>& decisions, LpData<T>* out) {
  LpData<T>& lp = *out;
  bool column_bounds = false;
  for (const Decision& d : decisions) {
    if (d.kind != Decision::kColumnBound) continue;
    column_bounds = true;
    if (d.j == 0)
      lp.col_hi[d.i] = std::min<T>(lp.col_hi[d.i], T(d.v));
    else
      lp.col_lo[d.i] = std::max<T>(lp.col_lo[d.i], T(d.v));
  }
  if (column_bounds)
    for (int c = 0; c < lp.cols; ++c)
      if (lp.col_lo[c] > lp.col_hi[c]) {
        lp.empty = true;
        lp.col_lo[c] = lp.col_hi[c];
      }
}

// Column bounds, costs and the constant offset: each X boxed to F's bounding box, then to
// the boxes of the node's region decisions (shrunk by margin), then the column-bound decisions.
template <class T>
void add_columns(const Model& m, const std::vector<Decision>& decisions, T margin, LpData<T>* out) {
  LpData<T>& lp = *out;
  // X and Y intervals per robot (robot_interval's, in one pass over the decisions).
  std::vector<T> lo(2 * m.n), hi(2 * m.n);
  for (int i = 0; i < m.n; ++i) box_interval(m, &lo[2 * i], &hi[2 * i]);
  for (const Decision& d : decisions)
    if (d.kind == Decision::kRegion || d.kind == Decision::kOuter)
      narrow_to_decision(m, d, margin, &lo[2 * d.i], &hi[2 * d.i]);
  lp.col_lo.resize(lp.cols);
  lp.col_hi.resize(lp.cols);
  add_costs_and_offset(m, &lp);
  for (int i = 0; i < m.n; ++i)
    for (int c = 0; c < 2; ++c) set_robot_columns(m, i, c, lo[2 * i + c], hi[2 * i + c], &lp);
  apply_column_bounds(decisions, &lp);
}

// Centroid rows (when the model has them) and order rows (symmetry.h).
template <class T>
void add_centroid_and_order_rows(const Model& m, LpData<T>* out) {
  LpData<T>& lp = *out;
  // Centroid rows: sum_i (a - b) = N c - sum_i m.
  for (int c = 0; c < (m.centroid_rows ? 2 : 0); ++c) {
    T rhs = T(m.n) * T(c == 0 ? m.com.x : m.com.y);
    for (int i = 0; i < m.n; ++i) {
      lp.rows.add(col_a(i, c), T(1));
      lp.rows.add(col_b(i, c), T(-1));
      rhs -= T(c == 0 ? m.anchor[i].x : m.anchor[i].y);
    }
    lp.rows.end_row();
    lp.row_lo.push_back(rhs);
    lp.row_hi.push_back(rhs);
    lp.row_lo_inf.push_back(false);
    lp.row_hi_inf.push_back(false);
  }
  for (const OrderRow& o : m.order_rows) {
    // Q_hi - Q_lo >= 0 with Q = m + a - b.
    const int c = o.c;
    lp.rows.push_back({{col_a(o.hi, c), T(1)},
                       {col_b(o.hi, c), T(-1)},
                       {col_a(o.lo, c), T(-1)},
                       {col_b(o.lo, c), T(1)}});
    const T mlo(c == 0 ? m.anchor[o.lo].x : m.anchor[o.lo].y);
    const T mhi(c == 0 ? m.anchor[o.hi].x : m.anchor[o.hi].y);
    lp.row_lo.push_back(mlo - mhi);
    lp.row_hi.push_back(T(0));
    lp.row_lo_inf.push_back(false);
    lp.row_hi_inf.push_back(true);
  }
}

// Hull cuts: q_i on the inner side of hull edge e (cuts.h).
template <class T>
void add_hull_rows(const Model& m, LpData<T>* out) {
  LpData<T>& lp = *out;
  // Each hull edge's row data once (the cuts of the robots share a few edges); a scan of
  // the edges seen, so the cost is the cuts', not the hull's (a 20,000-vertex star's hull).
  std::vector<std::pair<int, EdgeRow<T>>> seen;
  for (const auto& [i, e] : m.hull_cuts) {
    size_t k = 0;
    while (k < seen.size() && seen[k].first != e) ++k;
    if (k == seen.size()) {
      if (seen.size() >= 16) {
        add_edge_row(edge_row<T>(m.hull, e), i, m, T(0), &lp);
        continue;
      }
      seen.emplace_back(e, edge_row<T>(m.hull, e));
    }
    add_edge_row(seen[k].second, i, m, T(0), &lp);
  }
}

// Cluster cuts (cluster_cuts.h); margin > 0 (the exact re-solve) loosens them.
template <class T>
void add_cluster_rows(const Model& m, T margin, LpData<T>* out) {
  LpData<T>& lp = *out;
  for (const ClusterCut& cut : m.cluster_cuts) {
    // sum_i (1 - l) a + (1 + l) b >= rhs - sum_i (|p - m| - l m), per coordinate, with the
    // coefficients of the cluster's objective (1 -+ l rounded to double, as there).
    T rhs(cut.rhs);
    for (int i : cut.robots)
      for (int c = 0; c < 2; ++c) {
        const double ld = c == 0 ? cut.lambda.x : cut.lambda.y;
        const T l(ld);
        lp.rows.add(col_a(i, c), T(1.0 - ld));
        lp.rows.add(col_b(i, c), T(1.0 + ld));
        const T pc(c == 0 ? m.start[i].x : m.start[i].y),
            mc(c == 0 ? m.anchor[i].x : m.anchor[i].y);
        const T dev = pc - mc;
        rhs -= (dev < 0 ? T(-dev) : dev) - l * mc;
      }
    // The exact re-solve (margin > 0) drops the cut by far more than the margin: it is no
    // constraint of the formation, and tight it would leave no room for the margin.
    if (margin > T(0)) rhs -= T(1e-7);
    lp.rows.end_row();
    lp.row_lo.push_back(rhs);
    lp.row_hi.push_back(T(0));
    lp.row_lo_inf.push_back(false);
    lp.row_hi_inf.push_back(true);
  }
}

// The rows of the node's decisions, in order: region and outer pieces' slanted edges, hole
// edges, spacing half-planes (column bounds are add_columns').
template <class T>
void add_decision_rows(const Model& m, const std::vector<Decision>& decisions, T margin,
                       LpData<T>* out) {
  LpData<T>& lp = *out;
  for (const Decision& d : decisions) {
    if (d.kind == Decision::kColumnBound) continue;
    if (d.kind == Decision::kRegion) {
      if (!m.regions[d.k].ring.empty()) add_ring_rows(m.regions[d.k].ring, d.i, m, margin, &lp);
      continue;
    }
    if (d.kind == Decision::kOuter) {
      add_ring_rows(m.outer_pieces[d.k].ring, d.i, m, margin, &lp);
      continue;
    }
    if (d.kind == Decision::kHoleEdge) {
      // Outside edge (p, q) of a counter-clockwise piece: (qy-py) X - (qx-px) Y >= same at p.
      const Ring& ring = m.hole_pieces[d.k];
      const Vec2 p = ring[d.j], q = ring[(d.j + 1) % ring.size()];
      const T nx = T(q.y) - T(p.y), ny = -(T(q.x) - T(p.x));
      const T h = nx * T(p.x) + ny * T(p.y);
      const T norm1 = T(nx < 0 ? T(-nx) : nx) + T(ny < 0 ? T(-ny) : ny);
      lp.rows.push_back({{col_a(d.i, 0), nx},
                         {col_b(d.i, 0), T(-nx)},
                         {col_a(d.i, 1), ny},
                         {col_b(d.i, 1), T(-ny)}});
      lp.row_lo.push_back(h + margin * norm1 - nx * T(m.anchor[d.i].x) - ny * T(m.anchor[d.i].y));
      lp.row_hi.push_back(T(0));
      lp.row_lo_inf.push_back(false);
      lp.row_hi_inf.push_back(true);
      continue;
    }
    // Spacing: n . (q_i - q_j) >= s, margin scaled by |n|_1 so it is a distance.
    const Vec2 nd = m.facets[d.k];
    const T nx(nd.x), ny(nd.y);
    if (nd.x != 0) {
      lp.rows.add(col_a(d.i, 0), nx);
      lp.rows.add(col_b(d.i, 0), T(-nx));
      lp.rows.add(col_a(d.j, 0), T(-nx));
      lp.rows.add(col_b(d.j, 0), nx);
    }
    if (nd.y != 0) {
      lp.rows.add(col_a(d.i, 1), ny);
      lp.rows.add(col_b(d.i, 1), T(-ny));
      lp.rows.add(col_a(d.j, 1), T(-ny));
      lp.rows.add(col_b(d.j, 1), ny);
    }
    const T norm1 = T(nx < 0 ? T(-nx) : nx) + T(ny < 0 ? T(-ny) : ny);
    lp.rows.end_row();
    lp.row_lo.push_back(T(m.spacing) + margin * norm1 -
                        nx * (T(m.anchor[d.i].x) - T(m.anchor[d.j].x)) -
                        ny * (T(m.anchor[d.i].y) - T(m.anchor[d.j].y)));
    lp.row_hi.push_back(T(0));
    lp.row_lo_inf.push_back(false);
    lp.row_hi_inf.push_back(true);
  }
}

// The rows of the model that no decision changes (centroid and order rows, hull and cluster
// cuts, at margin 0), in build_lp's order: built once, they serve every node of a model that
// gets no new cuts (IntervalRowsCache, exact.h).
template <class T>
LpData<T> node_independent_rows(const Model& m) {
  LpData<T> lp;
  lp.cols = 4 * m.n;
  add_centroid_and_order_rows(m, &lp);
  add_hull_rows(m, &lp);
  add_cluster_rows(m, T(0), &lp);
  return lp;
}

// lp's columns (bounds, costs, offset, empty) built again for decisions, which add no rows to
// those lp was built for (column bounds): then lp is build_lp(m, decisions), to the bit.
template <class T>
void rebuild_columns(const Model& m, const std::vector<Decision>& decisions, LpData<T>* lp) {
  lp->offset = T(0);
  lp->empty = false;
  add_columns(m, decisions, T(0), lp);
}

// The LP of a node: the relaxation (bounding box, centroid rows) plus the node's
// decisions, in order, so a parent's rows are a prefix of its children's. margin tightens every
// decision (boxes shrink, spacing grows) for the exact repair; 0 otherwise.
template <class T>
LpData<T> build_lp(const Model& m, const std::vector<Decision>& decisions, T margin = T(0)) {
  LpData<T> lp;
  lp.cols = 4 * m.n;
  {
    size_t cut_entries = 0;
    for (const ClusterCut& cut : m.cluster_cuts) cut_entries += 4 * cut.robots.size();
    const size_t rows =
        2 + m.order_rows.size() + m.hull_cuts.size() + m.cluster_cuts.size() + 2 * decisions.size();
    lp.rows.reserve(rows, 4 * m.n + 4 * rows + cut_entries);
    lp.row_lo.reserve(rows);
    lp.row_hi.reserve(rows);
    lp.row_lo_inf.reserve(rows);
    lp.row_hi_inf.reserve(rows);
  }
  add_columns(m, decisions, margin, &lp);
  add_centroid_and_order_rows(m, &lp);
  add_hull_rows(m, &lp);
  add_cluster_rows(m, margin, &lp);
  add_decision_rows(m, decisions, margin, &lp);
  return lp;
}

}  // namespace formbench::milp::detail
