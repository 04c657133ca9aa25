// Exact (GMP rational) parts of the certification: safe bounds of leaves from LP duals
// (Neumaier-Shcherbina), exact infeasibility from Farkas rays, and the exact re-solve of the
// incumbent's basis that yields rational targets.
#pragma once

#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "formbench/lib/instance.h"
#include "formbench/milp/dual_simplex.h"
#include "interval.h"
#include "model.h"

namespace formbench::milp::detail {

class IntervalRowsCache;

// A lower bound, valid in exact arithmetic, on the node LP of decisions: for any y,
// c^T x = (c - A^T y)^T x + y^T (A x) >= sum_j min over [l_j,u_j] of d_j x_j + sum_r min over
// the row range of y_r s_r, evaluated in rationals with y's entries clamped to the sign the
// row's finite side allows (Neumaier & Shcherbina 2004). Rounded down to a double.
// cache (here and below): the caller's IntervalRowsCache for many nodes of one model, which
// keeps the interval rows instead of building them per node; the result is the same.
double safe_bound(const Model& m, const std::vector<Decision>& decisions,
                  const Eigen::VectorXd& row_dual, IntervalRowsCache* cache = nullptr);

// The interval rows of the node LPs of one model (one search), kept for its closed leaves:
// node_independent_rows<Interval>(m), built again only when the rows it holds have changed (the
// model's order rows, hull cuts and cluster cuts, compared by value: a search sets, appends and
// clears them, or its centroid-row switch), and each decision's rows (add_decision_rows for it
// alone), built once. The rest of the model (geometry, anchors, CoM, spacing, facets) is fixed
// for the cache's life; a change of the anchors, CoM, spacing, facets or piece counts clears it
// anyway (the rings are not compared).
class IntervalRowsCache {
 public:
  // node_independent_rows<Interval>(m); nullptr when the intervals could not decide a
  // comparison while building them (then every bound builds its own rows).
  const LpData<Interval>* rows(const Model& m);
  // The node LP's rows in order as blocks: rows(m), then each decision's rows (column-bound
  // decisions have none). False when some block is undecided (then build the LP whole).
  bool node_rows(const Model& m, const std::vector<Decision>& decisions,
                 std::vector<const LpData<Interval>*>* blocks);
  // The node LP's columns, add_columns<Interval> at margin 0, into *own: the costs, the offset
  // and the columns of robots without a region decision kept (they depend on the start
  // points, anchors, bounding box and lambda only: compared on every call, the anchors by
  // check_model), the others built.
  // False when the kept ones could not be decided (then build them whole).
  bool node_columns(const Model& m, const std::vector<Decision>& decisions, LpData<Interval>* own);

 private:
  struct Key {
    int kind, i, j, k;
    bool operator==(const Key& o) const {
      return kind == o.kind && i == o.i && j == o.j && k == o.k;
    }
  };
  struct KeyHash {
    size_t operator()(const Key& key) const;
  };
  struct Block {
    bool decided = false;
    LpData<Interval> rows;
  };
  void check_model(const Model& m);

  bool built_ = false, decided_ = false, centroid_rows_ = true;
  std::vector<OrderRow> order_rows_;
  std::vector<std::pair<int, int>> hull_cuts_;
  std::vector<ClusterCut> cluster_cuts_;
  LpData<Interval> rows_;
  // node_columns' kept columns and what they depend on.
  bool columns_built_ = false, columns_decided_ = false;
  LpData<Interval> columns_;
  std::vector<Vec2> columns_start_;  // the anchors are check_model's
  Box columns_bbox_{};
  Vec2 columns_lambda_{0, 0};
  std::vector<char> touched_;
  // What the rows depend on besides the rings and the cuts: checked on every call.
  std::vector<Vec2> anchor_, facets_;
  Vec2 com_{0, 0};
  double spacing_ = 0;
  size_t pieces_[3] = {0, 0, 0};
  std::unordered_map<Key, Block, KeyHash> decision_rows_;
};

// safe_bound and safe_infeasibility try interval_bound / interval_infeasible first and use the
// rational versions below only when the intervals cannot decide.
double rational_safe_bound(const Model& m, const std::vector<Decision>& decisions,
                           const Eigen::VectorXd& row_dual);
double rational_safe_infeasibility(const Model& m, const std::vector<Decision>& decisions,
                                   const Eigen::VectorXd& ray);
// True when outward-rounded intervals prove the Farkas ray (false: not decided).
bool interval_infeasible(const Model& m, const std::vector<Decision>& decisions,
                         const Eigen::VectorXd& ray, IntervalRowsCache* cache = nullptr);

// The Neumaier-Shcherbina bound of the node LP of decisions from interval enclosures: the LP's
// data as build_lp<Interval> encloses it, d_j = c_j - (A^T y)_j and the row part enclosed by
// floating-point sums with an a-priori bound on their rounding error (exact.cc), and per column
// a lower bound of min over its box of d_j x_j from the enclosures of d_j and of the column's
// bounds. ok is false when the intervals could not decide something exact arithmetic decides
// (then use the rational safe_bound); empty when the node's box is empty.
struct IntervalBound {
  bool ok = false;
  bool empty = false;
  double rows_lo = 0;           // offset + sum_r y_r * (chosen row side), rounded down
  std::vector<double> term_lo;  // per column: min over [l_j, u_j] of d_j x_j, rounded down
  std::vector<Interval> d, col_lo, col_hi;  // enclosures of d_j = 1 - (A^T y)_j and of the box
  // rows_lo + sum of term_lo, rounded down.
  double sum_down() const;
};
IntervalBound interval_bound(const Model& m, const std::vector<Decision>& decisions,
                             const Eigen::VectorXd& row_dual, IntervalRowsCache* cache = nullptr);

// +infinity when the node LP is proven infeasible exactly (an empty box, or the Farkas ray
// shows that y^T(Ax) cannot take the value y^T s requires), -infinity otherwise.
double safe_infeasibility(const Model& m, const std::vector<Decision>& decisions,
                          const Eigen::VectorXd& ray, IntervalRowsCache* cache = nullptr);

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
