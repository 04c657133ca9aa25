#include "exact.h"

#include <algorithm>
#include <cmath>

#include <gmpxx.h>

#include "exact_lp.h"
#include "formbench/milp/formation.h"
#include "node_lp.h"
#include "rounding.h"

namespace formbench::milp::detail {
namespace {

using Q = mpq_class;

double round_down(const Q& q) {
  double d = q.get_d();
  if (Q(d) > q) d = std::nextafter(d, -HUGE_VAL);
  return d;
}

Q abs_q(const Q& q) { return q < 0 ? Q(-q) : q; }

// Exact point in polygon with holes, boundary included.
bool on_segment(const Q& px, const Q& py, Vec2 a, Vec2 b) {
  const Q ax(a.x), ay(a.y), bx(b.x), by(b.y);
  if ((bx - ax) * (py - ay) - (by - ay) * (px - ax) != 0) return false;
  return px >= std::min(ax, bx) && px <= std::max(ax, bx) && py >= std::min(ay, by) &&
         py <= std::max(ay, by);
}
double round_up(const Q& q) {
  double d = q.get_d();
  if (Q(d) < q) d = std::nextafter(d, HUGE_VAL);
  return d;
}

// 1 inside, 0 on the boundary, -1 outside.
int ring_side(const Ring& ring, const Q& px, const Q& py) {
  bool in = false;
  const size_t k = ring.size();
  // py lies in [lo, hi] (doubles): an edge with both ends strictly below lo or strictly above hi
  // neither contains the point nor crosses its horizontal line, which double comparisons decide
  // exactly. Only the few edges near that line need rational arithmetic, so a 20,000-vertex
  // ring costs 20,000 comparisons instead of 20,000 rational cross products (issue 11: the
  // certificate of a 20,000-vertex star took 1 s of a 1 s time limit).
  const double lo = round_down(py), hi = round_up(py);
  for (size_t e = 0; e < k; ++e) {
    const Vec2 a = ring[e], b = ring[(e + 1) % k];
    if ((a.y < lo && b.y < lo) || (a.y > hi && b.y > hi)) continue;
    if (on_segment(px, py, a, b)) return 0;
    const Q ay(a.y), by(b.y);
    if ((ay > py) != (by > py)) {
      const Q xint = Q(a.x) + (py - ay) * (Q(b.x) - Q(a.x)) / (by - ay);
      if (px < xint) in = !in;
    }
  }
  return in ? 1 : -1;
}
bool footprint_contains(const Footprint& f, const Q& px, const Q& py) {
  const int outer = ring_side(f.outer(), px, py);
  if (outer < 0) return false;
  if (outer == 0) return true;
  for (const Ring& h : f.holes())
    if (ring_side(h, px, py) > 0) return false;
  return true;
}

std::string exact_violation(const Instance& inst, const std::vector<Q>& xs,
                            const std::vector<Q>& ys, int k_facets) {
  const size_t n = inst.robots.size();
  if (xs.size() != n || ys.size() != n) return "wrong number of targets";
  Q sx = 0, sy = 0;
  for (size_t i = 0; i < n; ++i) {
    sx += xs[i];
    sy += ys[i];
    if (!footprint_contains(inst.footprint, xs[i], ys[i]))
      return "target " + std::to_string(i) + " lies outside the footprint";
  }
  if (sx != Q(inst.com.x) * static_cast<long>(n) || sy != Q(inst.com.y) * static_cast<long>(n))
    return "the targets' centroid is not the CoM";
  const Q s(inst.spacing);
  const std::vector<Vec2> normals = spacing_normals(k_facets);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      bool apart = false;
      if (k_facets == 4) {
        apart = abs_q(xs[i] - xs[j]) >= s || abs_q(ys[i] - ys[j]) >= s;
      } else {
        for (const Vec2& nk : normals)
          if (Q(nk.x) * (xs[i] - xs[j]) + Q(nk.y) * (ys[i] - ys[j]) >= s) apart = true;
      }
      if (!apart)
        return "targets " + std::to_string(i) + " and " + std::to_string(j) +
               " are closer than the spacing";
    }
  return "";
}

}  // namespace

