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
// incumbent, with the safe bound of each one's closed part. lp is build_lp(dec); interval_rows
// the caller's cache (exact.h). Changes nothing in st: keep_closed_parts folds the parts into
// st.safe_bound, so that the nodes of a batch can be tightened at once (search.cc).
struct Tightening {
  std::vector<Decision> bounds;
  std::vector<double> pieces;  // per bound, its closed part's safe bound
};
Tightening reduced_cost_tightening(const SearchState& st, const std::vector<Decision>& dec,
                                   const OpenNode& node, const LpData<double>& lp,
                                   IntervalRowsCache* interval_rows);
// Folds t's closed parts into st.safe_bound (and the debug-solution checks).
void keep_closed_parts(SearchState& st, const std::vector<Decision>& dec, const Tightening& t);

}  // namespace formbench::milp::detail
