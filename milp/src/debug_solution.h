// Debug-solution mode (Settings::debug_solution): with a known optimum loaded, every node that
// contains it and is pruned by infeasibility, or by a bound above its value while the incumbent
// is still worse, is counted in SearchState::debug_violations.
#pragma once

#include <vector>

#include "search.h"

namespace formbench::milp::detail {

// Sets st.debug_objective from the loaded solution (no-op without one).
void debug_start(SearchState& st);

// A node with decisions dec is pruned (infeasible, or with this bound).
void debug_prune(SearchState& st, const std::vector<Decision>& dec, bool infeasible, double bound);

// The final answer is optimal with this objective.
void debug_finish(SearchState& st, SolveStatus status, double objective);

}  // namespace formbench::milp::detail
