// The search's parts one at a time (issue 13): each of the optimal-face search, reduced-cost
// tightening and root hull cuts may change how the proof goes, never its answer. Every
// setting is compared on seeded instances with the parts off (answers checked against CBC by
// formation_cbc_test), each answer certified and passing the independent checkers; the exact
// hull is checked vertex by vertex in rationals; debug-solution mode must never see the known
// optimum cut off by a tightening; the time limit covers the whole call.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <numeric>

#include "formbench/lib/instance.h"
#include "formbench/lib/random.h"
#include "formbench/lib/scene.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "milp/src/lattice.h"
#include "milp/src/model.h"
#include "tests/milp/feasibility_checker_test_helper.h"

namespace formbench::milp {
namespace {

Settings parts(bool face, bool rc, bool hull) {
  Settings s = default_settings();
  s.face_search_nodes = face ? 1000 : 0;
  s.reduced_cost_tightening = rc ? 1 : 0;
  s.hull_cuts = hull ? 1 : 0;
  return s;
}

void expect_certified(const Instance& inst, const FormationResult& r) {
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(testing::feasibility_problem(inst, r.targets), "");
  EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
  EXPECT_LE(r.safe_bound, r.objective + 1e-12);
}

// E1-E5 scenes place the robots far outside the footprint (where hull cuts matter).
Instance e_scene(Env env, int n, std::uint64_t seed) {
  return scene_instance(generate_scene(env, n, seed));
}

TEST(SearchParts, EveryPartAloneGivesTheSameCertifiedOptimum) {
  struct Case {
    InstanceShape shape;
    int n;
    std::uint64_t seed;
  };
  std::vector<Instance> insts;
  for (const Case& c : std::vector<Case>{{InstanceShape::kRectangles, 10, 1},
                                         {InstanceShape::kRectangles, 20, 2},
                                         {InstanceShape::kRectangles, 20, 7},
                                         {InstanceShape::kStar, 5, 19},
                                         {InstanceShape::kStar, 10, 14},
                                         {InstanceShape::kStar, 15, 3}})
    insts.push_back(benchmark_instance(c.shape, c.n, c.seed));
  insts.push_back(e_scene(Env::kE1, 5, 3));
  insts.push_back(e_scene(Env::kE5, 5, 2));
  for (size_t k = 0; k < insts.size(); ++k) {
    SCOPED_TRACE("instance " + std::to_string(k));
    const FormationResult none = closest_balanced_formation(insts[k], parts(false, false, false));
    expect_certified(insts[k], none);
    for (int mask = 1; mask < 8; ++mask) {
      SCOPED_TRACE("parts mask " + std::to_string(mask));
      const FormationResult r =
          closest_balanced_formation(insts[k], parts(mask & 1, mask & 2, mask & 4));
      expect_certified(insts[k], r);
      EXPECT_NEAR(r.objective, none.objective, 1e-7);
    }
  }
}

// Strong branching (region and spacing candidates, estimated-subtree score, children solved
// from the parent's factored basis) changes the tree, never the certified optimum; with a
// known optimum loaded, no node containing it is cut off.
TEST(SearchParts, StrongBranchingGivesTheSameCertifiedOptimum) {
  for (int e = 1; e <= 5; ++e) {
    SCOPED_TRACE("E" + std::to_string(e));
    const Instance inst = e_scene(static_cast<Env>(e), 7, static_cast<unsigned>(e));
    Settings plain = default_settings();
    plain.strong_branching_candidates = 1;
    const FormationResult ref = closest_balanced_formation(inst, plain);
    expect_certified(inst, ref);
    for (double k : {4.0, 8.0}) {
      Settings s = default_settings();
      s.strong_branching_candidates = k;
      s.debug_solution = ref.targets;
      const FormationResult r = closest_balanced_formation(inst, s);
      expect_certified(inst, r);
      EXPECT_NEAR(r.objective, ref.objective, 1e-7);
      EXPECT_EQ(r.debug_violations, 0) << r.debug_message;
    }
  }
}

TEST(SearchParts, FaceSearchClosesRootCostInstancesAtOnce) {
  // rect N = 50 (seed 2): the optimum is the root bound; the face search finds it, so the tree
  // is the root alone plus the search's own LP solves, far below the plain tree's count.
  const Instance inst = benchmark_instance(InstanceShape::kRectangles, 50, 2);
  const FormationResult with = closest_balanced_formation(inst, parts(true, true, true));
  const FormationResult without = closest_balanced_formation(inst, parts(false, true, true));
  expect_certified(inst, with);
  expect_certified(inst, without);
  EXPECT_NEAR(with.objective, without.objective, 1e-7);
  EXPECT_LT(with.nodes, without.nodes);
}

TEST(SearchParts, ExactHullHasEveryVertexInside) {
  auto orient = [](Vec2 o, Vec2 p, Vec2 q) {
    return mpq_class((mpq_class(p.x) - mpq_class(o.x)) * (mpq_class(q.y) - mpq_class(o.y)) -
                     (mpq_class(p.y) - mpq_class(o.y)) * (mpq_class(q.x) - mpq_class(o.x)));
  };
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    for (Env env : {Env::kE1, Env::kE5, Env::kTable4}) {
      SCOPED_TRACE("seed " + std::to_string(seed));
      const Scene sc = generate_scene(env, 10, seed);
      const Ring outer = sc.footprint.outer();
      const Ring hull = detail::exact_convex_hull(outer);
      ASSERT_GE(hull.size(), 3u);
      const size_t k = hull.size();
      for (size_t e = 0; e < k; ++e) {
        const Vec2 a = hull[e], b = hull[(e + 1) % k], c = hull[(e + 2) % k];
        EXPECT_GT(orient(a, b, c), 0) << "hull not strictly convex at edge " << e;
        for (const Vec2& v : outer) EXPECT_GE(orient(a, b, v), 0) << "vertex outside";
      }
      // Every hull vertex is a vertex of F.
      for (const Vec2& h : hull)
        EXPECT_TRUE(std::any_of(outer.begin(), outer.end(),
                                [&](Vec2 v) { return v.x == h.x && v.y == h.y; }));
    }
}

TEST(SearchParts, DebugSolutionIsNeverCutOffByTightening) {
  for (std::uint64_t seed : {2u, 3u, 19u}) {
    const Instance inst = benchmark_instance(InstanceShape::kStar, 5 + 5 * (seed % 2), seed);
    const FormationResult ref = closest_balanced_formation(inst, parts(false, false, false));
    ASSERT_EQ(ref.status, SolveStatus::kOptimal);
    Settings s = parts(false, true, true);
    s.debug_solution = ref.targets;
    const FormationResult r = closest_balanced_formation(inst, s);
    expect_certified(inst, r);
    EXPECT_EQ(r.debug_violations, 0) << r.debug_message;
    EXPECT_NEAR(r.objective, ref.objective, 1e-7);
  }
}

TEST(SearchParts, TimeLimitCoversTheWholeCall) {
  // rect N = 100, seed 1 does not close within a fraction of a second; the reported time is the
  // call's wall time and stays near the limit (certification and model building included).
  const Instance inst = benchmark_instance(InstanceShape::kRectangles, 100, 1);
  Settings s = default_settings();
  s.time_limit_s = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  const FormationResult r = closest_balanced_formation(inst, s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.status == SolveStatus::kOptimal) GTEST_SKIP() << "closed within the limit";
  EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
  EXPECT_FALSE(r.certified);
  EXPECT_LE(r.time_s, wall + 1e-6);
  EXPECT_GE(r.time_s, 0.9 * wall);
  EXPECT_LT(wall, s.time_limit_s + 1.0);
}

TEST(SearchParts, SwitchesAreValidated) {
  Settings s = default_settings();
  s.hull_cuts = 0.5;
  EXPECT_FALSE(
      closest_balanced_formation(benchmark_instance(InstanceShape::kStar, 3, 1), s).call_ok);
  s = default_settings();
  s.face_search_nodes = -1;
  EXPECT_FALSE(
      closest_balanced_formation(benchmark_instance(InstanceShape::kStar, 3, 1), s).call_ok);
}

}  // namespace
}  // namespace formbench::milp

