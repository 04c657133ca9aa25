// The LP of a branch-and-bound node: built from the model and the node's decisions, solved by
// the dual simplex warm-started from the parent's basis.
#pragma once

#include <vector>

#include "formbench/milp/dual_simplex.h"
#include "model.h"

namespace formbench::milp::detail {

// The LpData as the dual simplex's problem, A stored by columns (costs LpData::col_cost).
// A row may name a column twice: the entries then appear twice and add up.
LpProblem to_problem(const LpData<double>& d);

// The LP problems of a node's children, made from the node's own problem (to_problem of its
// build_lp, made once): a child's problem is the node's columns with the child's bounds, the
// node's rows and the rows of the child's own decisions, the same problem as to_problem of
// build_lp(m, child's decisions), to the bit. A node's children were built as LpData (the
// node's rows copied) and converted per child: 9 % of a scene N = 20 run (perf, before).
class ChildProblems {
 public:
  // base: build_lp(m, decisions), whose count base_decisions the children's decisions start with.
  ChildProblems(const Model& m, const LpData<double>& base, size_t base_decisions);
  // The node's own problem (meaningful when !base_empty()).
  const LpProblem& base() const { return base_; }
  bool base_empty() const { return base_empty_; }
  // The problem of decisions into *out and its objective constant into *offset; false when a
  // column's bounds are empty (then only out's row count is set).
  bool child(const std::vector<Decision>& decisions, LpProblem* out, double* offset) const;

 private:
  const Model& m_;
  LpProblem base_;
  bool base_empty_;
  double base_offset_;
  size_t base_decisions_;
};

// Targets (X_i, Y_i) of the LP point x.
std::vector<Vec2> targets_of(const Model& m, const Eigen::VectorXd& x);

// Solves the LP of decisions, warm-started from a parent's basis (parent_rows rows). On
// return *out holds the node's LP (objective includes the constant offset) and *rows its row
// count; kInfeasible also for empty boxes (then out->row_dual is empty). LP iterations are
// added to *iterations. A failed warm solve is retried cold.
// With factor (the parent's factored basis, factor_node), the warm start needs no
// factorisation.
LpStatus solve_node_lp(const Model& m, const std::vector<Decision>& dec, const Basis* parent,
                       int parent_rows, const LpSettings& lps, LpResult* out, int* rows,
                       long* iterations, const BasisFactor* factor = nullptr);

// The same on the node LP already built (build_lp); with final_factor, an optimal
// LP's final basis factored as its solve left it (solve_lp), for its own children.
LpStatus solve_node_lp(const LpData<double>& data, const Basis* parent, int parent_rows,
                       const LpSettings& lps, LpResult* out, int* rows, long* iterations,
                       const BasisFactor* factor = nullptr, BasisFactor* final_factor = nullptr);

// The same on a problem (ChildProblems::child) with objective constant offset: *rows is its
// row count.
LpStatus solve_node_problem(const LpProblem& p, double offset, const Basis* parent, int parent_rows,
                            const LpSettings& lps, LpResult* out, int* rows, long* iterations,
                            const BasisFactor* factor = nullptr,
                            BasisFactor* final_factor = nullptr);

// A child's LP from the node's problems: solve_node_problem on problems.child(decisions), or
// kInfeasible for an empty box (as solve_node_lp).
LpStatus solve_child_lp(const ChildProblems& problems, const std::vector<Decision>& decisions,
                        const Basis* parent, int parent_rows, const LpSettings& lps, LpResult* out,
                        int* rows, long* iterations, const BasisFactor* factor = nullptr,
                        BasisFactor* final_factor = nullptr);

// The factored basis of the node LP of decisions dec (false: singular or an empty box), to
// solve its children from; the second form on the LP already built.
bool factor_node(const Model& m, const std::vector<Decision>& dec, const Basis& basis,
                 const LpSettings& lps, BasisFactor* out);
bool factor_node(const LpData<double>& data, const Basis& basis, const LpSettings& lps,
                 BasisFactor* out);
bool factor_node(const ChildProblems& problems, const Basis& basis, const LpSettings& lps,
                 BasisFactor* out);

}  // namespace formbench::milp::detail
