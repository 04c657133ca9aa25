// Propagation: reduced-cost bound tightening at the root and at every node. With an incumbent
// U and a node's LP bound z and reduced costs d, a column at its lower bound l with d_j > 0
// can exceed l + (U - z) / d_j only at a cost above U: the part of the node beyond it is
// closed, and the node's children get the tighter bound. (The centroid duals make a move
// against the shift cost about 2 per metre, so with an incumbent within delta of the bound
// such moves are limited to delta / 2.) Every closed part contributes its Neumaier-Shcherbina
// bound, evaluated exactly, to the safe bound, so certificates stay rigorous; a tightening
// whose exact bound does not reach U - tolerance is dropped.
#pragma once

#include <vector>

#include "search.h"

namespace formbench::milp::detail {

// The kColumnBound decisions that tighten the open node (decisions dec) against the
// incumbent; the closed parts' safe bounds are folded into st.safe_bound. lp is build_lp(dec).
std::vector<Decision> reduced_cost_tightening(SearchState& st, const std::vector<Decision>& dec,
                                              const OpenNode& node, const LpData<double>& lp);

}  // namespace formbench::milp::detail
