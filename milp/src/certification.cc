#include "certification.h"

#include <algorithm>

#include "exact.h"
#include "node_lp.h"

namespace formbench::milp::detail {

void close_leaf(SearchState& st, const std::vector<Decision>& dec, const Eigen::VectorXd& dual,
                bool infeasible) {
  if (!st.s.certify) return;
  const double b = infeasible ? safe_infeasibility(st.model, dec, dual, &st.interval_rows)
                              : safe_bound(st.model, dec, dual, &st.interval_rows);
  st.safe_bound = std::min(st.safe_bound, b);
}

FormationResult finish_result(SearchState& st, SolveStatus stop, double bound) {
  FormationResult res;
  const Settings& s = st.s;
  if (stop == SolveStatus::kOptimal && st.trouble) stop = SolveStatus::kNumericalTrouble;
  res.nodes = st.nodes;
  res.lp_iterations = st.lp_iterations;
  const Incumbent& inc = st.incumbent;
  if (inc.value == HUGE_VAL && stop == SolveStatus::kOptimal) {
    res.status = SolveStatus::kInfeasible;
    res.bound = HUGE_VAL;
    res.safe_bound = s.certify ? st.safe_bound : -HUGE_VAL;
    res.certified = s.certify && st.safe_bound == HUGE_VAL;
    res.gap = 0;
    return res;
  }
  res.status = stop;
  res.bound = bound;
  if (inc.value == HUGE_VAL) return res;
  ExactSolution ex;
  // After a time limit the answer cannot be certified anyway; the exact re-solve is skipped
  // once the time is spent, so the limit covers it (the targets are then the LP's).
  const bool exact = s.certify && !(stop == SolveStatus::kTimeLimit && st.out_of_time());
  if (exact) {
    ex = certify_incumbent(st.model, st.inst, inc.path, inc.basis, inc.rows, inc.x,
                           s.feasibility_tolerance, s.lp);
    if (ex.lp_iterations > 0) st.lp_iterations += ex.lp_iterations;
    if (!ex.feasible && !st.model.cluster_cuts.empty()) {
      // Tight cluster cuts (not constraints of the formation) can leave the exact basis a
      // rounding outside a box; redo it without them (their rows are the last model rows, so
      // the basis loses their logicals; a tight one among them makes it a cold solve).
      Model plain = st.model;
      plain.cluster_cuts.clear();
      const int cols = 4 * st.model.n;
      const int first = static_cast<int>(build_lp<double>(plain, {}).rows.size());
      const int cut_rows = static_cast<int>(st.model.cluster_cuts.size());
      Basis b(inc.basis.begin(), inc.basis.begin() + cols + first);
      b.insert(b.end(), inc.basis.begin() + cols + first + cut_rows, inc.basis.end());
      ex = certify_incumbent(plain, st.inst, inc.path, b, inc.rows - cut_rows, inc.x,
                             s.feasibility_tolerance, s.lp);
      if (ex.lp_iterations > 0) st.lp_iterations += ex.lp_iterations;
    }
  }
  if (ex.feasible) {
    res.targets = ex.targets;
    res.exact_targets = ex.exact_targets;
    res.objective = ex.objective;
    res.exact_feasible = true;
  } else {
    res.targets = targets_of(st.model, inc.x);
    res.objective = inc.value;
  }
  res.lp_iterations = st.lp_iterations;
  if (s.certify) {
    // Open nodes (after a limit) have only floating-point bounds: no safe bound then.
    res.safe_bound = stop == SolveStatus::kOptimal ? st.safe_bound : -HUGE_VAL;
    const double closes = std::max(s.absolute_gap, s.relative_gap * std::fabs(res.objective));
    res.certified = stop == SolveStatus::kOptimal && res.exact_feasible &&
                    res.objective - res.safe_bound <= closes + 1e-12;
    if (res.certified) res.bound = std::min(res.bound, res.safe_bound);
  }
  res.gap = std::max(0.0, res.objective - res.bound) / std::max(std::fabs(res.objective), 1e-9);
  return res;
}

}  // namespace formbench::milp::detail
