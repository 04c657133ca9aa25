#include "formbench/lib/load_model.h"

#include <Eigen/SVD>
#include <cmath>

#include <gtest/gtest.h>

#include "formbench/lib/random.h"

namespace formbench {
namespace {

Footprint square(double h) { return Footprint({{-h, -h}, {h, -h}, {h, h}, {-h, h}}); }

// Minimum-norm least squares by the SVD pseudo-inverse: an algorithm independent of the
// complete orthogonal decomposition the library uses.
std::vector<double> pinv_loads(const std::vector<Vec2>& rel, double w) {
  Eigen::MatrixXd a(3, static_cast<Eigen::Index>(rel.size()));
  for (size_t i = 0; i < rel.size(); ++i)
    a.col(static_cast<Eigen::Index>(i)) << 1, rel[i].x, rel[i].y;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-10);
  const Eigen::VectorXd l = svd.solve(Eigen::Vector3d(w, 0, 0));
  return {l.data(), l.data() + l.size()};
}

TEST(SuccessThreshold, ReproducesPaperTableI) {
  const int ns[] = {3, 5, 10, 15, 20};
  const double paper[] = {1.6049, 1.2999, 0.7954, 0.5086, 0.3374};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(success_threshold(ns[k], 0.15), paper[k], 5e-5) << ns[k];
}

TEST(SuccessThreshold, IsSLoadOfTheWorstVector) {
  // The worst vector of §III-F: one robot a = (1 + d(N-1))/N, the rest a - d.
  for (int n : {3, 5, 10, 15, 20}) {
    const double d = 0.15, a = (1 + d * (n - 1)) / n;
    std::vector<double> l(static_cast<size_t>(n), a - d);
    l[0] = a;
    EXPECT_NEAR(load_similarity(l), success_threshold(n, d), 1e-6) << n;
  }
}

TEST(Loads, CentroidAtComGivesEqualLoads) {
  Rng rng(7);
  const Footprint f = square(100.0);
  for (int n : {3, 4, 5, 10, 20}) {
    std::vector<Vec2> p;
    Vec2 sum;
    for (int i = 0; i < n - 1; ++i) {
      p.push_back({rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4)});
      sum += p.back();
    }
    const Vec2 com{0.1, -0.05};
    p.push_back(com * n - sum);  // makes the centroid exactly the CoM (up to rounding)
    ASSERT_TRUE(f.contains(p.back()));
    const LoadResult r = evaluate_loads(f, com, p);
    for (double l : r.loads) EXPECT_NEAR(l, 1.0 / n, 1e-9);
    EXPECT_NEAR(r.s_load, 2.0, 1e-6);
    EXPECT_TRUE(r.success);
    EXPECT_TRUE(r.strict_success);
  }
}

TEST(Loads, OneRobotAtTheComSucceeds) {
  const LoadResult r = evaluate_loads(square(1.0), {0.1, 0.1}, {{0.1, 0.1}});
  EXPECT_NEAR(r.s_load, 2.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.tau_s, 2.0);
  EXPECT_TRUE(r.success);
  // The normalisation (Eq. 17) hides a single robot's imbalance: off the CoM it still reads 1.
  EXPECT_NEAR(evaluate_loads(square(1.0), {0.1, 0.1}, {{0.5, 0.1}}).loads[0], 1.0, 1e-6);
}

TEST(Loads, AVectorThatCarriesNothingIsNeverAStrictSuccess) {
  // A CoM so far away that the rank threshold drops the row of ones: the loads no longer sum to
  // the weight, and a zero spread must not read as a balanced formation.
  const LoadResult r =
      evaluate_loads(square(1.0), {1e300, 1e300}, {{0.1, 0.1}, {-0.2, 0.3}, {0.4, -0.5}});
  double sum = 0;
  for (double l : r.loads) sum += l;
  EXPECT_GT(std::abs(sum - 1.0), 1e-6);
  EXPECT_FALSE(r.strict_success);
  EXPECT_FALSE(r.success);
}