namespace formbench::milp {
namespace {

// The packing bound (packing.h) never calls a feasible instance infeasible: on small squares
// with the CoM near a corner (the strip bound decides about half of them), the search without
// it never finds a formation where the bound says none exists, and proves most of them
// infeasible itself; with it, every such instance is infeasible, certified, at once.
TEST(SearchParts, PackingBoundNeverContradictsTheSearch) {
  int fired = 0, agreed = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    Rng rng = Rng::stream(seed, 0x7061636b);  // "pack"
    const int n = 5 + static_cast<int>(seed % 2);
    Instance inst;
    inst.footprint = Footprint::from_rectangles({{0, 0, 0.375, 0.375}});
    inst.spacing = 0.125;  // strips of 4 robots each, exact in binary
    inst.com = {rng.uniform(0.015, 0.06), rng.uniform(0.1, 0.3)};
    for (int i = 0; i < n; ++i)
      inst.robots.push_back({rng.uniform(0, 0.375), rng.uniform(0, 0.375)});
    Settings on = default_settings(), off = default_settings();
    on.time_limit_s = off.time_limit_s = 5;
    off.packing_bound = 0;
    const FormationResult r_on = closest_balanced_formation(inst, on);
    const FormationResult r_off = closest_balanced_formation(inst, off);
    ASSERT_TRUE(r_on.call_ok && r_off.call_ok);
    if (r_on.status == SolveStatus::kInfeasible && r_on.nodes == 1) {
      ++fired;
      EXPECT_TRUE(r_on.certified);
      EXPECT_NE(r_off.status, SolveStatus::kOptimal) << "seed " << seed;
      if (r_off.status == SolveStatus::kInfeasible) ++agreed;
    } else if (r_off.status == SolveStatus::kOptimal && r_on.status == SolveStatus::kOptimal) {
      EXPECT_NEAR(r_on.objective, r_off.objective, 1e-9);
    }
  }
  EXPECT_GE(fired, 4);
  EXPECT_GE(agreed, 2);
  // rect N = 200, seed 1: the union cannot hold 200 robots with the CoM that far left.
  const FormationResult r =
      closest_balanced_formation(benchmark_instance(InstanceShape::kRectangles, 200, 1));
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.certified);
}

