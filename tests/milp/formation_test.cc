// closest_balanced_formation on degenerate and infeasible cases (checked against closed forms,
// CBC, or the independent checker), the debug-solution mode, limits and settings validation.
#include <gtest/gtest.h>

#include "formbench/milp/cbc.h"
#include "formbench/milp/export.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "tests/milp/feasibility_checker_test_helper.h"

namespace formbench::milp {
namespace {

Instance rect_instance(std::vector<Rect> rects, Vec2 com, std::vector<Vec2> robots, double s) {
  Instance inst;
  inst.footprint = Footprint::from_rectangles(rects);
  inst.com = com;
  inst.robots = std::move(robots);
  inst.spacing = s;
  return inst;
}

void expect_optimal_like_cbc(const Instance& inst) {
  const FormationResult r = closest_balanced_formation(inst);
  const CbcResult c = solve_with_cbc(inst, 60);
  ASSERT_TRUE(c.ran) << c.message;
  ASSERT_EQ(c.status, "optimal");
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.objective, c.objective, 1e-6);
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(testing::feasibility_problem(inst, r.targets), "");
  EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
  EXPECT_NEAR(testing::s_load_of(inst, r.targets), 2.0, 1e-6);
}

TEST(Formation, SingleRobotGoesToTheCom) {
  const Instance inst = rect_instance({{0, 0, 1, 1}}, {0.3, 0.6}, {{0.9, 0.1}}, 0.1);
  const FormationResult r = closest_balanced_formation(inst);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_DOUBLE_EQ(r.targets[0].x, 0.3);
  EXPECT_DOUBLE_EQ(r.targets[0].y, 0.6);
  EXPECT_NEAR(r.objective, 0.6 + 0.5, 1e-12);
  EXPECT_TRUE(r.certified);
}

TEST(Formation, RobotsAlreadyBalancedStayPut) {
  const std::vector<Vec2> robots = {{0.1, 0.1}, {0.5, 0.2}, {0.3, 0.7}, {0.9, 0.8}};
  Vec2 c;
  for (Vec2 p : robots) c += p / 4.0;
  const Instance inst = rect_instance({{0, 0, 1, 1}}, c, robots, 0.1);
  const FormationResult r = closest_balanced_formation(inst);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.objective, 0.0, 1e-12);
  EXPECT_EQ(r.nodes, 1);
  for (size_t i = 0; i < robots.size(); ++i) {
    EXPECT_NEAR(r.targets[i].x, robots[i].x, 1e-12);
    EXPECT_NEAR(r.targets[i].y, robots[i].y, 1e-12);
  }
  EXPECT_TRUE(r.certified);
}

TEST(Formation, ComOnTheBoundary) {
  // CoM on the left edge: every target must have X = 0.
  expect_optimal_like_cbc(
      rect_instance({{0, 0, 1, 1}}, {0, 0.5}, {{0.5, 0.5}, {0.2, 0.9}, {0.7, 0.1}}, 0.1));
  // CoM at a reflex corner of an L.
  expect_optimal_like_cbc(rect_instance({{0, 0, 1, 0.4}, {0, 0, 0.4, 1}}, {0.4, 0.4},
                                        {{0.9, 0.3}, {0.1, 0.9}, {0.2, 0.2}, {0.3, 0.1}}, 0.1));
}

TEST(Formation, AllRobotsAtOnePoint) {
  expect_optimal_like_cbc(rect_instance({{0, 0, 1, 0.5}, {0.3, 0, 0.6, 1}}, {0.45, 0.4},
                                        std::vector<Vec2>(5, Vec2{0.45, 0.4}), 0.1));
}

TEST(Formation, SpacingLargerThanTheFootprintIsInfeasible) {
  const Instance inst =
      rect_instance({{0, 0, 0.4, 0.4}}, {0.2, 0.2}, {{0.1, 0.1}, {0.3, 0.3}}, 0.5);
  const FormationResult r = closest_balanced_formation(inst);
  EXPECT_TRUE(r.call_ok);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.certified);
  EXPECT_TRUE(r.targets.empty());
  const CbcResult c = solve_with_cbc(inst, 60);
  EXPECT_EQ(c.status, "infeasible");
}