TEST(Loads, NoRobotInsideGivesZero) {
  const LoadResult r = evaluate_loads(square(0.1), {0, 0}, {{0.5, 0.5}, {-0.6, 0.2}, {0.9, -0.9}});
  EXPECT_EQ(r.num_inside, 0);
  EXPECT_EQ(r.s_load, 0.0);
  EXPECT_FALSE(r.success);
  for (double l : r.loads) EXPECT_EQ(l, 0.0);
}

TEST(Loads, EquilibriumHoldsForThreeOrMoreNonCollinear) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 3 + static_cast<int>(rng.uniform_int(0, 12));
    std::vector<Vec2> rel;
    for (int i = 0; i < k; ++i) rel.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const std::vector<double> l = equilibrium_loads(rel, 1.0);
    double s = 0, mx = 0, my = 0;
    for (int i = 0; i < k; ++i) {
      s += l[static_cast<size_t>(i)];
      mx += l[static_cast<size_t>(i)] * rel[static_cast<size_t>(i)].x;
      my += l[static_cast<size_t>(i)] * rel[static_cast<size_t>(i)].y;
    }
    EXPECT_NEAR(s, 1.0, 1e-9);
    EXPECT_NEAR(mx, 0.0, 1e-9);
    EXPECT_NEAR(my, 0.0, 1e-9);
  }
}

TEST(Loads, RankDeficientCasesMatchPseudoInverse) {
  Rng rng(5);
  std::vector<std::vector<Vec2>> cases = {
      {{0.3, -0.2}},                                      // k = 1
      {{0.3, -0.2}, {-0.1, 0.4}},                         // k = 2
      {{-0.3, -0.3}, {0.0, 0.0}, {0.2, 0.2}},             // collinear through the CoM
      {{-0.3, 0.1}, {0.1, 0.1}, {0.5, 0.1}, {0.7, 0.1}},  // collinear, off the CoM
  };
  for (int t = 0; t < 50; ++t)
    cases.push_back(
        {{rng.uniform(-1, 1), rng.uniform(-1, 1)}, {rng.uniform(-1, 1), rng.uniform(-1, 1)}});
  for (const auto& rel : cases) {
    const auto l = equilibrium_loads(rel, 1.0);
    const auto ref = pinv_loads(rel, 1.0);
    ASSERT_EQ(l.size(), ref.size());
    for (size_t i = 0; i < l.size(); ++i) EXPECT_NEAR(l[i], ref[i], 1e-9);
  }
  // k = 1 in closed form: L = w / (1 + x^2 + y^2).
  EXPECT_NEAR(equilibrium_loads({{0.3, -0.2}}, 1.0)[0], 1.0 / (1 + 0.09 + 0.04), 1e-12);
}

TEST(Loads, RobotOutsideCarriesNothing) {
  Rng rng(3);
  const Footprint f = square(0.2);
  for (int t = 0; t < 100; ++t) {
    std::vector<Vec2> p;
    for (int i = 0; i < 6; ++i) p.push_back({rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4)});
    const LoadResult r = evaluate_loads(f, {0.01, 0.02}, p);
    double sum = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(r.inside[i], f.contains(p[i]));
      if (!r.inside[i]) {
        EXPECT_EQ(r.loads[i], 0.0);
      }
      sum += r.loads[i];
    }
    if (r.num_inside > 0) {
      EXPECT_NEAR(sum, 1.0, 1e-6);
    }
    EXPECT_FALSE(r.all_inside && r.num_inside < 6);
  }
}

TEST(Loads, StrictCriterionIsNotImpliedByThePapers) {
  // A load vector that passes S_load >= tau_s but has max - min > 0.15 (SPEC §2): for N = 20 the
  // threshold admits several robots spread by more than d, as long as the norm stays small.
  const int n = 20;
  std::vector<double> l(n, 1.0 / n);
  l[0] += 0.09;
  l[1] -= 0.09;  // difference 0.18 + ...
  l[2] += 0.0;
  const double s = load_similarity(l);
  const double tau = success_threshold(n, 0.15);
  EXPECT_GE(s, tau);
  EXPECT_GT(l[0] - l[1], 0.15);
}

}  // namespace
}  // namespace formbench
