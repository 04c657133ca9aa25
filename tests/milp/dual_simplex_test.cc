// The dual simplex against an independent optimality certificate (primal feasibility, dual
// feasibility and complementary slackness checked here from x and y alone), Farkas rays of
// infeasible LPs checked by interval reasoning, and warm starts against cold solves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "formbench/lib/random.h"
#include "formbench/milp/dual_simplex.h"

namespace formbench::milp {
namespace {

// Random LP with boxed columns and rows of every kind around a random point (so feasible).
LpProblem random_lp(Rng& rng, int rows, int cols) {
  LpProblem p;
  p.a = Eigen::MatrixXd::Zero(rows, cols);
  p.cost.resize(cols);
  p.col_lower.resize(cols);
  p.col_upper.resize(cols);
  Eigen::VectorXd x0(cols);
  for (int j = 0; j < cols; ++j) {
    p.col_lower[j] = rng.uniform(-1, 0);
    p.col_upper[j] = p.col_lower[j] + rng.uniform(0.1, 2);
    p.cost[j] = rng.uniform(-1, 1);
    x0[j] = rng.uniform(p.col_lower[j], p.col_upper[j]);
    if (rng.uniform() < 0.2) p.col_upper[j] = p.col_lower[j];  // some fixed columns
    if (p.col_upper[j] == p.col_lower[j]) x0[j] = p.col_lower[j];
  }
  p.row_lower.resize(rows);
  p.row_upper.resize(rows);
  for (int r = 0; r < rows; ++r) {
    for (int j = 0; j < cols; ++j)
      if (rng.uniform() < 0.6) p.a(r, j) = rng.uniform(-1, 1);
    const double act = p.a.row(r).dot(x0);
    const int kind = static_cast<int>(rng.uniform_int(0, 3));
    p.row_lower[r] = kind == 1 ? -HUGE_VAL : act - (kind == 3 ? 0.0 : rng.uniform(0, 0.3));
    p.row_upper[r] = kind == 0 ? HUGE_VAL : act + (kind == 3 ? 0.0 : rng.uniform(0, 0.3));
  }
  return p;
}

void expect_kkt(const LpProblem& p, const LpResult& r, double tol = 1e-7) {
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  const Eigen::VectorXd act = p.a * r.x;
  const Eigen::VectorXd d = p.cost - p.a.transpose() * r.row_dual;
  for (int j = 0; j < p.num_cols(); ++j) {
    EXPECT_GE(r.x[j], p.col_lower[j] - tol);
    EXPECT_LE(r.x[j], p.col_upper[j] + tol);
    if (p.col_lower[j] == p.col_upper[j]) continue;
    if (r.x[j] > p.col_lower[j] + tol) {
      EXPECT_LE(d[j], tol) << "column " << j;
    }
    if (r.x[j] < p.col_upper[j] - tol) {
      EXPECT_GE(d[j], -tol) << "column " << j;
    }
  }
  for (int i = 0; i < p.num_rows(); ++i) {
    EXPECT_GE(act[i], p.row_lower[i] - tol);
    EXPECT_LE(act[i], p.row_upper[i] + tol);
    if (r.row_dual[i] > tol) {
      EXPECT_NEAR(act[i], p.row_lower[i], tol) << "row " << i;
    }
    if (r.row_dual[i] < -tol) {
      EXPECT_NEAR(act[i], p.row_upper[i], tol) << "row " << i;
    }
  }
  EXPECT_NEAR(r.objective, p.cost.dot(r.x), 1e-12);
}

TEST(DualSimplex, RandomLpsSatisfyTheOptimalityConditions) {
  Rng rng(7);
  for (int t = 0; t < 300; ++t) {
    SCOPED_TRACE("lp " + std::to_string(t));
    const int rows = static_cast<int>(rng.uniform_int(0, 12));
    const int cols = static_cast<int>(rng.uniform_int(1, 20));
    const LpProblem p = random_lp(rng, rows, cols);
    expect_kkt(p, solve_lp(p, nullptr));
  }
}

TEST(DualSimplex, WarmStartsAfterBoundChangesAndAddedRowsMatchColdSolves) {
  Rng rng(11);
  for (int t = 0; t < 100; ++t) {
    SCOPED_TRACE("lp " + std::to_string(t));
    LpProblem p = random_lp(rng, 6, 12);
    const LpResult first = solve_lp(p, nullptr);
    ASSERT_EQ(first.status, LpStatus::kOptimal);
    // Tighten a column's box around its optimal value and append a row cutting the optimum.
    const int j = static_cast<int>(rng.uniform_int(0, 11));
    p.col_upper[j] = std::max(p.col_lower[j], first.x[j] - 0.05);
    const Eigen::RowVectorXd row = Eigen::RowVectorXd::Random(12) * 0.0 +
                                   Eigen::RowVectorXd::Constant(12, rng.uniform(0.1, 1));
    p.a.conservativeResize(7, Eigen::NoChange);
    p.a.row(6) = row;
    p.row_lower.conservativeResize(7);
    p.row_upper.conservativeResize(7);
    p.row_lower[6] = row.dot(first.x) + 0.01;
    p.row_upper[6] = HUGE_VAL;
    const Basis warm = extend_basis(first.basis, 12, 6, 7);
    const LpResult w = solve_lp(p, &warm), c = solve_lp(p, nullptr);
    ASSERT_EQ(w.status, c.status);
    if (c.status == LpStatus::kOptimal) {
      EXPECT_NEAR(w.objective, c.objective, 1e-9);
      expect_kkt(p, w);
    }
  }
}

// Warm starts from the parent's factored basis (BasisFactor: B^-1 extended by blocks for the
// appended rows) against cold solves, with bound changes and one or two appended rows; with
// change_costs every column's cost changes too, so the factor's y must not be the child's start.
// With kept, the factor is the one the parent's solve ended with (solve_lp's final_factor: B^-1
// as its pivots updated it, rows in the solve's order), else factor_basis's.
// Returns the number of children solved to optimality.
int factored_children(Rng& rng, int trials, bool change_costs, bool kept = false,
                      int* permuted = nullptr) {
  int used = 0;
  for (int t = 0; t < trials; ++t) {
    SCOPED_TRACE("lp " + std::to_string(t));
    LpProblem p = random_lp(rng, 6, 12);
    BasisFactor f;
    const LpResult first =
        kept ? solve_lp(p, nullptr, default_lp_settings(), nullptr, &f) : solve_lp(p, nullptr);
    EXPECT_EQ(first.status, LpStatus::kOptimal);
    if (first.status != LpStatus::kOptimal) continue;
    if (kept) {
      EXPECT_EQ(f.basis, first.basis);
      EXPECT_EQ(f.rows, 6);
      if (permuted && !std::is_sorted(f.head.begin(), f.head.end())) ++*permuted;
    } else {
      EXPECT_TRUE(factor_basis(p, first.basis, default_lp_settings(), &f));
    }
    const int j = static_cast<int>(rng.uniform_int(0, 11));
    p.col_upper[j] = std::max(p.col_lower[j], first.x[j] - 0.05);
    const int added = 1 + t % 2;
    p.a.conservativeResize(6 + added, Eigen::NoChange);
    p.row_lower.conservativeResize(6 + added);
    p.row_upper.conservativeResize(6 + added);
    for (int r = 6; r < 6 + added; ++r) {
      for (int c = 0; c < 12; ++c) p.a(r, c) = rng.uniform(-1, 1);
      p.row_lower[r] = p.a.row(r).dot(first.x) + 0.01;
      p.row_upper[r] = HUGE_VAL;
    }
    if (change_costs)
      for (int c = 0; c < 12; ++c) p.cost[c] += 0.5 * (c % 2 == 0 ? 1 : -1);
    const Basis warm = extend_basis(first.basis, 12, 6, 6 + added);
    const LpResult w = solve_lp(p, &warm, default_lp_settings(), &f), c = solve_lp(p, nullptr);
    EXPECT_EQ(w.status, c.status);
    if (c.status == LpStatus::kOptimal && w.status == c.status) {
      EXPECT_NEAR(w.objective, c.objective, 1e-9);
      expect_kkt(p, w);
      ++used;
    }
  }
  return used;
}

TEST(DualSimplex, WarmStartsFromAFactoredParentBasisMatchColdSolves) {
  Rng rng(17);
  EXPECT_GT(factored_children(rng, 100, false), 30);
}

// The factor a solve ends with serves the children as factor_basis's does, its rows in the
// solve's order of basic variables (the test counts the factors whose order is not the index
// order: they are the ones a start that assumed index order would get wrong).
TEST(DualSimplex, WarmStartsFromTheFactorASolveEndedWithMatchColdSolves) {
  Rng rng(31);
  int permuted = 0;
  EXPECT_GT(factored_children(rng, 100, false, true, &permuted), 30);
  EXPECT_GT(factored_children(rng, 50, true, true, &permuted), 15);
  EXPECT_GT(permuted, 20);
}

// A factor carries y = B^-T c_B for the children; a child whose basic columns cost otherwise
// must not start from it.
TEST(DualSimplex, AFactorsDualsAreNotReusedWhenTheCostsChanged) {
  Rng rng(29);
  EXPECT_GT(factored_children(rng, 50, true), 15);
}

// The pivots update y, the reduced costs and x_B in place (B^-1 is refactored every
// refactor_interval pivots): long solves end at the same optimum, satisfying the conditions,
// whether the updates run for 2, 40 or all pivots between refactors.
TEST(DualSimplex, LongSolvesWithUpdatedDualsAndPrimalsMatchAcrossRefactorIntervals) {
  Rng rng(23);
  long pivots = 0, longest = 0;
  for (int t = 0; t < 20; ++t) {
    SCOPED_TRACE("lp " + std::to_string(t));
    const LpProblem p = random_lp(rng, 40, 60);
    double objective = 0;
    for (int interval : {2, 40, 1000000}) {
      LpSettings s = default_lp_settings();
      s.refactor_interval = interval;
      const LpResult r = solve_lp(p, nullptr, s);
      expect_kkt(p, r);
      if (interval == 2) {
        objective = r.objective;
        pivots += r.iterations;
        longest = std::max<long>(longest, r.iterations);
      } else {
        EXPECT_NEAR(r.objective, objective, 1e-9);
      }
    }
  }
  EXPECT_GT(longest, 40);  // some solves run past a refactor at the default interval
  EXPECT_GT(pivots, 20 * 10);
}

// With a coarse pivot tolerance the ratio test passes over small entries of the pivot row, whose
// reduced costs then change sign in a pivot: the bound flips that follow move x_B, which must
// then be recomputed (the conditions are checked at the tolerance the solve ran with).
TEST(DualSimplex, BoundFlipsAfterAPivotKeepThePrimalExact) {
  Rng rng(31);
  int solved = 0;
  for (int t = 0; t < 40; ++t) {
    SCOPED_TRACE("lp " + std::to_string(t));
    const LpProblem p = random_lp(rng, 30, 40);
    LpSettings s = default_lp_settings();
    s.pivot_tolerance = 0.05;
    s.refactor_interval = 1000000;
    const LpResult r = solve_lp(p, nullptr, s);
    if (r.status != LpStatus::kOptimal) continue;  // such a tolerance can end a solve early
    expect_kkt(p, r, 1e-6);
    ++solved;
  }
  EXPECT_GT(solved, 20);
}

// A warm basis whose basic columns are dependent (two equal columns) cannot be factored: the
// solve falls back to the slack basis and still ends at the optimum.
TEST(DualSimplex, ASingularWarmBasisFallsBackToTheSlackBasis) {
  Rng rng(37);
  for (int t = 0; t < 20; ++t) {
    SCOPED_TRACE("lp " + std::to_string(t));
    LpProblem p = random_lp(rng, 4, 6);
    p.a.col(1) = p.a.col(0);
    p.col_lower[1] = p.col_lower[0];
    p.col_upper[1] = p.col_lower[0] + 1;
    const LpResult cold = solve_lp(p, nullptr);
    Basis warm(6 + 4, VarStatus::kAtLower);
    warm[0] = warm[1] = VarStatus::kBasic;  // dependent
    for (int r = 2; r < 4; ++r) warm[6 + r] = VarStatus::kBasic;
    BasisFactor f;
    EXPECT_FALSE(factor_basis(p, warm, default_lp_settings(), &f));
    const LpResult w = solve_lp(p, &warm);
    ASSERT_EQ(w.status, cold.status);
    if (cold.status == LpStatus::kOptimal) {
      EXPECT_NEAR(w.objective, cold.objective, 1e-9);
      expect_kkt(p, w);
    }
  }
}

// An LP of tests/milp/data (format in the files' header), dense (the solver reads any LP by its
// columns); *reference is the HiGHS optimum the header states.
LpProblem read_lp_fixture(const std::string& name, double* reference) {
  std::ifstream in(std::string(FORMBENCH_SOURCE_DIR) + "/tests/milp/data/" + name);
  EXPECT_TRUE(in) << name;
  std::string line, text;
  const std::string key = "optimum: ";
  while (std::getline(in, line)) {
    if (line.rfind('#', 0) != 0) {
      text += line + '\n';
    } else if (const size_t at = line.find(key); at != std::string::npos) {
      *reference = std::strtod(line.c_str() + at + key.size(), nullptr);
    }
  }
  std::istringstream s(text);
  auto num = [&s] {  // strtod reads "inf" and "-inf"
    std::string t;
    s >> t;
    return std::strtod(t.c_str(), nullptr);
  };
  int rows = 0, cols = 0, nonzeros = 0;
  s >> rows >> cols >> nonzeros;
  LpProblem p;
  p.a = Eigen::MatrixXd::Zero(rows, cols);
  for (int k = 0; k < nonzeros; ++k) {
    int r = 0, c = 0;
    s >> r >> c;
    p.a(r, c) = num();
  }
  p.cost.resize(cols);
  p.col_lower.resize(cols);
  p.col_upper.resize(cols);
  for (int c = 0; c < cols; ++c) {
    p.cost[c] = num();
    p.col_lower[c] = num();
    p.col_upper[c] = num();
  }
  p.row_lower.resize(rows);
  p.row_upper.resize(rows);
  for (int r = 0; r < rows; ++r) {
    p.row_lower[r] = num();
    p.row_upper[r] = num();
  }
  EXPECT_TRUE(s) << name << ": truncated";
  return p;
}

// Node LPs of a scene (bench-milp scene N = 20 seed 14) on which the dual simplex once failed
// warm and cold: a pivot on 5.9e-9 corrupted B^-1, and after smaller pivots a one-sided row's
// reduced cost came out just past the dual tolerance on the wrong side, where no bound flip can
// mend it. They need the pivot tolerance and the cost shift (LpSettings).
TEST(DualSimplex, NodeLpsWithUnflippableDualInfeasibilitiesAreSolved) {
  for (const char* name : {"scene20_seed14_node_lp_0.txt", "scene20_seed14_node_lp_1.txt"}) {
    SCOPED_TRACE(name);
    double highs = HUGE_VAL;
    const LpProblem p = read_lp_fixture(name, &highs);
    ASSERT_TRUE(p.num_rows() > 100 && p.num_cols() == 80 && std::isfinite(highs)) << "fixture";
    const LpResult r = solve_lp(p, nullptr);
    expect_kkt(p, r);
    EXPECT_NEAR(r.objective, highs, 1e-7);
  }
}

TEST(DualSimplex, InfeasibleLpsComeWithAValidFarkasRay) {
  Rng rng(3);
  int seen = 0;
  for (int t = 0; t < 200; ++t) {
    LpProblem p = random_lp(rng, 5, 8);
    // Push one row's range beyond what the column box allows.
    double max_act = 0;
    for (int j = 0; j < 8; ++j)
      max_act += std::max(p.a(0, j) * p.col_lower[j], p.a(0, j) * p.col_upper[j]);
    p.row_lower[0] = max_act + rng.uniform(0.01, 1);
    p.row_upper[0] = HUGE_VAL;
    const LpResult r = solve_lp(p, nullptr);
    ASSERT_EQ(r.status, LpStatus::kInfeasible) << t;
    // 0 = y^T (A x - s) for every feasible (x, s). Show that g^T x - y^T s (g = A^T y) is
    // bounded away from 0 over the boxes for y = +-ray, after zeroing the entries whose row
    // range is unbounded in the harmful direction (any y is allowed, so this stays valid).
    bool proven = false;
    for (double sign : {1.0, -1.0}) {
      Eigen::VectorXd y = sign * r.row_dual;
      for (int i = 0; i < 5; ++i) {
        if (y[i] > 0 && !std::isfinite(p.row_upper[i])) y[i] = 0;
        if (y[i] < 0 && !std::isfinite(p.row_lower[i])) y[i] = 0;
      }
      const Eigen::VectorXd g = p.a.transpose() * y;
      double low = 0;  // min over the boxes of g^T x - y^T s
      for (int j = 0; j < 8; ++j) low += std::min(g[j] * p.col_lower[j], g[j] * p.col_upper[j]);
      for (int i = 0; i < 5; ++i)
        if (y[i] != 0) low -= y[i] > 0 ? y[i] * p.row_upper[i] : y[i] * p.row_lower[i];
      proven = proven || low > 1e-9;
    }
    EXPECT_TRUE(proven) << t;
    ++seen;
  }
  EXPECT_EQ(seen, 200);
}

TEST(DualSimplex, SmallLpWithAClosedFormOptimum) {
  // min -x - y  s.t.  x + 2y <= 4, 3x + y <= 6, 0 <= x, y <= 10: optimum at (8/5, 6/5).
  LpProblem p;
  p.a.resize(2, 2);
  p.a << 1, 2, 3, 1;
  p.cost = Eigen::Vector2d(-1, -1);
  p.col_lower = Eigen::Vector2d(0, 0);
  p.col_upper = Eigen::Vector2d(10, 10);
  p.row_lower = Eigen::Vector2d(-HUGE_VAL, -HUGE_VAL);
  p.row_upper = Eigen::Vector2d(4, 6);
  const LpResult r = solve_lp(p, nullptr);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 1.6, 1e-12);
  EXPECT_NEAR(r.x[1], 1.2, 1e-12);
  EXPECT_NEAR(r.objective, -2.8, 1e-12);
}

}  // namespace
}  // namespace formbench::milp
