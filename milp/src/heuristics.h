// Primal heuristics. The search's dive (node_queue.h) is one; this file holds the other:
//
// Optimal-face search. On these instances the optimum nearly always equals the root bound, the
// cost of shifting the centroid, and the root's optimal face is huge and flat: every column
// with a nonzero reduced cost (a move against the shift, about 2 per metre) is fixed at its
// bound, so that every LP point left costs exactly the root bound and robots move only in the
// shift's direction. A depth-first search over the disjunctions restricted to that face, each
// child ordered by how little the current point violates it, either finds a root-cost
// formation (then the search is over: the root is closed by its own bound) or gives up within
// its budget. Its nodes are not part of the tree (they need no safe bound): only the
// incumbent it finds counts, and that is certified like any other.
#pragma once

#include "search.h"

namespace formbench::milp::detail {

struct HeuristicStats {
  long nodes = 0;
  bool found = false;
};

// Runs the optimal-face search from the root's LP solution (root: its bound, basis, x and
// duals) for at most node_budget LP solves; sets st.incumbent when it finds a formation.
// Children are tried in the order of how little a guide point violates them, then the current
// point: st.guide (the cluster cuts' placements), or else a central point of the face, the
// mean of the root vertex and of the face's vertices that the cost perturbed by 1e-3 times 8
// seeded directions picks (vertices pile robots up at extreme points; the mean spreads them).
HeuristicStats optimal_face_search(SearchState& st, const OpenNode& root, long node_budget);

// Guided dive (improvement heuristic). From the root LP (basis root_basis, root_rows rows),
// re-solves the node LP while its point violates anything, each round adding at once, for every
// violation, the disjunct the incumbent satisfies (the region of its target with the most
// slack; the facet along which its pair is farthest apart). Every decision holds at the
// incumbent, so every LP is feasible and costs at most the incumbent; the formation it ends at
// replaces the incumbent when cheaper, and the dive is repeated from it (at most passes times).
HeuristicStats guided_dive(SearchState& st, const Basis& root_basis, int root_rows, int passes);

// Neighbourhood search (improvement heuristic, large-neighbourhood search). The robot that
// pays most above the root point at the root's reduced costs (its share of incumbent - root
// bound) and its kNeighbourhoodWindow - 1 nearest robots in the incumbent are freed; every other
// robot keeps the incumbent's region and, for each of its pairs closer than twice the
// spacing, the facet along which the incumbent has it apart (so the incumbent is a point of
// the LP, and all robots still move); a depth-first search from the root's basis over what the
// LP violates then, pruned by the incumbent, looks for a cheaper formation within
// kNeighbourhoodLps LP solves. Each improvement makes every robot a centre again; the search
// ends when every centre failed, after lp_budget LP solves, or at three quarters of the time
// limit (it runs after the face search, which may take half of it: rect N = 200 seeds 3, 17).
// It runs only with at least kNeighbourhoodMinRobots robots: a window of 12 of N = 15 frees
// nearly the whole formation, and its depth-first search is then a worse tree search (scene
// N = 15 and 20, where the lattice start finds the first formation: certified runs slower,
// median time ratio 1.11 to 1.16).
constexpr int kNeighbourhoodWindow = 12;
constexpr int kNeighbourhoodMinRobots = 4 * kNeighbourhoodWindow;
constexpr long kNeighbourhoodLps = 50;
constexpr double kNeighbourhoodTimeShare = 0.75;
HeuristicStats neighbourhood_search(SearchState& st, const Basis& root_basis, int root_rows,
                                    const Eigen::VectorXd& root_x, const Eigen::VectorXd& root_dual,
                                    long lp_budget);

// The region of F holding g (violation at most tol) with the most box slack; -1: none.
int roomiest_region(const Model& m, Vec2 g, double tol);

// The spacing facet k maximising n_k . (a - b) (the last one on ties), if that reaches
// min_apart; -1 otherwise.
int widest_facet(const Model& m, Vec2 a, Vec2 b, double min_apart);

// Reduced costs d = c - A^T y of the node LP of decisions (cost 1 on every column).
std::vector<double> reduced_costs(const Model& m, const std::vector<Decision>& dec,
                                  const Eigen::VectorXd& dual);
// The same on the node LP already built (build_lp).
std::vector<double> reduced_costs(const LpData<double>& lp, const Eigen::VectorXd& dual);

}  // namespace formbench::milp::detail
