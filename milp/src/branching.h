// Branching: what an LP point violates, which disjunction to split, and its children.
// A robot outside F splits over regions (tiered for polygons with holes: outer pieces, then
// the edges of a hole piece it is inside, then the pieces of F); otherwise a pair closer than
// the spacing splits over the K facets. Spacing pairs are chosen by strong branching.
#pragma once

#include <vector>

#include "formbench/milp/dual_simplex.h"
#include "model.h"
#include "search.h"

namespace formbench::milp::detail {

// How far q lies outside region r (0 inside): box sides and slanted edges, in metres.
double region_violation(const Region& r, Vec2 q);

// Whether the formation q satisfies decision d within tol.
bool decision_holds(const Model& m, const Decision& d, const std::vector<Vec2>& q, double tol);

// The violation the branch-and-bound branches on (i < 0: none).
struct Branching {
  double amount = 0;
  Decision::Kind kind = Decision::kRegion;
  int i = -1, j = -1;
  int k = -1;     // kHoleEdge: the hole piece
  int count = 0;  // number of violated constraints (for tie-breaking dives)
};

// Regions first (a robot outside F makes its spacing rows meaningless), the largest violation;
// else the most violated pair not yet decided.
Branching find_violation(const Model& m, const std::vector<Decision>& dec,
                         const std::vector<Vec2>& q, double tol);

// Pairs (violation, i, j) closer than the spacing and not decided on the path, most violated
// first.
struct PairViolation {
  double amount;
  int i, j;
};
std::vector<PairViolation> violated_pairs(const Model& m, const std::vector<Decision>& dec,
                                          const std::vector<Vec2>& q, double tol);

// Strong branching at a spacing branching: among the Settings::strong_branching_candidates most
// violated pairs, the one whose weakest child has the highest bound (ties: the most violated).
// Updates b's pair.
void strong_branching(SearchState& st, const std::vector<Decision>& dec, const OpenNode& node,
                      const std::vector<Vec2>& q, Branching* b);

// The children's decisions of branching b.
std::vector<Decision> children_of(const Model& m, const Branching& b);

}  // namespace formbench::milp::detail
