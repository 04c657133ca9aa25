// Root cuts: q_i in conv(F) for every robot, as the edges of F's convex hull the root LP point
// violates, added round by round until the root point satisfies them all. They are rows of every
// node LP (Model::hull_cuts, right after the centroid rows), valid for every formation, and
// tighten the bounding-box relaxation where robots start far outside F (the E1-E5 scenes).
#pragma once

#include "search.h"

namespace formbench::milp::detail {

// Solves the root LP with hull cuts added to st.model; *lp and *rows describe the final root.
LpStatus solve_root_with_cuts(SearchState& st, LpResult* lp, int* rows);

}  // namespace formbench::milp::detail