bool exact_footprint_contains(const Footprint& f, const mpq_class& x, const mpq_class& y) {
  return footprint_contains(f, x, y);
}

namespace {

// Row part of the Neumaier-Shcherbina bound over any scalar: d = c - A^T y and
// offset + sum_r y_r * (the row side y_r's sign allows), y clamped to that sign. False when a
// dual is not finite.
template <class T>
bool ns_rows(const LpData<T>& lp, const Eigen::VectorXd& row_dual, std::vector<T>* d, T* total) {
  *d = lp.col_cost;
  *total = lp.offset;
  for (size_t r = 0; r < lp.rows.size(); ++r) {
    double y = row_dual[static_cast<Eigen::Index>(r)];
    if (!std::isfinite(y)) return false;
    if (y > 0 && lp.row_lo_inf[r]) y = 0;
    if (y < 0 && lp.row_hi_inf[r]) y = 0;
    if (y == 0) continue;
    const T yt(y);
    for (const auto& [c, v] : lp.rows[r]) (*d)[c] -= yt * v;
    *total += yt * (y > 0 ? lp.row_lo[r] : lp.row_hi[r]);
  }
  return true;
}

}  // namespace

namespace {

// Enclosures of base_j + sum_r w_r A_rj for every column j and of offset - sum_r w_r side_r,
// over the rows of one or more LpData<Interval> blocks (a node's LP as its node-independent
// rows and its own), where side_r is the row's upper side when w_r > 0 and its lower side when
// w_r < 0, and w_r is taken as 0 when that side is infinite. The Neumaier-Shcherbina bound
// (w = -y: d = c - A^T y, offset + y^T side) and the Farkas check (w = +-ray) are both such
// combinations.
//
// Each sum runs in plain floating point, p_k = fl(w_k lo_k), s_k = fl(s_{k-1} + p_k) (lo_k the
// lower end of the entry's enclosure), with an a-priori bound on what that misses instead of
// an outward-rounded interval product and sum per entry (those were 15 % of a certified scene
// N = 20 run). With a_k = lo_k + t_k, 0 <= t_k <= hi_k - lo_k, the exact sum is
//   base_lo + t_base + sum_k w_k lo_k + sum_k w_k t_k,
// and a rounded-to-nearest operation with result r errs by at most u |r| + eta (u = 2^-53,
// eta = 2^-1075 below the normal range), so the exact value lies within
//   E = u sum_k (|p_k| + |s_k|) + 2 K eta + (base_hi - base_lo) + sum_k |w_k| (hi_k - lo_k)
// of s_K. The sums in E are of nonnegative terms computed in floating point: each of the at
// most 2 K + 4 operations behind a term of E loses at most a factor (1 + u), and
// F = 1 + 8 (K + 4) u covers all of them, and 2 K eta, once u sum (|p_k| + |s_k|) is floored at
// u 2^-800 (a normal number). The enclosure is [s_K - F E, s_K + F E], rounded outward.
class RowCombination {
 public:
  RowCombination(const std::vector<Interval>& base, const Interval& offset)
      : cols_(base.size()), base_(&base), offset_(offset) {
    for (size_t j = 0; j < base.size(); ++j) cols_[j].s = base[j].lo();
    total_.s = offset.lo();
  }

  // Adds the rows of lp with weights weight(first + r); false when a weight is not finite.
  template <class Weight>
  bool add(const LpData<Interval>& lp, const Weight& weight, Eigen::Index first) {
    for (size_t r = 0; r < lp.rows.size(); ++r) {
      const double w = weight(first + static_cast<Eigen::Index>(r));
      if (!std::isfinite(w)) return false;
      if (w == 0 || (w > 0 ? lp.row_hi_inf[r] : lp.row_lo_inf[r])) continue;
      for (const auto& [c, v] : lp.rows[r]) term(cols_[c], w, v);
      term(total_, -w, w > 0 ? lp.row_hi[r] : lp.row_lo[r]);
    }
    return true;
  }

  Interval column(size_t j) const { return enclose(cols_[j], (*base_)[j]); }
  Interval total() const { return enclose(total_, offset_); }