// The assignment of the lattice start is optimal: brute force over all injections.
TEST(SearchParts, LatticeAssignmentIsOptimal) {
  Rng rng = Rng::stream(5, 0x61737367);  // "assg"
  for (int trial = 0; trial < 50; ++trial) {
    const int rows = 1 + static_cast<int>(trial % 4), cols = rows + static_cast<int>(trial % 3);
    std::vector<double> cost(rows * cols);
    for (double& c : cost) c = rng.uniform(-1, 1);
    const std::vector<int> col = detail::min_cost_assignment(cost, rows, cols);
    double got = 0;
    std::vector<char> used(cols, 0);
    for (int i = 0; i < rows; ++i) {
      ASSERT_GE(col[i], 0);
      ASSERT_FALSE(used[col[i]]);
      used[col[i]] = 1;
      got += cost[i * cols + col[i]];
    }
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    double best = HUGE_VAL;
    do {
      double v = 0;
      for (int i = 0; i < rows; ++i) v += cost[i * cols + perm[i]];
      best = std::min(best, v);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(got, best, 1e-12);
  }
}

// With the face search off the lattice start gives the first incumbent and the guided dive
// improves every new one; the certified optimum is the same as with both off. On rect N = 200 seed
// 2 (the dive alone finds nothing in 10 s) it gives a formation that passes the exact and the
// independent checks.
TEST(SearchParts, LatticeStartKeepsTheOptimumAndFindsCrowdedFormations) {
  std::vector<Instance> insts = {benchmark_instance(InstanceShape::kRectangles, 20, 2),
                                 benchmark_instance(InstanceShape::kRectangles, 20, 7),
                                 benchmark_instance(InstanceShape::kStar, 10, 14),
                                 e_scene(Env::kE1, 5, 3), e_scene(Env::kE5, 6, 2)};
  for (size_t k = 0; k < insts.size(); ++k) {
    SCOPED_TRACE("instance " + std::to_string(k));
    Settings on = parts(false, true, true), off = on;
    on.guided_dive = 1;
    off.lattice_start = 0;
    off.guided_dive = 0;
    const FormationResult a = closest_balanced_formation(insts[k], on);
    const FormationResult b = closest_balanced_formation(insts[k], off);
    expect_certified(insts[k], a);
    expect_certified(insts[k], b);
    EXPECT_NEAR(a.objective, b.objective, 1e-7);
  }
  const Instance big = benchmark_instance(InstanceShape::kRectangles, 200, 2);
  Settings s = default_settings();
  s.node_limit = 1;
  s.time_limit_s = 600;  // a few seconds on an idle host; the limit only guards a hang
  const FormationResult r = closest_balanced_formation(big, s);
  ASSERT_EQ(r.status, SolveStatus::kNodeLimit);
  ASSERT_TRUE(std::isfinite(r.objective));
  EXPECT_TRUE(r.exact_feasible);
  EXPECT_EQ(testing::feasibility_problem(big, r.targets), "");
  EXPECT_EQ(exact_feasibility_violation(big, r.exact_targets), "");
}

}  // namespace
}  // namespace formbench::milp
