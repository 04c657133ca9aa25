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

#include <cmath>
#include <functional>
#include <map>
#include <tuple>
#include <vector>

#include "parallel.h"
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

// z_C(lambda) and the cheapest placement found, per cluster, lambda and LP budget, kept across
// calls.
struct ClusterBoundCache {
  struct Entry {
    double z = -HUGE_VAL;
    std::vector<Vec2> best;
    bool limited = false;  // the search stopped at its LP budget (cluster_bound's *limited)
  };
  std::map<std::tuple<std::vector<int>, double, double, long>, Entry> entries;
};

// Rows for the contact groups of a formation (targets_of(x_formation)): robots chained by pairs
// at most the spacing (plus 1e-7) apart, groups of 2 to max_size robots (larger ones are
// skipped), each one's row at lambda (else at half of it) appended to st.model.cluster_cuts
// when the LP point x violates it. The LP point's violated pairs (add_cluster_cuts) do not show
// which robots a formation has to spread where the duals make moves along the centroid shift
// free; a formation's groups do. A group is not searched when its row cannot be violated: z_C
// is at most the formation's own value of the row's left side (x_formation: its LP columns),
// and the search stops at a placement no dearer than x's. A group whose search at lambda stopped
// at node_limit LPs without a row is searched once more at 10 node_limit LPs at lambda (a
// 9-robot group of scene N = 20 seed 4 needs far more than 2000); one whose search gave up or
// ended is not (the same search again would end the same way). Returns the number of rows
// appended (after the model's existing cluster rows).
int add_formation_cluster_cuts(SearchState& st, const Eigen::VectorXd& x_formation, Vec2 lambda,
                               const Eigen::VectorXd& x, long node_limit, size_t max_size,
                               ClusterBoundCache* cache, ClusterCutStats* stats);

// Whether the LP point x (a node LP's columns) meets every cluster row of m from index from on,
// each within tol of its right-hand side (the LP's primal tolerance: a row it meets that
// closely is no violation to the LP either).
bool cluster_rows_hold(const Model& m, size_t from, const Eigen::VectorXd& x, double tol);

// z_C(lambda) of the robots C of model m (a safe lower bound; -infinity when none is found);
// *best (when given and one is found): the cluster's cheapest placement, in the order of robots.
// The search stops at node_limit LPs or when out_of_time() (its bound is still valid then), and
// once it has a placement of value at most give_up_at (*gave_up: then z_C <= give_up_at anyway).
// *limited: it stopped at node_limit LPs or at the time limit with nodes left open (a larger
// budget could raise z_C), not by giving up, by failing or with its whole tree searched.
// width: the nodes expanded at once (Settings::parallel_nodes; 1: one at a time), on pool's
// threads when given; the search is the same with or without pool.
double cluster_bound(const Model& m, const std::vector<int>& robots, Vec2 lambda, long node_limit,
                     const LpSettings& lps, const std::function<bool()>& out_of_time,
                     long* lp_count, std::vector<Vec2>* best = nullptr,
                     double give_up_at = -HUGE_VAL, bool* gave_up = nullptr,
                     bool* limited = nullptr, int width = 1, WorkerPool* pool = nullptr);

}  // namespace formbench::milp::detail