 private:
  struct Sum {
    double s = 0, abs = 0, width = 0;
    long terms = 0;
  };
  static void term(Sum& a, double w, const Interval& v) {
    const double p = w * v.lo();
    a.s += p;
    a.abs += std::fabs(p) + std::fabs(a.s);
    if (v.hi() != v.lo()) a.width += std::fabs(w) * (v.hi() - v.lo());
    ++a.terms;
  }
  static Interval enclose(const Sum& a, const Interval& base) {
    if (a.terms == 0) return base;
    const double u = std::ldexp(1.0, -53);
    const double f = 1 + std::ldexp(static_cast<double>(a.terms + 4), -50);
    const double e =
        (u * std::max(a.abs, std::ldexp(1.0, -800)) + a.width + (base.hi() - base.lo())) * f;
    return Interval(a.s) + Interval(-e, e);
  }

  std::vector<Sum> cols_;
  const std::vector<Interval>* base_;
  Interval offset_;
  Sum total_;
};

}  // namespace

double rational_safe_bound(const Model& m, const std::vector<Decision>& decisions,
                           const Eigen::VectorXd& row_dual) {
  const LpData<Q> lp = build_lp<Q>(m, decisions);
  if (lp.empty) return HUGE_VAL;
  if (static_cast<size_t>(row_dual.size()) != lp.rows.size()) return -HUGE_VAL;
  std::vector<Q> d;
  Q total;
  if (!ns_rows(lp, row_dual, &d, &total)) return -HUGE_VAL;
  for (int j = 0; j < lp.cols; ++j) total += d[j] * (d[j] > 0 ? lp.col_lo[j] : lp.col_hi[j]);
  return round_down(total);
}

double IntervalBound::sum_down() const {
  double s = rows_lo;
  for (double t : term_lo) s = Interval::add_down(s, t);
  return s;
}

namespace {

// The node LP of decisions as the interval bounds read it: its columns (own) and its rows in
// order as blocks, from the cache (node-independent rows, then one block per decision) or, with
// no cache or an undecided block, own built whole.
struct IntervalNodeLp {
  LpData<Interval> own;
  std::vector<const LpData<Interval>*> blocks;
  Eigen::Index rows = 0;

  IntervalNodeLp(const Model& m, const std::vector<Decision>& decisions, IntervalRowsCache* cache) {
    if (cache && cache->node_rows(m, decisions, &blocks)) {
      if (!cache->node_columns(m, decisions, &own)) {
        own.cols = 4 * m.n;
        add_columns(m, decisions, Interval(0), &own);
      }
    } else {
      own = build_lp<Interval>(m, decisions);
      blocks.assign(1, &own);
    }
    for (const LpData<Interval>* b : blocks) rows += static_cast<Eigen::Index>(b->rows.size());
  }
  // The weighted rows into c, block after block; false when a weight is not finite.
  template <class Weight>
  bool add_rows(RowCombination& c, const Weight& weight) const {
    Eigen::Index first = 0;
    for (const LpData<Interval>* b : blocks) {
      if (!c.add(*b, weight, first)) return false;
      first += static_cast<Eigen::Index>(b->rows.size());
    }
    return true;
  }
};

}  // namespace

IntervalBound interval_bound(const Model& m, const std::vector<Decision>& decisions,
                             const Eigen::VectorXd& row_dual, IntervalRowsCache* cache) {
  IntervalBound out;
  bool& undecided = IntervalFlag::undecided();
  undecided = false;
  IntervalNodeLp node(m, decisions, cache);
  LpData<Interval>& lp = node.own;
  if (undecided) return out;
  if (lp.empty) {
    out.ok = out.empty = true;
    return out;
  }
  if (row_dual.size() != node.rows) return out;
  // d = c - A^T y and offset + sum_r y_r (side): the combination with weights -y.
  RowCombination c(lp.col_cost, lp.offset);
  if (!node.add_rows(c, [&](Eigen::Index r) { return -row_dual[r]; })) return out;
  out.rows_lo = c.total().lo();
  out.d.resize(lp.cols);
  out.term_lo.resize(lp.cols);
  for (int j = 0; j < lp.cols; ++j) {
    out.d[j] = c.column(j);
    out.term_lo[j] = Interval::min_product(out.d[j], lp.col_lo[j], lp.col_hi[j]);
  }
  out.col_lo = std::move(lp.col_lo);
  out.col_hi = std::move(lp.col_hi);
  out.ok = !undecided;
  return out;
}