TEST(Formation, TooManyRobotsForTheAreaIsInfeasible) {
  // A 0.1 x 0.1 square holds at most its 4 corners at L-infinity spacing 0.1.
  const Instance inst = rect_instance({{0, 0, 0.1, 0.1}}, {0.05, 0.05},
                                      {{0, 0}, {0.1, 0}, {0, 0.1}, {0.1, 0.1}, {0.05, 0.05}}, 0.1);
  const FormationResult r = closest_balanced_formation(inst);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.certified);
  // Four robots fit exactly at the corners.
  Instance four = inst;
  four.robots.pop_back();
  const FormationResult r4 = closest_balanced_formation(four);
  ASSERT_EQ(r4.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r4.objective, 0.0, 1e-12);
  EXPECT_TRUE(r4.certified);
}

TEST(Formation, ComThatNoFormationCanBalanceIsInfeasible) {
  // The CoM lies outside the L's convex hull: no centroid of points of the L reaches it.
  const Instance inst = rect_instance({{0, 0, 1, 0.2}, {0, 0, 0.2, 1}}, {0.8, 0.8},
                                      {{0.1, 0.1}, {0.5, 0.1}, {0.1, 0.5}}, 0.05);
  const FormationResult r = closest_balanced_formation(inst);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.certified);
}

TEST(Formation, DebugSolutionIsNeverCutOff) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Instance inst = benchmark_instance(InstanceShape::kRectangles, 10, seed);
    const FormationResult first = closest_balanced_formation(inst);
    ASSERT_EQ(first.status, SolveStatus::kOptimal);
    Settings s;
    s.debug_solution = first.targets;
    const FormationResult again = closest_balanced_formation(inst, s);
    EXPECT_EQ(again.debug_violations, 0) << again.debug_message;
    EXPECT_NEAR(again.objective, first.objective, 1e-12);
  }
}

TEST(Formation, DebugSolutionModeDetectsAPruneThatCutsOffTheOptimum) {
  // A relative gap of 1 prunes every node once an incumbent exists; on an instance whose first
  // incumbent is not optimal that cuts off the known optimum, and the mode must say so.
  int detected = 0, suboptimal = 0;
  for (std::uint64_t seed = 1; seed <= 40 && suboptimal < 3; ++seed) {
    const Instance inst = benchmark_instance(InstanceShape::kStar, 5, seed);
    const FormationResult best = closest_balanced_formation(inst);
    ASSERT_EQ(best.status, SolveStatus::kOptimal);
    Settings s;
    s.relative_gap = 1.0;
    s.debug_solution = best.targets;
    const FormationResult loose = closest_balanced_formation(inst, s);
    if (loose.objective > best.objective + 1e-6) {
      ++suboptimal;
      if (loose.debug_violations > 0) ++detected;
      EXPECT_FALSE(loose.certified && loose.objective - loose.safe_bound <= 1e-8);
    }
  }
  ASSERT_GT(suboptimal, 0) << "no instance had a suboptimal first incumbent";
  EXPECT_EQ(detected, suboptimal);
}

TEST(Formation, NodeAndTimeLimitsReportIncumbentBoundAndGap) {
  const Instance inst = benchmark_instance(InstanceShape::kStar, 10, 3);
  Settings s;
  s.node_limit = 3;
  const FormationResult r = closest_balanced_formation(inst, s);
  EXPECT_TRUE(r.status == SolveStatus::kNodeLimit || r.status == SolveStatus::kOptimal);
  if (r.status == SolveStatus::kNodeLimit) {
    EXPECT_FALSE(r.certified);
    EXPECT_LE(r.bound, r.objective);
  }
  Settings t;
  t.time_limit_s = 0;
  const FormationResult rt = closest_balanced_formation(inst, t);
  EXPECT_EQ(rt.status, SolveStatus::kTimeLimit);
  EXPECT_FALSE(rt.certified);
  EXPECT_TRUE(std::isfinite(rt.bound));
}

TEST(Formation, InvalidSettingsAreACallErrorNotAStatus) {
  const Instance inst = rect_instance({{0, 0, 1, 1}}, {0.5, 0.5}, {{0.1, 0.1}}, 0.1);
  Settings s;
  s.time_limit_s = -1;
  const FormationResult r = closest_balanced_formation(inst, s);
  EXPECT_FALSE(r.call_ok);
  EXPECT_NE(r.call_error.find("time-limit"), std::string::npos);
}

TEST(Formation, ExactCheckerRejectsPerturbedTargets) {
  const Instance inst = benchmark_instance(InstanceShape::kRectangles, 5, 9);
  const FormationResult r = closest_balanced_formation(inst);
  ASSERT_TRUE(r.exact_feasible);
  EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
  auto moved = r.exact_targets;
  moved[0].first = moved[0].first + "+1";  // not a number
  EXPECT_NE(exact_feasibility_violation(inst, moved), "");
  moved = r.exact_targets;
  std::swap(moved[0], moved[1]);  // same centroid, same points: still feasible
  EXPECT_EQ(exact_feasibility_violation(inst, moved), "");
  moved[0] = moved[1];  // a duplicate point breaks spacing and the centroid
  EXPECT_NE(exact_feasibility_violation(inst, moved), "");
}

