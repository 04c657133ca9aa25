// The exact L1-closest balanced formation (SPEC §3, paper §IV-C): formbench's own
// branch-and-bound over the MILP's disjunctions, on the dual simplex of dual_simplex.h, with
// certified answers (exact rational feasibility and a Neumaier-Shcherbina safe bound).
//
//   minimise   sum_i |x_i - X_i| + |y_i - Y_i|
//   subject to q_i = (X_i, Y_i) in F,   (1/N) sum_i q_i = c,
//              |X_i - X_j| >= s  or  |Y_i - Y_j| >= s  for all i < j.
//
// The centroid row is the paper's equal-load condition: with all robots inside, the loads of
// Eq. 14-16 are all 1/N exactly when the robots' centroid is the CoM (SPEC §2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formbench/lib/instance.h"
#include "formbench/milp/dual_simplex.h"

namespace formbench::milp {

// Settings of closest_balanced_formation. Each numeric option also appears in
// settings_table(), which the CLI reads, so names, bounds and defaults live in one place.
struct Settings {
  double time_limit_s = 60.0;  // wall-clock seconds; then status kTimeLimit
  double node_limit = 1e7;     // branch-and-bound nodes; then status kNodeLimit
  // Optimality: stop when objective - bound <= max(absolute_gap, relative_gap * |objective|).
  double absolute_gap = 1e-8;  // metres of total L1 transport
  double relative_gap = 0.0;
  // K of the K-facet spacing polygon (an integer in [3, 64]): pair (i, j) must satisfy
  // n_k . (q_i - q_j) >= s for one outward normal n_k = (cos 2 pi k/K, sin 2 pi k/K) of a regular
  // K-gon with inradius s. K = 4 is the paper's L-infinity spacing; any K implies
  // ||q_i - q_j|| >= s (Euclidean-safe, up to the ~1e-16 rounding of n_k), and as K grows the
  // excluded K-gon approaches the disk of radius s.
  double spacing_facets = 4;
  // Strong branching: at every node, up to this many region candidates (robots outside F) and
  // as many spacing candidates (most violated pairs) are tried, all children's LPs solved, and
  // the one with the fewest estimated open subtrees is taken (branching.h). 1 turns it off. An
  // integer. 8 (was 4; session 10): scene N = 20 seeds 1-20 proven in 10 s 13 -> 16/20.
  double strong_branching_candidates = 8;
  // Reliability branching: a strong-branching candidate (a robot's region split, a pair's spacing
  // split) whose children have been solved at this many nodes is scored from their mean bound
  // rises per unit of violation (pseudocosts) instead of solving its children again. 0: every
  // candidate is strong-branched at every node. An integer.
  double branching_reliability = 4;
  // Optimal-face search (heuristics.h): LP solves of the depth-first search restricted to the
  // root's optimal face, run before the tree search, and within the first half of
  // time_limit_s (so the limit can change its outcome before the limit is reached); a quarter
  // of it when cluster rows stay in the root LP (they raised its bound). 0: off. An integer.
  double face_search_nodes = 1000;
  // Neighbourhood search (heuristics.h): LP solves of the large-neighbourhood search that
  // improves the lattice start's formation before the tree (windows of 12 robots freed, the
  // rest kept as the formation has them; at N >= 48 only), within the first three quarters of
  // time_limit_s. 0: off. An integer.
  double neighbourhood_lps = 3000;
  // Reduced-cost bound tightening at every node with an incumbent (propagation.h).
  double reduced_cost_tightening = 1;  // 0 or 1
  // Root cuts q_i in conv(F) (cuts.h).
  double hull_cuts = 1;  // 0 or 1
  // Packing bound before the root (packing.h): the strips of F cannot hold N robots with the
  // centroid c (K = 4 only), a proof of infeasibility in exact arithmetic.
  double packing_bound = 1;  // 0 or 1
  // Lattice start (lattice.h): when the optimal-face search finds no formation, one is built
  // from grid points of pitch s and an LP repair, as the first incumbent (K = 4 only).
  double lattice_start = 1;  // 0 or 1
  // Guided dive (heuristics.h) from the root towards every new incumbent, an improvement
  // heuristic. Off by default: it finds better formations where the tree finds none (rect
  // N = 200) but its early near-optimal incumbents made the tree larger on rect N = 100 (seed 5:
  // 2497 -> 8565 nodes), see milp/README.md.
  double guided_dive = 0;  // 0 or 1
  // Symmetry breaking (symmetry.h): robots that start on one side outside F's bounding box are
  // interchangeable up to a 1-D assignment; their targets are ordered as their starts are.
  double symmetry = 1;  // 0 or 1
  // Cluster cuts at the root (cluster_cuts.h): LPs of each cluster's own search for its
  // Lagrangian bound; 0 turns them off. An integer.
  double cluster_cut_nodes = 2000;
  // Cluster rows for every new incumbent's contact groups (robots chained by pairs at the
  // spacing), at the root's duals, added to every open node (cluster_cuts.h). 0 or 1.
  double incumbent_cluster_cuts = 1;
  // A constraint counts as satisfied by an LP point when violated by at most this (metres).
  double feasibility_tolerance = 1e-9;
  // The tree search takes its open nodes in batches of this many (an integer in [1, 64]): each
  // batch slot dives into its own node's best child, else takes the best-bound node, and the
  // nodes of a batch are branched on at once, on `threads` threads. 1: the sequential
  // best-first search with one dive.
  double parallel_nodes = 1;
  // Threads of the tree search (an integer in [1, 256]; more than parallel_nodes are idle). The
  // answer, the tree and every count are the same with any number: only parallel_nodes shapes
  // the search.
  double threads = 1;
  // Exact certification (rational re-solve of the final leaf, safe bounds of every leaf).
  bool certify = true;
  // Debug-solution mode: a known optimum (targets in robot order). Every node that contains it
  // and is pruned by infeasibility, or by a bound above its objective while the incumbent is
  // worse, is counted in FormationResult::debug_violations.
  std::optional<std::vector<Vec2>> debug_solution;
  LpSettings lp = default_lp_settings();
};

// The default settings (the values above).
Settings default_settings();

// One numeric option of Settings: name (as on the command line), a one-line description, the
// accepted range and the default, and the member it sets.
struct OptionInfo {
  const char* name;
  const char* description;
  double min_value;
  double max_value;
  double default_value;
  double Settings::*member;
};

// The numeric options of Settings, in a fixed order.
const std::vector<OptionInfo>& settings_table();

// Throws InputError naming the option when a numeric setting is outside its range.
void validate_settings(const Settings& settings);

// What the model turned out to be. New outcomes are appended at the end.
enum class SolveStatus { kOptimal, kInfeasible, kTimeLimit, kNodeLimit, kNumericalTrouble };

// "optimal", "infeasible", "time_limit", "node_limit", "numerical_trouble".
std::string status_name(SolveStatus status);

struct FormationResult {
  // Whether the call worked (settings valid); the model's outcome is `status`.
  bool call_ok = true;
  std::string call_error;
  SolveStatus status = SolveStatus::kNumericalTrouble;
  double objective = HUGE_VAL;  // total L1 transport of `targets` (exact value, rounded)
  double bound = -HUGE_VAL;     // best lower bound (the safe bound when certified)
  double gap = HUGE_VAL;        // (objective - bound) / max(|objective|, 1e-9), 0 when closed
  // Robot order; empty without an incumbent. When exact_feasible: exact_targets rounded into F
  // (each inside F exactly and by Footprint::contains; a few ulps from the rationals, so the
  // centroid and the spacing can miss by ~1e-16; targets_check.h measures it).
  std::vector<Vec2> targets;
  // The same targets as exact rationals "p/q": they satisfy every constraint exactly (the
  // certificate is about these).
  std::vector<std::pair<std::string, std::string>> exact_targets;
  long nodes = 0;
  long lp_iterations = 0;
  double time_s = 0;
  bool exact_feasible = false;  // exact_targets pass the exact feasibility check
  // Neumaier-Shcherbina bound: the minimum over all closed leaves of their rational safe
  // bounds (+inf for exactly proven infeasible leaves); -inf after a limit.
  double safe_bound = -HUGE_VAL;
  bool certified = false;     // exact_feasible, and safe_bound closes the gap
  long debug_violations = 0;  // debug-solution mode only
  std::string debug_message;  // first violation, when any
};

// Solves the instance's L1-closest balanced formation to proven optimality (or infeasibility),
// within the settings' limits. Rectangle-union footprints use one disjunct per rectangle;
// other polygons one per convex piece of Footprint::convex_decomposition(). Spacing is the
// instance's `spacing` (L-infinity). Deterministic.
FormationResult closest_balanced_formation(const Instance& instance,
                                           const Settings& settings = default_settings());

// Independent exact check (GMP rationals) that targets, given as decimal or "p/q" strings, lie
// in the footprint (boundary included; exact point-in-polygon-with-holes), have their centroid
// exactly at the CoM, and are apart by at least the spacing (L-infinity for spacing_facets 4,
// else along one of the K-facet normals of Settings::spacing_facets). Returns an empty string
// when all hold, else a description of the first violation.
std::string exact_feasibility_violation(
    const Instance& instance, const std::vector<std::pair<std::string, std::string>>& targets,
    int spacing_facets = 4);

}  // namespace formbench::milp