namespace {

// Runs build with the interval flag cleared and restores it after: whether build decided every
// comparison.
template <class Build>
bool decided(const Build& build) {
  bool& undecided = IntervalFlag::undecided();
  const bool before = undecided;
  undecided = false;
  build();
  const bool ok = !undecided;
  undecided = before;
  return ok;
}

bool same_point(Vec2 p, Vec2 q) { return p.x == q.x && p.y == q.y; }

bool same_points(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), same_point);
}

}  // namespace

const LpData<Interval>* IntervalRowsCache::rows(const Model& m) {
  check_model(m);
  auto same_order = [](const OrderRow& a, const OrderRow& b) {
    return a.lo == b.lo && a.hi == b.hi && a.c == b.c;
  };
  auto same_cut = [](const ClusterCut& a, const ClusterCut& b) {
    return a.robots == b.robots && a.lambda.x == b.lambda.x && a.lambda.y == b.lambda.y &&
           a.rhs == b.rhs;
  };
  const bool same = built_ && centroid_rows_ == m.centroid_rows && hull_cuts_ == m.hull_cuts &&
                    std::equal(order_rows_.begin(), order_rows_.end(), m.order_rows.begin(),
                               m.order_rows.end(), same_order) &&
                    std::equal(cluster_cuts_.begin(), cluster_cuts_.end(), m.cluster_cuts.begin(),
                               m.cluster_cuts.end(), same_cut);
  if (!same) {
    decided_ = decided([&] { rows_ = node_independent_rows<Interval>(m); });
    built_ = true;
    centroid_rows_ = m.centroid_rows;
    order_rows_ = m.order_rows;
    hull_cuts_ = m.hull_cuts;
    cluster_cuts_ = m.cluster_cuts;
  }
  return decided_ ? &rows_ : nullptr;
}

size_t IntervalRowsCache::KeyHash::operator()(const Key& key) const {
  size_t h = static_cast<size_t>(key.kind);
  for (int v : {key.i, key.j, key.k}) h = h * 1000003u ^ static_cast<size_t>(v);
  return h;
}

void IntervalRowsCache::check_model(const Model& m) {
  const size_t pieces[3] = {m.regions.size(), m.outer_pieces.size(), m.hole_pieces.size()};
  if (same_points(anchor_, m.anchor) && same_points(facets_, m.facets) && spacing_ == m.spacing &&
      com_.x == m.com.x && com_.y == m.com.y && std::equal(pieces, pieces + 3, pieces_))
    return;
  decision_rows_.clear();
  built_ = false;
  columns_built_ = false;
  anchor_ = m.anchor;
  com_ = m.com;
  facets_ = m.facets;
  spacing_ = m.spacing;
  std::copy(pieces, pieces + 3, pieces_);
}

bool IntervalRowsCache::node_columns(const Model& m, const std::vector<Decision>& decisions,
                                     LpData<Interval>* own) {
  check_model(m);  // a change of the anchors drops the kept columns too
  if (!columns_built_ || !same_points(columns_start_, m.start) ||
      !same_point(columns_bbox_.min, m.bbox.min) || !same_point(columns_bbox_.max, m.bbox.max) ||
      !same_point(columns_lambda_, m.lambda)) {
    columns_ = LpData<Interval>{};
    columns_.cols = 4 * m.n;
    columns_decided_ =
        decided([&] { add_columns(m, std::vector<Decision>{}, Interval(0), &columns_); });
    columns_built_ = true;
    columns_start_ = m.start;
    columns_bbox_ = m.bbox;
    columns_lambda_ = m.lambda;
  }
  if (!columns_decided_) return false;
  own->cols = columns_.cols;
  own->col_lo = columns_.col_lo;
  own->col_hi = columns_.col_hi;
  own->col_cost = columns_.col_cost;
  own->offset = columns_.offset;
  own->empty = columns_.empty;
  touched_.assign(static_cast<size_t>(m.n), 0);
  for (const Decision& d : decisions) {
    if ((d.kind != Decision::kRegion && d.kind != Decision::kOuter) || touched_[d.i]) continue;
    touched_[d.i] = 1;
    Interval lo[2], hi[2];
    robot_interval(m, decisions, d.i, Interval(0), lo, hi);
    for (int c = 0; c < 2; ++c) set_robot_columns(m, d.i, c, lo[c], hi[c], own);
  }
  apply_column_bounds(decisions, own);
  return true;
}