TEST(Formation, DeterministicForAnInstance) {
  const Instance inst = benchmark_instance(InstanceShape::kStar, 10, 5);
  const FormationResult a = closest_balanced_formation(inst), b = closest_balanced_formation(inst);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.exact_targets, b.exact_targets);
}

TEST(Export, BothFormatsAreWrittenAndCbcAgreesOnTheMps) {
  const Instance inst = benchmark_instance(InstanceShape::kStar, 4, 2);
  const std::string lp = milp_as_lp(inst), mps = milp_as_mps(inst);
  EXPECT_NE(lp.find("Binaries"), std::string::npos);
  EXPECT_NE(mps.find("'INTORG'"), std::string::npos);
  const FormationResult r = closest_balanced_formation(inst);
  const CbcResult c = solve_with_cbc(inst, 60);
  ASSERT_EQ(c.status, "optimal");
  EXPECT_NEAR(c.objective, r.objective, 1e-6);
}

}  // namespace
}  // namespace formbench::milp

namespace formbench::milp {
namespace {

TEST(KFacetSpacing, AgreesWithCbcIsEuclideanSafeAndRelaxesLInfinity) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Instance inst = benchmark_instance(InstanceShape::kRectangles, 5, seed);
    inst.spacing = 0.12;  // large enough to bind
    Settings s8;
    s8.spacing_facets = 8;
    const FormationResult r8 = closest_balanced_formation(inst, s8);
    const FormationResult r4 = closest_balanced_formation(inst);
    if (r4.status == SolveStatus::kInfeasible) continue;
    ASSERT_EQ(r8.status, SolveStatus::kOptimal);
    ASSERT_EQ(r4.status, SolveStatus::kOptimal);
    EXPECT_TRUE(r8.certified);
    const CbcResult c = solve_with_cbc(inst, 60, "-preprocess off", 8);
    ASSERT_EQ(c.status, "optimal");
    EXPECT_NEAR(r8.objective, c.objective, 1e-6);
    EXPECT_EQ(exact_feasibility_violation(inst, r8.exact_targets, 8), "");
    // Euclidean-safe: every pair at least s apart (up to the rounding of the normals).
    for (size_t i = 0; i < r8.targets.size(); ++i)
      for (size_t j = i + 1; j < r8.targets.size(); ++j)
        EXPECT_GE(distance(r8.targets[i], r8.targets[j]), inst.spacing * (1 - 1e-12));
    // The octagon lies inside the L-infinity square: K = 8 excludes less, never costs more.
    EXPECT_LE(r8.objective, r4.objective + 1e-9);
  }
}

TEST(KFacetSpacing, DiagonalPairClosedForm) {
  // Two robots 0.07 apart along the diagonal, spacing 0.1, CoM at their midpoint. L-infinity
  // needs one coordinate 0.03 further apart (cost 0.03). With K = 8 the diagonal facet needs
  // n . d >= 0.1 with n = (1,1)/sqrt 2: each unit of L1 motion adds 1/sqrt 2, so the cost is
  // sqrt 2 * (0.1 - 0.07 sqrt 2) = 0.1 sqrt 2 - 0.14.
  const Instance inst =
      rect_instance({{0, 0, 1, 1}}, {0.535, 0.535}, {{0.5, 0.5}, {0.57, 0.57}}, 0.1);
  const FormationResult r4 = closest_balanced_formation(inst);
  Settings s8;
  s8.spacing_facets = 8;
  const FormationResult r8 = closest_balanced_formation(inst, s8);
  ASSERT_EQ(r4.status, SolveStatus::kOptimal);
  ASSERT_EQ(r8.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r4.objective, 0.03, 1e-9);
  EXPECT_NEAR(r8.objective, 0.1 * std::sqrt(2.0) - 0.14, 1e-9);
  EXPECT_TRUE(r8.certified);
  EXPECT_GE(distance(r8.targets[0], r8.targets[1]), 0.1 * (1 - 1e-12));
}

TEST(KFacetSpacing, NonIntegerFacetCountIsRejected) {
  Instance inst = benchmark_instance(InstanceShape::kRectangles, 3, 1);
  Settings s;
  s.spacing_facets = 6.5;
  EXPECT_FALSE(closest_balanced_formation(inst, s).call_ok);
}

}  // namespace
}  // namespace formbench::milp
