// polish_euclidean: a closed-form Euclidean optimum, and on seeded rectangle-union and star
// instances the independent check, lower_bound <= objective <= the safe MILP's objective.
#include "formbench/milp/euclidean_polish.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formbench/milp/instances.h"

namespace formbench::milp {
namespace {

Instance two_robots_on_a_diagonal(double a, double s) {
  Instance inst;
  inst.footprint = Footprint::from_rectangles({{0, 0, 4, 4}});
  inst.com = {2, 2};
  inst.robots = {{2 - a, 2 - a}, {2 + a, 2 + a}};
  inst.spacing = s;
  return inst;
}

// Two robots at c -+ (a, a) with 2 a sqrt(2) < s, CoM c fixed: q_1 - q_0 = d determines both
// targets and the cost is ||d - (2a, 2a)||_1. The L1-closest point outside the disk of radius s
// is a vertex of the L1 ball, so one coordinate moves: the Euclidean optimum is
// sqrt(s^2 - 4a^2) - 2a, the L-infinity one s - 2a.
TEST(EuclideanPolish, TwoRobotsOnADiagonalMatchTheClosedForm) {
  const double a = 0.2, s = 1.0;
  const Instance inst = two_robots_on_a_diagonal(a, s);
  const FormationResult milp = closest_balanced_formation(inst);
  ASSERT_EQ(milp.status, SolveStatus::kOptimal);
  EXPECT_NEAR(milp.objective, s - 2 * a, 1e-9);
  const PolishResult p = polish_euclidean(inst, milp);
  ASSERT_EQ(p.status, PolishStatus::kPolished) << p.ipopt_status << " " << p.message;
  EXPECT_NEAR(p.objective, std::sqrt(s * s - 4 * a * a) - 2 * a, 1e-7);
  EXPECT_NEAR(std::hypot(p.targets[1].x - p.targets[0].x, p.targets[1].y - p.targets[0].y), s,
              1e-7);
  // Inscribed square (K = 4): apothem s / sqrt(2), so the bound is s / sqrt(2) - 2a.
  EXPECT_NEAR(p.lower_bound, s / std::sqrt(2.0) - 2 * a, 1e-8);
  EXPECT_LE(p.lower_bound, p.objective);
}

// With K = 64 the inscribed polygon is nearly the disk: the bracket closes to within the
// polygon's error, and the polished answer is the same closed form.
TEST(EuclideanPolish, FineInscribedPolygonNearlyClosesTheBracket) {
  const double a = 0.2, s = 1.0;
  const Instance inst = two_robots_on_a_diagonal(a, s);
  PolishSettings ps;
  ps.milp.spacing_facets = 64;
  const FormationResult milp = closest_balanced_formation(inst, ps.milp);
  ASSERT_EQ(milp.status, SolveStatus::kOptimal);
  const PolishResult p = polish_euclidean(inst, milp, ps);
  ASSERT_EQ(p.status, PolishStatus::kPolished) << p.ipopt_status << " " << p.message;
  const double exact = std::sqrt(s * s - 4 * a * a) - 2 * a;
  EXPECT_NEAR(p.objective, exact, 1e-7);
  EXPECT_LE(p.lower_bound, exact + 1e-12);
  EXPECT_GT(p.lower_bound, exact - 0.01);
  EXPECT_LE(p.objective, milp.objective + 1e-9);
}

TEST(EuclideanPolish, ZeroSpacingKeepsTheMilpOptimum) {
  Instance inst = two_robots_on_a_diagonal(0.2, 0.0);
  inst.com = {2.5, 2.0};
  const FormationResult milp = closest_balanced_formation(inst);
  ASSERT_EQ(milp.status, SolveStatus::kOptimal);
  const PolishResult p = polish_euclidean(inst, milp);
  ASSERT_EQ(p.status, PolishStatus::kPolished) << p.ipopt_status << " " << p.message;
  // Without spacing the problem is the LP itself: both bounds equal the MILP optimum (1.0).
  EXPECT_NEAR(milp.objective, 1.0, 1e-12);
  EXPECT_NEAR(p.objective, 1.0, 1e-7);
  EXPECT_NEAR(p.lower_bound, 1.0, 1e-9);
}

TEST(EuclideanPolish, NoTargetsIsReportedNotPolished) {
  const Instance inst = two_robots_on_a_diagonal(0.2, 1.0);
  PolishSettings ps;
  ps.compute_lower_bound = false;
  const PolishResult p = polish_euclidean(inst, FormationResult{}, ps);
  EXPECT_EQ(p.status, PolishStatus::kNoMilpTargets);
  EXPECT_TRUE(std::isnan(p.objective));
  EXPECT_EQ(polish_status_name(p.status), "no_milp_targets");
}

// The checker itself must reject: a diagonal pair closer than s, a target outside, a shifted
// centroid.
TEST(EuclideanPolish, CheckerRejectsCloseDiagonalPairsAndOutsideTargets) {
  const Instance inst = two_robots_on_a_diagonal(0.2, 1.0);
  EXPECT_EQ(euclidean_feasibility_problem(inst, {{1.5, 1.5}, {2.5, 2.5}}), "");
  EXPECT_NE(euclidean_feasibility_problem(inst, {{1.7, 1.7}, {2.3, 2.3}}), "");
  EXPECT_NE(euclidean_feasibility_problem(inst, {{-0.1, 2}, {4.1, 2}}), "");
  EXPECT_NE(euclidean_feasibility_problem(inst, {{1.5, 1.5}, {2.5, 2.6}}), "");  // centroid
}

struct Case {
  InstanceShape shape;
  int n;
  std::uint64_t seed;
  int facets;
  double spacing_scale;
};

class SeededPolish : public ::testing::TestWithParam<Case> {};

TEST_P(SeededPolish, VerifiesAndIsBracketed) {
  const Case c = GetParam();
  Instance inst = benchmark_instance(c.shape, c.n, c.seed);
  // The default spacing 2 r_a(N) rarely binds on these footprints; scaled up, it does.
  inst.spacing *= c.spacing_scale;
  PolishSettings ps;
  ps.milp.spacing_facets = c.facets;
  const FormationResult milp = closest_balanced_formation(inst, ps.milp);
  ASSERT_EQ(milp.status, SolveStatus::kOptimal);
  const PolishResult p = polish_euclidean(inst, milp, ps);
  ASSERT_EQ(p.status, PolishStatus::kPolished) << p.ipopt_status << " " << p.message;
  // Independent re-check here (the result's own verdict is not trusted): in F, centroid, and
  // every pair's true distance.
  ASSERT_EQ(p.targets.size(), inst.robots.size());
  Vec2 mean;
  double cost = 0;
  for (size_t i = 0; i < p.targets.size(); ++i) {
    EXPECT_LE(inst.footprint.distance(p.targets[i]), 1e-9);
    mean += p.targets[i] / static_cast<double>(p.targets.size());
    cost +=
        std::fabs(p.targets[i].x - inst.robots[i].x) + std::fabs(p.targets[i].y - inst.robots[i].y);
    for (size_t j = 0; j < i; ++j)
      EXPECT_GE(std::hypot(p.targets[i].x - p.targets[j].x, p.targets[i].y - p.targets[j].y),
                inst.spacing - 1e-9);
  }
  EXPECT_NEAR(mean.x, inst.com.x, 1e-9);
  EXPECT_NEAR(mean.y, inst.com.y, 1e-9);
  EXPECT_NEAR(cost, p.objective, 1e-12);
  EXPECT_LE(p.lower_bound, p.objective + 1e-9);
  EXPECT_LE(p.objective, milp.objective + 1e-9);
  EXPECT_NEAR(p.start_objective, milp.objective, 1e-9);
}

std::vector<Case> seeded_cases() {
  std::vector<Case> out;
  for (InstanceShape shape : {InstanceShape::kRectangles, InstanceShape::kStar})
    for (int n : {3, 5})
      for (std::uint64_t seed = 1; seed <= 5; ++seed)
        out.push_back({shape, n, seed, seed == 5 ? 8 : 4, seed <= 2 ? 1.0 : 1.5});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Seeded, SeededPolish, ::testing::ValuesIn(seeded_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           const Case& c = info.param;
                           return std::string(c.shape == InstanceShape::kStar ? "star" : "rect") +
                                  "_n" + std::to_string(c.n) + "_seed" + std::to_string(c.seed) +
                                  "_k" + std::to_string(c.facets) + "_x" +
                                  std::to_string(static_cast<int>(10 * c.spacing_scale));
                         });

}  // namespace
}  // namespace formbench::milp