bool IntervalRowsCache::node_rows(const Model& m, const std::vector<Decision>& decisions,
                                  std::vector<const LpData<Interval>*>* blocks) {
  blocks->clear();
  const LpData<Interval>* fixed = rows(m);
  if (!fixed) return false;
  blocks->push_back(fixed);
  for (const Decision& d : decisions) {
    if (d.kind == Decision::kColumnBound) continue;
    auto [it, added] = decision_rows_.try_emplace(Key{d.kind, d.i, d.j, d.k});
    Block& b = it->second;
    if (added) {
      b.rows.cols = 4 * m.n;
      b.decided =
          decided([&] { add_decision_rows(m, std::vector<Decision>{d}, Interval(0), &b.rows); });
    }
    if (!b.decided) return false;
    blocks->push_back(&b.rows);
  }
  return true;
}

double safe_bound(const Model& m, const std::vector<Decision>& decisions,
                  const Eigen::VectorXd& row_dual, IntervalRowsCache* cache) {
  const IntervalBound ib = interval_bound(m, decisions, row_dual, cache);
  if (ib.ok && ib.empty) return HUGE_VAL;
  if (ib.ok) {
    IntervalFlag::undecided() = false;
    const double b = ib.sum_down();
    if (!IntervalFlag::undecided()) return b;
  }
  return rational_safe_bound(m, decisions, row_dual);
}

namespace {

// One sign of a Farkas ray: g = sign * A^T y and -sign * y^T (row side), y clamped so that the
// row part is bounded below. False when an entry is not finite.
template <class T>
bool farkas_rows(const LpData<T>& lp, const Eigen::VectorXd& ray, int sign, std::vector<T>* g,
                 T* total) {
  g->assign(lp.cols, T(0));
  *total = T(0);
  for (size_t r = 0; r < lp.rows.size(); ++r) {
    double y = sign * ray[static_cast<Eigen::Index>(r)];
    if (!std::isfinite(y)) return false;
    // -y s >= ... needs s bounded above when y > 0 and below when y < 0.
    if (y > 0 && lp.row_hi_inf[r]) y = 0;
    if (y < 0 && lp.row_lo_inf[r]) y = 0;
    if (y == 0) continue;
    const T yt(y);
    for (const auto& [c, v] : lp.rows[r]) (*g)[c] += yt * v;
    *total -= yt * (y > 0 ? lp.row_hi[r] : lp.row_lo[r]);
  }
  return true;
}

}  // namespace

// Whether intervals prove the ray: min over the boxes of g^T x - y^T s > 0 for either sign.
bool interval_infeasible(const Model& m, const std::vector<Decision>& decisions,
                         const Eigen::VectorXd& ray, IntervalRowsCache* cache) {
  bool& undecided = IntervalFlag::undecided();
  undecided = false;
  const IntervalNodeLp node(m, decisions, cache);
  const LpData<Interval>& lp = node.own;
  if (undecided) return false;
  if (lp.empty) return true;
  if (ray.size() != node.rows) return false;
  const std::vector<Interval> zero(lp.cols, Interval(0));
  for (int sign : {1, -1}) {
    // g = sign A^T y and -sign y^T (side): the combination with weights sign y.
    RowCombination c(zero, Interval(0));
    if (!node.add_rows(c, [&](Eigen::Index r) { return sign * ray[r]; })) return false;
    double lo = c.total().lo();
    for (int j = 0; j < lp.cols; ++j)
      lo = Interval::add_down(lo, Interval::min_product(c.column(j), lp.col_lo[j], lp.col_hi[j]));
    if (!undecided && lo > 0) return true;
  }
  return false;
}

double safe_infeasibility(const Model& m, const std::vector<Decision>& decisions,
                          const Eigen::VectorXd& ray, IntervalRowsCache* cache) {
  if (interval_infeasible(m, decisions, ray, cache)) return HUGE_VAL;
  return rational_safe_infeasibility(m, decisions, ray);
}

