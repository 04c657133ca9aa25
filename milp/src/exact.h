// Exact (GMP rational) parts of the certification: safe bounds of leaves from LP duals
// (Neumaier-Shcherbina), exact infeasibility from Farkas rays, and the exact re-solve of the
// incumbent's basis that yields rational targets.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "formbench/lib/instance.h"
#include "formbench/milp/dual_simplex.h"
#include "interval.h"
#include "model.h"

namespace formbench::milp::detail {

// A lower bound, valid in exact arithmetic, on the node LP of decisions: for any y,
// c^T x = (c - A^T y)^T x + y^T (A x) >= sum_j min over [l_j,u_j] of d_j x_j + sum_r min over
// the row range of y_r s_r, evaluated in rationals with y's entries clamped to the sign the
// row's finite side allows (Neumaier & Shcherbina 2004). Rounded down to a double.
// fixed_rows (here and below): node_independent_rows<Interval>(m) when the caller keeps it for
// many nodes of one model; the result is the same.
double safe_bound(const Model& m, const std::vector<Decision>& decisions,
                  const Eigen::VectorXd& row_dual, const LpData<Interval>* fixed_rows = nullptr);

// node_independent_rows<Interval>(m) for the closed leaves of one search, built again only when
// the rows it holds have changed: the model's order rows, hull cuts and cluster cuts (compared
// by value: a search sets, appends and clears them) or its centroid-row switch; the rest of the
// model (geometry, anchors) is fixed per search. rows() is nullptr when the intervals could not
// decide a comparison while building them (then every bound builds its own rows).
class IntervalRowsCache {
 public:
  const LpData<Interval>* rows(const Model& m);

 private:
  bool built_ = false, decided_ = false, centroid_rows_ = true;
  std::vector<OrderRow> order_rows_;
  std::vector<std::pair<int, int>> hull_cuts_;
  std::vector<ClusterCut> cluster_cuts_;
  LpData<Interval> rows_;
};

// safe_bound and safe_infeasibility try interval_bound / interval_infeasible first and use the
// rational versions below only when the intervals cannot decide.
double rational_safe_bound(const Model& m, const std::vector<Decision>& decisions,
                           const Eigen::VectorXd& row_dual);
double rational_safe_infeasibility(const Model& m, const std::vector<Decision>& decisions,
                                   const Eigen::VectorXd& ray);
// True when outward-rounded intervals prove the Farkas ray (false: not decided).
bool interval_infeasible(const Model& m, const std::vector<Decision>& decisions,
                         const Eigen::VectorXd& ray, const LpData<Interval>* fixed_rows = nullptr);

// The Neumaier-Shcherbina bound of the node LP of decisions in outward-rounded interval
// arithmetic (interval.h), term by term: a lower bound of the constant and row part, and per
// column a lower bound of min over its box of d_j x_j, with the enclosures of d_j and of the
// column's bounds. ok is false when the intervals could not decide something exact arithmetic
// decides (then use the rational safe_bound); empty when the node's box is empty.
struct IntervalBound {
  bool ok = false;
  bool empty = false;
  double rows_lo = 0;           // offset + sum_r y_r * (chosen row side), rounded down
  std::vector<double> term_lo;  // per column: min over [l_j, u_j] of d_j x_j, rounded down
  std::vector<Interval> d, col_lo, col_hi;  // enclosures of d_j = 1 - (A^T y)_j and of the box
  // rows_lo + sum of term_lo except column skip (-1: none) + extra, rounded down.
  double sum_down(int skip = -1, double extra = 0) const;
};
IntervalBound interval_bound(const Model& m, const std::vector<Decision>& decisions,
                             const Eigen::VectorXd& row_dual,
                             const LpData<Interval>* fixed_rows = nullptr);

// +infinity when the node LP is proven infeasible exactly (an empty box, or the Farkas ray
// shows that y^T(Ax) cannot take the value y^T s requires), -infinity otherwise.
double safe_infeasibility(const Model& m, const std::vector<Decision>& decisions,
                          const Eigen::VectorXd& ray, const LpData<Interval>* fixed_rows = nullptr);

struct ExactSolution {
  bool feasible = false;
  std::vector<Vec2> targets;
  std::vector<std::pair<std::string, std::string>> exact_targets;
  double objective = 0;  // exact objective rounded to nearest
  long lp_iterations = 0;
};

// Rational targets for the incumbent leaf: decisions are completed for every robot and pair
// that is within 1e-7 of a constraint, the completed LP is re-solved (warm) in doubles, its
// basis is solved exactly, and the rational point is checked with the independent exact
// checker; when that fails, the decisions are tightened by a 1e-11 margin (LP primal tolerance
// 1e-13) and it is redone.
ExactSolution certify_incumbent(const Model& m, const Instance& inst,
                                const std::vector<Decision>& decisions, const Basis& basis,
                                int rows, const Eigen::VectorXd& x, double tol,
                                const LpSettings& lp);

}  // namespace formbench::milp::detail
