#include "debug_solution.h"

#include <string>

#include "branching.h"
#include "symmetry.h"

namespace formbench::milp::detail {

void debug_start(SearchState& st) {
  if (!st.s.debug_solution) return;
  st.debug_point = *st.s.debug_solution;
  canonical_order(st.model, &st.debug_point);
  st.debug_objective = 0;
  for (int i = 0; i < st.model.n; ++i)
    st.debug_objective += std::fabs(st.model.start[i].x - st.debug_point[i].x) +
                          std::fabs(st.model.start[i].y - st.debug_point[i].y);
}

namespace {
bool debug_contains(const SearchState& st, const std::vector<Decision>& dec) {
  for (const Decision& d : dec)
    if (!decision_holds(st.model, d, st.debug_point, 1e-7)) return false;
  return true;
}
}  // namespace

void debug_prune(SearchState& st, const std::vector<Decision>& dec, bool infeasible, double bound) {
  if (!st.s.debug_solution || !debug_contains(st, dec)) return;
  const double tol = 1e-7;
  if (infeasible ||
      (bound > st.debug_objective + tol && st.incumbent.value > st.debug_objective + tol)) {
    if (st.debug_violations == 0)
      st.debug_message = std::string(infeasible ? "infeasible" : "bound") +
                         " prune cut off the debug solution at depth " +
                         std::to_string(dec.size()) + " (bound " + std::to_string(bound) + ")";
    ++st.debug_violations;
  }
}

void debug_finish(SearchState& st, SolveStatus status, double objective) {
  if (st.s.debug_solution && status == SolveStatus::kOptimal &&
      objective > st.debug_objective + 1e-7) {
    if (st.debug_violations == 0) st.debug_message = "final objective above the debug solution's";
    ++st.debug_violations;
  }
}

}  // namespace formbench::milp::detail