double rational_safe_infeasibility(const Model& m, const std::vector<Decision>& decisions,
                                   const Eigen::VectorXd& ray) {
  const LpData<Q> lp = build_lp<Q>(m, decisions);
  if (lp.empty) return HUGE_VAL;
  if (static_cast<size_t>(ray.size()) != lp.rows.size()) return -HUGE_VAL;
  // For either sign of the ray: 0 = y^T (A x - s) must be impossible over the boxes.
  for (int sign : {1, -1}) {
    std::vector<Q> g;
    Q total;
    if (!farkas_rows(lp, ray, sign, &g, &total)) return -HUGE_VAL;
    for (int j = 0; j < lp.cols; ++j) total += g[j] * (g[j] > 0 ? lp.col_lo[j] : lp.col_hi[j]);
    if (total > 0) return HUGE_VAL;
  }
  return -HUGE_VAL;
}

namespace {

// Solves the basis exactly: nonbasic variables at their bounds, basic columns from the rows
// whose logical is nonbasic (a square system), by Gaussian elimination over the rationals.
bool exact_basic_solution(const LpData<Q>& lp, const Basis& basis, std::vector<Q>* x) {
  const int n = lp.cols, m = static_cast<int>(lp.rows.size());
  x->assign(n, Q(0));
  std::vector<int> basic_cols, tight_rows;
  std::vector<int> pos(n, -1);
  for (int j = 0; j < n; ++j) {
    if (basis[j] == VarStatus::kBasic) {
      pos[j] = static_cast<int>(basic_cols.size());
      basic_cols.push_back(j);
    } else {
      (*x)[j] = basis[j] == VarStatus::kAtUpper ? lp.col_hi[j] : lp.col_lo[j];
    }
  }
  for (int r = 0; r < m; ++r)
    if (basis[n + r] != VarStatus::kBasic) tight_rows.push_back(r);
  const int k = static_cast<int>(basic_cols.size());
  if (static_cast<int>(tight_rows.size()) != k) return false;
  std::vector<std::vector<Q>> a(k, std::vector<Q>(k + 1, Q(0)));
  for (int t = 0; t < k; ++t) {
    const int r = tight_rows[t];
    const bool upper = basis[n + r] == VarStatus::kAtUpper;
    if (upper ? lp.row_hi_inf[r] : lp.row_lo_inf[r]) return false;
    Q rhs = upper ? lp.row_hi[r] : lp.row_lo[r];
    for (const auto& [c, v] : lp.rows[r]) {
      if (pos[c] >= 0)
        a[t][pos[c]] += v;
      else
        rhs -= v * (*x)[c];
    }
    a[t][k] = rhs;
  }
  for (int c = 0; c < k; ++c) {
    int p = -1;
    for (int r = c; r < k; ++r)
      if (a[r][c] != 0) {
        p = r;
        break;
      }
    if (p < 0) return false;
    std::swap(a[p], a[c]);
    for (int r = 0; r < k; ++r) {
      if (r == c || a[r][c] == 0) continue;
      const Q f = a[r][c] / a[c][c];
      for (int cc = c; cc <= k; ++cc) a[r][cc] -= f * a[c][cc];
    }
  }
  for (int c = 0; c < k; ++c) (*x)[basic_cols[c]] = a[c][k] / a[c][c];
  return true;
}

// Adds to *dec, for every robot without a region decision whose point test[i] is within near of
// leaving every region, the region in which q[i] is deepest, and for every pair without a spacing
// decision whose test points are within near of the spacing, the facet along which q's are
// farthest apart (q: the incumbent; test: q itself, or an exact LP point of *dec).
void complete_decisions(const Model& m, const std::vector<Vec2>& q, const std::vector<Vec2>& test,
                        double near, std::vector<Decision>* dec) {
  std::vector<char> region_fixed(m.n, 0), pair_fixed(m.n * m.n, 0);
  for (const Decision& d : *dec) {
    if (d.kind == Decision::kRegion)
      region_fixed[d.i] = 1;
    else if (d.kind == Decision::kSpacing)
      pair_fixed[d.i * m.n + d.j] = 1;
  }
  // The region in which p is deepest and its slack (of its tightest side).
  auto deepest = [&](Vec2 p) {
    std::pair<int, double> best{-1, -HUGE_VAL};
    for (int k = 0; k < static_cast<int>(m.regions.size()); ++k) {
      const Region& r = m.regions[k];
      double slack =
          std::min({p.x - r.box.min.x, r.box.max.x - p.x, p.y - r.box.min.y, r.box.max.y - p.y});
      for (size_t e = 0; e < r.ring.size(); ++e) {
        const Vec2 a = r.ring[e], b = r.ring[(e + 1) % r.ring.size()];
        slack = std::min(slack, cross(b - a, p - a) / norm(b - a));
      }
      if (slack > best.second) best = {k, slack};
    }
    return best;
  };
  // The facet along which d is widest and its width.
  auto widest = [&](Vec2 d) {
    std::pair<int, double> best{0, -HUGE_VAL};
    for (int f = 0; f < static_cast<int>(m.facets.size()); ++f) {
      const double w = dot(m.facets[f], d);
      if (w > best.second) best = {f, w};
    }
    return best;
  };
  const bool same = &test == &q;  // the first completion: the choice is the test's own
  for (int i = 0; i < m.n; ++i) {
    if (region_fixed[i]) continue;
    const std::pair<int, double> at_test = deepest(test[i]);
    if (at_test.second >= near) continue;
    const int k = same ? at_test.first : deepest(q[i]).first;
    if (k >= 0) dec->push_back({Decision::kRegion, i, -1, k});
  }
  for (int i = 0; i < m.n; ++i)
    for (int j = i + 1; j < m.n; ++j) {
      if (pair_fixed[i * m.n + j]) continue;
      const std::pair<int, double> at_test = widest(test[i] - test[j]);
      if (at_test.second - m.spacing >= near) continue;
      dec->push_back({Decision::kSpacing, i, j, same ? at_test.first : widest(q[i] - q[j]).first});
    }
}

}  // namespace

