// Lattice start (primal heuristic for crowded instances). When the dive and the optimal-face
// search have no formation yet (rect N = 200: hundreds of conflicting pairs, the dive repairs
// one per level), a formation is built instead of searched for:
//   1. points of a square grid of pitch s (the spacing) that lie in F, anchored at a corner of
//      F's bounding box, so that any two are s apart;
//   2. an assignment of robots to distinct points minimising the L1 distance minus lambda . g,
//      with lambda (the centroid's price) bisected coordinate by coordinate until the chosen
//      points' centroid is close to c;
//   3. the node LP with every robot in the region of its point, re-solved while it violates a
//      pair: each violated pair gets the half-plane its grid points satisfy (all at once).
// The LP does the rest (the centroid exactly, the cost). Its decisions and LP become the
// incumbent, certified like any other.
#pragma once

#include "search.h"

namespace formbench::milp::detail {

struct LatticeStats {
  long lps = 0;
  bool found = false;
};

// Runs the lattice start; sets st.incumbent when its formation beats it.
LatticeStats lattice_start(SearchState& st);

// Minimum-cost assignment of rows to distinct columns (rows <= cols) of the row-major
// rows x cols matrix cost; returns the column of each row.
std::vector<int> min_cost_assignment(const std::vector<double>& cost, int rows, int cols);

}  // namespace formbench::milp::detail
