// formbench's own LP solver: a bounded dual simplex on a dense basis inverse (Eigen). The
// branch-and-bound of formation.h solves thousands of tiny LPs (4N boxed columns, a few dozen
// rows) that differ from their parent by one bound change or one added row, so the solver is
// built for warm starts: every column is boxed, the slack basis is always dual feasible, and a
// parent's basis stays dual feasible after tightening bounds or appending rows.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace formbench::milp {

// Tolerances and limits of the dual simplex, in the units of the LP data (metres here).
struct LpSettings {
  double primal_feasibility_tolerance = 1e-9;  // a basic value may leave its bounds by this much
  double dual_feasibility_tolerance = 1e-9;    // a reduced cost may have the wrong sign by this
  // Smallest |alpha| accepted in the ratio test. 1e-9 let a pivot on 5.9e-9 through, after
  // which B^-1 was garbage (tests/milp/data/scene20_seed14_node_lp_1.txt).
  double pivot_tolerance = 1e-7;
  // Largest cost shift that mends a wrong-signed reduced cost no bound flip can (a one-sided
  // row's logical); past it the solve fails (kNumericalTrouble).
  double max_cost_shift = 1e-6;
  int max_iterations = 20000;  // per solve; then kIterationLimit
  int refactor_interval = 40;  // recompute B^-1 by LU every this many pivots
};

// The default settings (the values above), for symmetry with the MILP settings.
LpSettings default_lp_settings();

// An LP   minimise c^T x  subject to  row_lower <= A x <= row_upper,  col_lower <= x <= col_upper.
// Every column must have finite bounds (the warm-start and safe-bound arguments need it); rows
// may have infinite bounds (+-HUGE_VAL), and row_lower == row_upper makes an equality.
// A is given either dense (a) or by its columns (sparse, when sparse.used): the solver works on
// columns either way, and the branch-and-bound's node LPs (a few nonzeros per column) are built
// sparse so that no rows x cols matrix is allocated per solve.
struct SparseColumns {
  bool used = false;
  int rows = 0, cols = 0;
  std::vector<int> start;     // cols + 1 offsets into index/value
  std::vector<int> index;     // row of each nonzero
  std::vector<double> value;  // its value
};
struct LpProblem {
  Eigen::MatrixXd a;  // rows x cols, dense (unused when sparse.used)
  SparseColumns sparse;
  Eigen::VectorXd cost;
  Eigen::VectorXd col_lower, col_upper;
  Eigen::VectorXd row_lower, row_upper;
  int num_rows() const { return sparse.used ? sparse.rows : static_cast<int>(a.rows()); }
  int num_cols() const { return sparse.used ? sparse.cols : static_cast<int>(a.cols()); }
};

// What the LP turned out to be (the call itself always "works"; bad data is a precondition).
enum class LpStatus { kOptimal, kInfeasible, kIterationLimit, kNumericalTrouble };

// Status of one variable in a basis. Variables 0..cols-1 are the columns, cols..cols+rows-1 the
// rows' logical variables (the row activity A_r x).
enum class VarStatus : std::int8_t { kBasic, kAtLower, kAtUpper };

// A basis: the status of every column and every row's logical, in that order.
using Basis = std::vector<VarStatus>;

struct LpResult {
  LpStatus status = LpStatus::kNumericalTrouble;
  double objective = 0;  // c^T x when optimal
  Eigen::VectorXd x;     // column values
  // y with c - A^T y = reduced costs (optimal), or a Farkas ray. When the solve shifted costs
  // (LpSettings::max_cost_shift), y is the final basis's under the original costs, so a
  // one-sided row's entry may have the wrong sign by up to the shift.
  Eigen::VectorXd row_dual;
  Basis basis;  // final basis (columns, then rows)
  int iterations = 0;
};

// A basis of an LP together with its inverse B^-1, to warm-start many LPs that extend that LP
// (the children of a branch-and-bound node: changed column bounds, appended rows whose
// logicals are basic) without refactoring: B^-1 of the extended basis is the block
// [B^-1 0; a_B^T B^-1 -I] for the appended rows a.
struct BasisFactor {
  BasisFactor() = default;
  BasisFactor(BasisFactor&&) = default;
  BasisFactor& operator=(BasisFactor&&) = default;
  ~BasisFactor();  // gives the storage of B^-1 back to the solver's buffers

  Basis basis;
  int rows = 0;
  // B^-1, rows x rows column-major in the first rows^2 entries (the buffer a solve worked in,
  // taken over without a copy); empty when the basis could not be factored.
  std::vector<double> binv_storage;
  Eigen::Map<const Eigen::MatrixXd> binv() const { return {binv_storage.data(), rows, rows}; }
  // The basic variable of each row of B^-1 (a solve's order after its pivots); empty: the basic
  // variables in index order.
  std::vector<int> head;
  Eigen::VectorXd cost_basic, y;  // c_B and y = B^-T c_B (a solve from the factor reuses y)
  // Pivots applied to B^-1 since it was factored (0 from factor_basis): a solve from this
  // factor counts them towards LpSettings::refactor_interval.
  int updates = 0;
};

// Factors basis (of problem's size) into *out; false when it is not a valid nonsingular basis.
bool factor_basis(const LpProblem& problem, const Basis& basis, const LpSettings& settings,
                  BasisFactor* out);

// Solves problem by the bounded dual simplex. When warm_start holds a basis of the right size
// (rows appended since it was taken are made basic by extend_basis), it is the start; a basis
// that is singular or not dual feasible falls back to the slack basis, which always is, since
// all columns are boxed. On kInfeasible, row_dual is a Farkas ray y: no x in the column box has
// A x in the row box while y^T A x is outside the range the row box allows (formation.cc checks
// this exactly). The result is deterministic.
LpResult solve_lp(const LpProblem& problem, const Basis* warm_start,
                  const LpSettings& settings = default_lp_settings());
// As above; when factor holds the factored basis of problem's first factor->rows rows and
// warm_start is that basis extended (extend_basis), the start needs no factorisation. When the
// LP is solved to optimality and final_factor is given, it receives the final basis with the
// B^-1 the solve ended with, c_B and y = B^-T c_B, so that the LPs extending this one (its
// node's children) start from it without a factorisation.
LpResult solve_lp(const LpProblem& problem, const Basis* warm_start, const LpSettings& settings,
                  const BasisFactor* factor, BasisFactor* final_factor = nullptr);

// The basis of an LP with the same columns and old_rows rows, extended to new_rows rows by
// making the appended rows' logicals basic (which keeps a dual feasible basis dual feasible).
Basis extend_basis(const Basis& basis, int num_cols, int old_rows, int new_rows);

}  // namespace formbench::milp