ExactSolution certify_incumbent(const Model& m, const Instance& inst,
                                const std::vector<Decision>& decisions, const Basis& basis,
                                int rows, const Eigen::VectorXd& x, double tol,
                                const LpSettings& lps) {
  ExactSolution out;
  (void)tol;
  std::vector<Vec2> q(m.n);
  for (int i = 0; i < m.n; ++i)
    q[i] = {m.anchor[i].x + x[col_a(i, 0)] - x[col_b(i, 0)],
            m.anchor[i].y + x[col_a(i, 1)] - x[col_b(i, 1)]};
  // Complete the decisions near active constraints.
  const double near = 1e-7;
  std::vector<Decision> dec = decisions;
  complete_decisions(m, q, q, near, &dec);
  // Five tries, the first whose exact point passes the checker wins:
  //  0. margin 0, primal tolerance 1e-13;
  //  1. margin 0, primal tolerance 0: a basic variable a rounding outside its bound (accepted at
  //     1e-13) then leaves the basis, so the exact point lies on that bound;
  //  2. margin 1e-11 (it must exceed the tolerance, or the LP may "satisfy" the tightened
  //     constraint by violating it within tolerance);
  //  3. the margin without the column bounds, restrictions of the search (the optimal-face
  //     search's fixings) and not constraints of the formation: with a cut row tight they can
  //     leave the margin no room. Dropping bounds of nonbasic columns keeps the basis optimal.
  //  4. (below) the LP without the column bounds at margin 0, solved exactly by esolver.
  LpSettings tight = lps;
  std::vector<Decision> no_bounds;
  for (const Decision& d : dec)
    if (d.kind != Decision::kColumnBound) no_bounds.push_back(d);
  // The targets X = m + a - b of an exact LP point xq.
  auto targets = [&](const std::vector<Q>& xq, std::vector<Q>* xs, std::vector<Q>* ys) {
    xs->resize(m.n);
    ys->resize(m.n);
    for (int i = 0; i < m.n; ++i) {
      (*xs)[i] = Q(m.anchor[i].x) + xq[col_a(i, 0)] - xq[col_b(i, 0)];
      (*ys)[i] = Q(m.anchor[i].y) + xq[col_a(i, 1)] - xq[col_b(i, 1)];
    }
  };
  // Exact targets xs, ys of decisions d (margin 0 or the margin): out, when they pass the checker.
  auto accept = [&](const std::vector<Decision>& d, std::vector<Q> xs, std::vector<Q> ys) {
    if (!exact_violation(inst, xs, ys, static_cast<int>(m.facets.size())).empty()) return false;
    out.feasible = true;
    // Doubles a user can take: each exact point rounded into F (exactly and by lib's contains),
    // moving towards the inside of its region when the nearest double falls outside.
    std::vector<Vec2> toward(m.n);
    for (int i = 0; i < m.n; ++i) toward[i] = {nearest_double(xs[i]), nearest_double(ys[i])};
    for (const Decision& e : d)
      if (e.kind == Decision::kRegion) toward[e.i] = region_interior_point(m.regions[e.k]);
    Q obj = 0;
    for (int i = 0; i < m.n; ++i) {
      obj += abs_q(Q(inst.robots[i].x) - xs[i]) + abs_q(Q(inst.robots[i].y) - ys[i]);
      out.targets.push_back(round_into_footprint(inst.footprint, xs[i], ys[i], toward[i]));
      xs[i].canonicalize();
      ys[i].canonicalize();
      out.exact_targets.push_back({xs[i].get_str(), ys[i].get_str()});
    }
    out.objective = nearest_double(obj);
    return true;
  };
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double margin = attempt <= 1 ? 0.0 : 1e-11;
    tight.primal_feasibility_tolerance = attempt == 1 ? 0.0 : 1e-13;
    if (attempt == 3) {
      if (no_bounds.size() == dec.size()) break;
      dec = no_bounds;
    }
    const LpData<double> dd = build_lp<double>(m, dec, margin);
    if (dd.empty) continue;
    const int nr = static_cast<int>(dd.rows.size());
    const LpProblem p = to_problem(dd);
    const Basis warm = extend_basis(basis, dd.cols, rows, nr);
    const LpResult lr = solve_lp(p, &warm, tight);
    out.lp_iterations += lr.iterations;
    if (lr.status != LpStatus::kOptimal) continue;
    std::vector<Q> xq, xs, ys;
    if (!exact_basic_solution(build_lp<Q>(m, dec, Q(margin)), lr.basis, &xq)) continue;
    targets(xq, &xs, &ys);
    if (accept(dec, std::move(xs), std::move(ys))) return out;
  }
  // 4. The LP of the decisions without the search's column bounds, margin 0, solved exactly
  //    (exact_lp.h, esolver, at most 5 s a round): on rigid formations no basis of the
  //    floating-point solver solves exactly into a feasible point.
  //    The LP's optimum need not be the incumbent's point: where it leaves F or brings a pair
  //    closer than the spacing, the incumbent's choice there joins the decisions (a few rounds).
  std::vector<Decision> ex = no_bounds;
  for (int round = 0; round < 8; ++round) {
    std::vector<Q> xq, xs, ys;
    if (!solve_exact_lp(build_lp<Q>(m, ex), &xq, 5.0)) break;
    targets(xq, &xs, &ys);
    std::vector<Vec2> p(m.n);
    for (int i = 0; i < m.n; ++i) p[i] = {nearest_double(xs[i]), nearest_double(ys[i])};
    if (accept(ex, std::move(xs), std::move(ys))) return out;
    const size_t before = ex.size();
    complete_decisions(m, q, p, near, &ex);
    if (ex.size() == before) break;
  }
  return out;
}

}  // namespace formbench::milp::detail

namespace formbench::milp {

std::string exact_feasibility_violation(
    const Instance& instance, const std::vector<std::pair<std::string, std::string>>& targets,
    int spacing_facets) {
  std::vector<mpq_class> xs(targets.size()), ys(targets.size());
  for (size_t i = 0; i < targets.size(); ++i)
    if (!detail::parse_rational(targets[i].first, &xs[i]) ||
        !detail::parse_rational(targets[i].second, &ys[i]))
      return "target " + std::to_string(i) + " is not a number";
  if (spacing_facets < 3) return "spacing_facets must be at least 3";
  return detail::exact_violation(instance, xs, ys, spacing_facets);
}

}  // namespace formbench::milp
