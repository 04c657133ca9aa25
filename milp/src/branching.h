// Branching: what an LP point violates, which disjunction to split, and its children.
// A robot outside F splits over regions (tiered for polygons with holes: outer pieces, then
// the edges of a hole piece it is inside, then the pieces of F); otherwise a pair closer than
// the spacing splits over the K facets. Spacing pairs are chosen by strong branching.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "formbench/milp/dual_simplex.h"
#include "model.h"
#include "node_lp.h"
#include "search.h"

namespace formbench::milp::detail {

// How far q lies outside region r (0 inside): box sides and slanted edges, in metres.
double region_violation(const Region& r, Vec2 q);

// The least region_violation of q over regions; at most tol means only "q is in one of them"
// (the scan stops at the first such region).
double least_region_violation(const std::vector<Region>& regions, Vec2 q, double tol);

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

// The same pairs in the order (i, j), found by a sweep along x over the pairs that can be
// closer than the spacing (not all N (N - 1) / 2 of them).
std::vector<PairViolation> close_pairs(const Model& m, const std::vector<Decision>& dec,
                                       const std::vector<Vec2>& q, double tol);

// A child of a branching with its LP (solved warm from the parent).
struct ChildLp {
  Decision decision;
  LpStatus status = LpStatus::kNumericalTrouble;
  LpResult lp;
  int rows = 0;
  BasisFactor factor;  // the LP's final basis factored (optimal LPs; solve_node_lp)
};

// The children of branching b at the open node (decisions base: the node's path plus its
// bound tightenings), each LP solved (from the node's factored basis when factor is given).
// Out of time before the last child: *stopped (when given) is set and the list is partial.
// problems are made from build_lp(base): the children's problems extend its. Their dual simplex
// iterations are added to *iterations.
std::vector<ChildLp> solve_children(const SearchState& st, const std::vector<Decision>& base,
                                    const ChildProblems& problems, const OpenNode& node,
                                    const Branching& b, long* iterations,
                                    const BasisFactor* factor = nullptr, bool* stopped = nullptr);

// How many subtrees a branching is expected to leave, from its children's bounds: a child
// that closes (infeasible, or bound at the incumbent) counts 0, an open child gap / delta with
// delta its bound's rise over the parent (capped at 1e6), so a child that keeps the parent's
// bound costs far more than one that goes half way to the incumbent. Sees through multi-way
// splits where the weakest child alone (the old score) or a two-way product cannot.
double estimated_subtrees(const SearchState& st, const OpenNode& node,
                          const std::vector<ChildLp>& children);

// The branching chosen at an open node and its children's LPs. Strong branching
// (Settings::strong_branching_candidates > 1): up to that many region candidates (robots
// outside F, most violated first) and as many spacing candidates (most violated pairs) are
// tried and the one with the fewest estimated subtrees is taken (ties: the earlier
// candidate); otherwise first (find_violation's choice). With Settings::branching_reliability
// R > 0 a candidate whose children were solved at R nodes is scored from its pseudocosts
// (SearchState::pseudocosts: per child the mean bound rise per unit of violation, times its
// violation now) without solving them; every solved candidate adds to its pseudocosts
// (observations, folded in by record_observations: choose_branching changes nothing in st, so
// the nodes of a batch can choose at once, search.cc).
// stopped: the time ran out while a candidate's children were solved (a region split of a
// footprint with thousands of convex pieces has thousands); the node is not branched then.
// base_lp is build_lp(base).
struct PseudocostObservation {
  std::uint64_t key;  // the candidate's
  // Per child: (true, 0) infeasible; (false, rise) its bound rise over the node per unit of the
  // candidate's violation; (false, NaN) neither optimal nor infeasible (not counted).
  std::vector<std::pair<bool, double>> children;
};
struct BranchChoice {
  Branching b;
  std::vector<ChildLp> children;
  bool stopped = false;
  long lp_iterations = 0;  // of every child LP solved
  std::vector<PseudocostObservation> observations;
};
BranchChoice choose_branching(const SearchState& st, const std::vector<Decision>& base,
                              const LpData<double>& base_lp, const OpenNode& node,
                              const std::vector<Vec2>& q, const Branching& first);
// Adds choice's observations to st.pseudocosts, in their order.
void record_observations(SearchState& st, const BranchChoice& choice);

// The children's decisions of branching b.
std::vector<Decision> children_of(const Model& m, const Branching& b);

}  // namespace formbench::milp::detail
