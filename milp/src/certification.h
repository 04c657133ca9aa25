// Certification of the search's answer: every closed leaf (pruned by bound, incumbent leaf,
// infeasible) folds a bound valid in exact arithmetic into SearchState::safe_bound; at the end
// the incumbent is re-solved exactly (rational targets checked by the exact checker) and the
// result says whether the safe bound closes the gap.
#pragma once

#include <vector>

#include "search.h"

namespace formbench::milp::detail {

// A leaf with decisions dec is closed: its Neumaier-Shcherbina bound from dual (or, when
// infeasible, the exact check of the Farkas ray dual) is folded into st.safe_bound.
void close_leaf(SearchState& st, const std::vector<Decision>& dec, const Eigen::VectorXd& dual,
                bool infeasible);

// The result of a finished search (stop: why it ended; bound: the best open bound or the
// incumbent's): status, exact targets, objective, safe bound, certified, gap.
FormationResult finish_result(SearchState& st, SolveStatus stop, double bound);

}  // namespace formbench::milp::detail
