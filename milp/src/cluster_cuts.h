// Cluster cuts: Lagrangian bounds of the robots that pile up at one point of the root LP.
//
// For any lambda and any set C of robots, every formation (every one the order rows allow)
// satisfies
//     sum_{i in C} |p_i - q_i|_1 - lambda . q_i  >=  z_C(lambda),
// z_C the least value of the left side over the placements of C alone: each q_i in F, the
// pairs of C spaced, the order rows among C kept, no centroid rows. It is a row of the LP
// (linear in a, b). With lambda the centroid rows' duals, the root LP point costs every robot
// its least value on its own, so where k robots of C share one point the row is violated by
// what spreading them costs; summed over clusters with the centroid rows it gives the
// Lagrangian bound of the decomposition, which the LP can only raise. On E1-E5 scenes, where
// robots from all around F pile up at its extreme vertices, this is most of the gap between the
// root bound and the optimum (rect and star instances start the robots inside F: no piles).
//
// z_C is the bound of a small branch-and-bound over C (model with centroid_rows = false and
// Model::lambda = lambda): the minimum of the Neumaier-Shcherbina safe bounds of its closed
// leaves and open nodes, outward rounded, so the rows are exact and the certification holds.
#pragma once

#include <functional>
#include <vector>

#include "search.h"

namespace formbench::milp::detail {

struct ClusterCutStats {
  int rounds = 0;
  int cuts = 0;
  int kept = 0;  // cuts left in the model (none when they did not raise the root bound)
  long lps = 0;  // LPs of the clusters' searches
};

// Separation rounds at the root: clusters are the connected groups of robots whose targets in
// *lp are closer than the spacing (at most 8 robots, from the most conflicted one), each one's
// z_C from at most node_limit LPs; violated rows are appended to st.model.cluster_cuts and the
// root re-solved warm (*lp, *rows updated); st.guide becomes the root point with every
// clustered robot at its cluster's cheapest placement (the optimal-face search's guide). When
// the rows did not raise the root bound they are removed again (the guide stays).
// Returns the root's status.
LpStatus add_cluster_cuts(SearchState& st, LpResult* lp, int* rows, long node_limit,
                          ClusterCutStats* stats);

// z_C(lambda) of the robots C of model m (a safe lower bound; -infinity when none is found);
// *best (when given and one is found): the cluster's cheapest placement, in the order of robots.
// The search stops at node_limit LPs or when out_of_time() (its bound is still valid then).
double cluster_bound(const Model& m, const std::vector<int>& robots, Vec2 lambda, long node_limit,
                     const LpSettings& lps, const std::function<bool()>& out_of_time,
                     long* lp_count, std::vector<Vec2>* best = nullptr);

}  // namespace formbench::milp::detail
