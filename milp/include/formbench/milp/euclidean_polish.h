// Euclidean polish of the MILP formation (issue 3, item 4). The paper's spacing (SPEC §3,
// paper §IV-C) is L-infinity; physical robots need true circular clearance ||q_i - q_j|| >= s.
// With every robot's region (its rectangle or convex piece of the MILP answer) fixed, the
// remaining problem is smooth and small:
//
//   minimise   sum_i u_i + w_i
//   subject to u_i >= +-(x_i - X_i),  w_i >= +-(y_i - Y_i)      (4 linear rows per robot)
//              q_i = (X_i, Y_i) in its region                    (bounds and linear rows)
//              (1/N) sum_i q_i = c                               (equal loads, Eq. 14-16)
//              ||q_i - q_j||^2 >= s^2 for all i < j               (nonconvex)
//
// which Ipopt (coinor-libipopt-dev, interior point, exact Hessian) solves locally, starting
// from the MILP targets. Its answer is an upper bound on the Euclidean optimum. A lower bound
// comes from the MILP with the inscribed K-gon of the circle (apothem s cos(pi/K)) as the
// excluded shape: the inscribed K-gon lies inside the disk, so that MILP is a relaxation.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "formbench/lib/instance.h"
#include "formbench/milp/formation.h"

namespace formbench::milp {

// Settings of polish_euclidean.
struct PolishSettings {
  // Ipopt's convergence tolerance (option "tol") and its constraint-violation tolerance
  // ("constr_viol_tol"); tight, because the result must verify to verify_tolerance.
  double ipopt_tol = 1e-10;
  double ipopt_constr_viol_tol = 1e-12;
  int ipopt_max_iter = 3000;
  // The independent check: every target within this distance of the footprint, the centroid
  // within this of the CoM per coordinate, every pair at least spacing - this apart.
  double verify_tolerance = 1e-9;
  // Also solve the inscribed-K-gon MILP for the lower bound (K = milp.spacing_facets).
  bool compute_lower_bound = true;
  // Settings of the lower-bound MILP (its spacing_facets is the K of the inscribed K-gon).
  Settings milp = default_settings();
};

// The outcome of the polish.
enum class PolishStatus {
  kPolished,       // Ipopt converged and the result verified
  kNoMilpTargets,  // the MILP result has no targets to start from
  kNoRegion,       // some MILP target lies in none of the model's regions
  kIpoptFailed,    // Ipopt stopped without convergence (see ipopt_status)
  kNotVerified,    // Ipopt converged, but the independent check failed (see message)
};

// "polished", "no_milp_targets", "no_region", "ipopt_failed", "not_verified".
std::string polish_status_name(PolishStatus status);

struct PolishResult {
  PolishStatus status = PolishStatus::kNoMilpTargets;
  std::string ipopt_status;  // Ipopt's ApplicationReturnStatus, e.g. "Solve_Succeeded"
  std::string message;       // first verification failure, when any
  // Total L1 transport of `targets`, recomputed from them; NaN unless status is kPolished.
  double objective = NAN;
  std::vector<Vec2> targets;     // robot order; empty unless status is kPolished
  std::vector<int> regions;      // region index per robot (rectangle or convex piece)
  double start_objective = NAN;  // L1 transport of the MILP targets the polish started from
  // Lower bound on the Euclidean optimum: the inscribed-K-gon MILP's proven bound; NaN when not
  // computed, +inf when that MILP is infeasible (then so is the Euclidean problem).
  double lower_bound = NAN;
  std::string lower_bound_status;  // status_name of the inscribed MILP, empty if not computed
  int ipopt_iterations = 0;
  double polish_time_s = 0;       // Ipopt alone
  double lower_bound_time_s = 0;  // the inscribed MILP alone
  // Worst residuals of the independent check (distance outside F, centroid error, spacing
  // shortfall s - min ||q_i - q_j||, each clipped at 0).
  double max_outside = NAN, centroid_error = NAN, spacing_shortfall = NAN;
};

// Polishes milp_result's targets to true circular spacing with the regions fixed (see the top
// of this file), verifies the answer independently (Footprint::distance, the centroid, all
// pair distances) and, when settings.compute_lower_bound, solves the inscribed-K-gon MILP for
// the lower bound. The polished objective is a feasible Euclidean formation's cost, hence
// >= lower_bound. Deterministic (Ipopt runs single-threaded with MUMPS).
PolishResult polish_euclidean(const Instance& instance, const FormationResult& milp_result,
                              const PolishSettings& settings = PolishSettings{});

// The lower bound alone: closest_balanced_formation on the instance with spacing
// s cos(pi/K) (rounded down), K = settings.spacing_facets. Its `bound` bounds the Euclidean
// optimum from below.
FormationResult inscribed_polygon_relaxation(const Instance& instance, const Settings& settings);

// Empty when targets lie in F (distance <= tol), their centroid is the CoM (within tol per
// coordinate) and every pair is Euclidean apart by at least spacing - tol; else the first
// problem. Written apart from the Ipopt model: only Footprint::distance and plain arithmetic.
std::string euclidean_feasibility_problem(const Instance& instance,
                                          const std::vector<Vec2>& targets, double tol = 1e-9);

}  // namespace formbench::milp
