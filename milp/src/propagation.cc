#include "propagation.h"

#include <gmpxx.h>

#include <algorithm>

#include "debug_solution.h"
#include "exact.h"
#include "heuristics.h"

namespace formbench::milp::detail {

namespace {

double round_down(const mpq_class& q) {
  double d = q.get_d();
  if (mpq_class(d) > q) d = std::nextafter(d, -HUGE_VAL);
  return d;
}

}  // namespace

void keep_closed_parts(SearchState& st, const std::vector<Decision>& dec, const Tightening& t) {
  if (!st.s.certify) return;  // no safe bounds then (the pieces are not computed)
  for (size_t k = 0; k < t.bounds.size(); ++k) {
    const Decision& b = t.bounds[k];
    st.safe_bound = std::min(st.safe_bound, t.pieces[k]);
    if (st.s.debug_solution) {
      std::vector<Decision> part = dec;
      part.push_back({Decision::kColumnBound, b.i, 1 - b.j, 0, b.v});
      debug_prune(st, part, false, t.pieces[k]);
    }
  }
}

Tightening reduced_cost_tightening(const SearchState& st, const std::vector<Decision>& dec,
                                   const OpenNode& node, const LpData<double>& lp,
                                   IntervalRowsCache* interval_rows) {
  std::vector<Decision> out;
  const double u = st.incumbent.value;
  if (st.s.reduced_cost_tightening == 0 || u == HUGE_VAL) return {};
  const double gap = u - node.bound;
  if (!(gap > 0)) return {};
  if (lp.empty || static_cast<Eigen::Index>(lp.rows.size()) != node.dual.size()) return {};
  const std::vector<double> d = reduced_costs(lp, node.dual);
  for (int c = 0; c < lp.cols; ++c) {
    if (node.basis[c] == VarStatus::kBasic) continue;
    const double lo = lp.col_lo[c], hi = lp.col_hi[c], width = hi - lo;
    if (!(width > 1e-9)) continue;
    if (d[c] > 1e-6 && node.x[c] <= lo) {
      const double nb = lo + gap / d[c] * (1 + 1e-9) + 1e-12;
      if (nb < hi - 1e-9 - 1e-3 * width) out.push_back({Decision::kColumnBound, c, 0, 0, nb});
    } else if (d[c] < -1e-6 && node.x[c] >= hi) {
      const double nb = hi - gap / -d[c] * (1 + 1e-9) - 1e-12;
      if (nb > lo + 1e-9 + 1e-3 * width) out.push_back({Decision::kColumnBound, c, 1, 0, nb});
    }
  }
  if (out.empty() || !st.s.certify)
    return {out, std::vector<double>(out.size(), -HUGE_VAL)};  // no pieces
  // The safe bound of each closed part {x_c beyond the new bound}: the node's
  // Neumaier-Shcherbina bound with column c's box replaced by the closed part's, in intervals
  // when they decide, else exactly.
  const double need = u - st.prune_tolerance();
  const IntervalBound ib = interval_bound(st.model, dec, node.dual, interval_rows);
  IntervalFlag::undecided() = false;
  // sum_down() is at most the exact sum of rows_lo and every term_lo, so sum_down() - term_lo[c],
  // rounded down, is at most the sum without column c's: one pass serves every candidate.
  const bool usable = ib.ok && !ib.empty;
  const double all = usable ? ib.sum_down() : -HUGE_VAL;
  if (usable && !IntervalFlag::undecided()) {
    Tightening kept;
    for (const Decision& t : out) {
      const int c = t.i;
      if (t.j == 0 ? ib.d[c].hi() <= 0 : ib.d[c].lo() >= 0) continue;
      IntervalFlag::undecided() = false;  // this candidate's own operations
      const Interval lo = t.j == 0 ? Interval(t.v) : ib.col_lo[c];
      const Interval hi = t.j == 0 ? ib.col_hi[c] : Interval(t.v);
      const double piece = Interval::add_down(Interval::add_down(all, -ib.term_lo[c]),
                                              Interval::min_product(ib.d[c], lo, hi));
      if (IntervalFlag::undecided() || piece < need) continue;
      kept.bounds.push_back(t);
      kept.pieces.push_back(piece);
    }
    return kept;
  }
  // Exact Neumaier-Shcherbina bound of each closed part: the node's bound with column c's term
  // taken at the new bound instead of its old one.
  using Q = mpq_class;
  const LpData<Q> lq = build_lp<Q>(st.model, dec);
  std::vector<Q> dq = lq.col_cost;
  Q total = lq.offset;
  for (size_t r = 0; r < lq.rows.size(); ++r) {
    double y = node.dual[static_cast<Eigen::Index>(r)];
    if (!std::isfinite(y)) return {};
    if (y > 0 && lq.row_lo_inf[r]) y = 0;
    if (y < 0 && lq.row_hi_inf[r]) y = 0;
    if (y == 0) continue;
    const Q yq(y);
    for (const auto& [c, v] : lq.rows[r]) dq[c] -= yq * v;
    total += yq * (y > 0 ? lq.row_lo[r] : lq.row_hi[r]);
  }
  for (int c = 0; c < lq.cols; ++c) total += dq[c] * (dq[c] > 0 ? lq.col_lo[c] : lq.col_hi[c]);
  Tightening kept;
  for (const Decision& t : out) {
    const int c = t.i;
    const Q& dc = dq[c];
    if (t.j == 0 ? dc <= 0 : dc >= 0) continue;
    const Q old_term = dc * (dc > 0 ? lq.col_lo[c] : lq.col_hi[c]);
    const double piece = round_down(total - old_term + dc * Q(t.v));
    if (piece < need) continue;
    kept.bounds.push_back(t);
    kept.pieces.push_back(piece);
  }
  return kept;
}

}  // namespace formbench::milp::detail
