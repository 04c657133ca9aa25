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
#include <initializer_list>
#include <numeric>
#include <tuple>

#include "formbench/lib/instance.h"
#include "formbench/lib/random.h"
#include "formbench/lib/scene.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "milp/src/branching.h"
#include "milp/src/cluster_cuts.h"
#include "milp/src/lattice.h"
#include "milp/src/model.h"
#include "milp/src/node_lp.h"
#include "milp/src/symmetry.h"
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

// Solves inst with s and the reference's targets as the debug solution: certified, the
// reference's optimum, no node containing it cut off. Returns the result.
FormationResult expect_same_optimum(const Instance& inst, Settings s, const FormationResult& ref) {
  s.debug_solution = ref.targets;
  const FormationResult r = closest_balanced_formation(inst, s);
  expect_certified(inst, r);
  EXPECT_NEAR(r.objective, ref.objective, 1e-7);
  EXPECT_EQ(r.debug_violations, 0) << r.debug_message;
  return r;
}

// ref solved with the setting at `base`, then expect_same_optimum for each of `values`; returns
// how many of those trees differ from ref's in node count.
int expect_same_optimum_for(const Instance& inst, double Settings::*setting, double base,
                            std::initializer_list<double> values) {
  Settings plain = default_settings();
  plain.*setting = base;
  const FormationResult ref = closest_balanced_formation(inst, plain);
  expect_certified(inst, ref);
  int changed = 0;
  for (double k : values) {
    Settings s = default_settings();
    s.*setting = k;
    changed += expect_same_optimum(inst, s, ref).nodes != ref.nodes;
  }
  return changed;
}

// Strong branching (region and spacing candidates, estimated-subtree score, children solved
// from the parent's factored basis) changes the tree, never the certified optimum; with a
// known optimum loaded, no node containing it is cut off.
TEST(SearchParts, StrongBranchingGivesTheSameCertifiedOptimum) {
  for (int e = 1; e <= 5; ++e) {
    SCOPED_TRACE("E" + std::to_string(e));
    const Instance inst = e_scene(static_cast<Env>(e), 7, static_cast<unsigned>(e));
    expect_same_optimum_for(inst, &Settings::strong_branching_candidates, 1, {4.0, 8.0});
  }
}

// Reliability branching (pseudocosts of the candidates strong branching has solved) changes
// the tree, never the certified optimum; no node containing a known optimum is cut off. It must
// change some tree (else the pseudocosts were never used).
TEST(SearchParts, ReliabilityBranchingGivesTheSameCertifiedOptimum) {
  int changed = 0;
  for (int e = 1; e <= 5; ++e)
    for (unsigned seed : {2u, 3u}) {
      SCOPED_TRACE("E" + std::to_string(e) + " seed " + std::to_string(seed));
      const Instance inst = e_scene(static_cast<Env>(e), 12, seed);
      changed += expect_same_optimum_for(inst, &Settings::branching_reliability, 0, {1.0, 4.0});
    }
  EXPECT_GE(changed, 3);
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
  for (double bad : {-1.0, 2.5}) {
    s = default_settings();
    s.neighbourhood_lps = bad;
    const FormationResult r =
        closest_balanced_formation(benchmark_instance(InstanceShape::kStar, 3, 1), s);
    EXPECT_FALSE(r.call_ok);
    EXPECT_NE(r.call_error.find("--neighbourhood-lps"), std::string::npos) << r.call_error;
  }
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

double l1_cost(const Instance& inst, const std::vector<Vec2>& q) {
  double c = 0;
  for (size_t i = 0; i < q.size(); ++i)
    c += std::fabs(inst.robots[i].x - q[i].x) + std::fabs(inst.robots[i].y - q[i].y);
  return c;
}

// The neighbourhood search improves the lattice start's formation of a crowded instance (rect
// N = 100 seed 15, the face search off: 14.667 -> 6.553 within the default 3000 LPs; the
// optimum is 6.4622); what it returns passes every check. With the tree cut to the root (node
// limit) the incumbent is what the heuristics found.
TEST(SearchParts, NeighbourhoodSearchImprovesTheFirstFormation) {
  const Instance inst = benchmark_instance(InstanceShape::kRectangles, 100, 15);
  Settings on = default_settings();
  on.face_search_nodes = 0;
  on.node_limit = 1;
  on.time_limit_s = 600;  // a few seconds on an idle host; the limit only guards a hang
  Settings off = on;
  off.neighbourhood_lps = 0;
  const FormationResult a = closest_balanced_formation(inst, on);
  const FormationResult b = closest_balanced_formation(inst, off);
  for (const FormationResult* r : {&a, &b}) {
    ASSERT_TRUE(std::isfinite(r->objective));
    EXPECT_TRUE(r->exact_feasible);
    EXPECT_EQ(testing::feasibility_problem(inst, r->targets), "");
    EXPECT_EQ(exact_feasibility_violation(inst, r->exact_targets), "");
    EXPECT_NEAR(l1_cost(inst, r->targets), r->objective, 1e-9);
    EXPECT_GE(r->objective, r->bound - 1e-9);
  }
  EXPECT_LT(a.objective, b.objective - 1.0);  // 14.667 from the lattice start alone
}

// It changes which formations the search finds first, never the certified optimum; no node
// containing a known optimum is cut off (rect N = 50 and 60, the face search off so that the
// lattice start gives the first formation and the neighbourhood search runs).
TEST(SearchParts, NeighbourhoodSearchKeepsTheCertifiedOptimum) {
  int changed = 0;
  for (int n : {50, 60})
    for (unsigned seed : {2u, 3u, 4u, 5u}) {
      SCOPED_TRACE("rect N = " + std::to_string(n) + " seed " + std::to_string(seed));
      const Instance inst = benchmark_instance(InstanceShape::kRectangles, n, seed);
      Settings off = default_settings();
      off.face_search_nodes = 0;
      off.neighbourhood_lps = 0;
      const FormationResult ref = closest_balanced_formation(inst, off);
      expect_certified(inst, ref);
      Settings on = off;
      on.neighbourhood_lps = 3000;
      changed += expect_same_optimum(inst, on, ref).nodes != ref.nodes;
    }
  EXPECT_GE(changed, 4);  // else the search hardly ever ran
}

// The chains of the order rows (one per class), as symmetry.h builds them.
std::vector<std::vector<int>> order_classes(const detail::Model& m) {
  std::vector<std::vector<int>> out;
  for (const detail::OrderRow& o : m.order_rows) {
    if (out.empty() || out.back().back() != o.lo) out.push_back({o.lo});
    out.back().push_back(o.hi);
  }
  return out;
}

// The order rows' lemma (symmetry.h), checked by brute force: within every class the robots
// start on one side outside F's box, no robot is in two classes, and on random targets in the
// box the canonical order holds the rows, keeps the set of targets, and costs exactly the least
// over all permutations within the classes.
// The pairs closer than the spacing come from a sweep along x (close_pairs, under find_violation
// and violated_pairs; with a negative tol, the pairs closer than s - tol); they must be every pair
// a test of all N (N - 1) / 2 finds, with the same
// violations, in the order (i, j), decided pairs left out: spacing polygons of 3 to 16 facets,
// points on shared x coordinates and at the polygon's reach, and normals that leave it unbounded.
// Every pair i < j not in dec whose spacing is violated by more than tol, by testing them all.
std::vector<detail::PairViolation> all_violated_pairs(const detail::Model& m,
                                                      const std::vector<detail::Decision>& dec,
                                                      const std::vector<Vec2>& q,
                                                      double tol = 1e-9) {
  std::vector<detail::PairViolation> out;
  for (int i = 0; i < m.n; ++i)
    for (int j = i + 1; j < m.n; ++j) {
      bool decided = false;
      for (const detail::Decision& d : dec) decided = decided || (d.i == i && d.j == j);
      double apart = -HUGE_VAL;
      for (const Vec2& n : m.facets) apart = std::max(apart, dot(n, q[i] - q[j]));
      if (!decided && m.spacing - apart > tol) out.push_back({m.spacing - apart, i, j});
    }
  return out;
}

void expect_same_pairs(const std::vector<detail::PairViolation>& got,
                       const std::vector<detail::PairViolation>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t p = 0; p < got.size(); ++p) {
    EXPECT_EQ(got[p].i, want[p].i);
    EXPECT_EQ(got[p].j, want[p].j);
    EXPECT_EQ(got[p].amount, want[p].amount);
  }
}

TEST(SearchParts, ClosePairsAreEveryViolatedPair) {
  Rng rng(41);
  int found = 0;
  for (int k : {3, 4, 5, 8, 16, 2}) {
    for (int t = 0; t < 22; ++t) {
      SCOPED_TRACE("facets " + std::to_string(k) + " trial " + std::to_string(t));
      detail::Model m;
      m.n = 60;
      m.spacing = 0.1;
      m.facets = k == 2 ? std::vector<Vec2>{{1, 0}, {0, 1}} : detail::spacing_normals(k);
      std::vector<Vec2> q(m.n);
      for (int i = 0; i < m.n; ++i) {
        q[i] = {rng.uniform(0, 0.6), rng.uniform(0, 0.6)};
        if (i % 7 == 1) q[i].x = q[i - 1].x;  // shared x
        if (i % 11 == 2) q[i] = q[i - 1] + Vec2{m.spacing / std::cos(M_PI / std::max(k, 3)), 0};
        if (i % 13 == 3) q[i] = q[i - 1] + Vec2{m.spacing - 2e-9, 1e-3};  // just violated
      }
      // Trials 20 and 21: a failed LP's point, NaN or infinite, cannot be sorted by.
      if (t == 20) q[17].x = std::nan("");
      if (t == 21) q[17].x = HUGE_VAL;
      std::vector<detail::Decision> dec;
      for (int d = 0; d < 10; ++d) {
        const int i = static_cast<int>(rng.uniform_int(0, m.n - 2));
        const int j = static_cast<int>(rng.uniform_int(i + 1, m.n - 1));
        dec.push_back({detail::Decision::kSpacing, i, j, 0});
      }
      const std::vector<detail::PairViolation> got = detail::close_pairs(m, dec, q, 1e-9);
      expect_same_pairs(got, all_violated_pairs(m, dec, q));
      found += static_cast<int>(got.size());
      // A negative tol: the pairs up to twice the spacing apart (the neighbourhood search's).
      expect_same_pairs(detail::close_pairs(m, dec, q, -m.spacing),
                        all_violated_pairs(m, dec, q, -m.spacing));
    }
  }
  EXPECT_GT(found, 1000);
}

void expect_same_problem(const LpProblem& a, const LpProblem& b) {
  ASSERT_TRUE(a.sparse.used && b.sparse.used);
  ASSERT_EQ(a.num_rows(), b.num_rows());
  ASSERT_EQ(a.num_cols(), b.num_cols());
  EXPECT_EQ(a.sparse.start, b.sparse.start);
  EXPECT_EQ(a.sparse.index, b.sparse.index);
  EXPECT_EQ(a.sparse.value, b.sparse.value);
  auto same = [](const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
    return u.size() == v.size() && std::equal(u.begin(), u.end(), v.begin());
  };
  EXPECT_TRUE(same(a.cost, b.cost));
  EXPECT_TRUE(same(a.col_lower, b.col_lower));
  EXPECT_TRUE(same(a.col_upper, b.col_upper));
  EXPECT_TRUE(same(a.row_lower, b.row_lower));
  EXPECT_TRUE(same(a.row_upper, b.row_upper));
}

// A child's problem made from its parent's (ChildProblems: the parent's problem's columns
// extended by the child's decisions' rows, the column bounds built again) is to_problem of the
// LP build_lp builds whole, to the bit: along random dives on rectangle unions, stars with
// cavities (outer-piece and hole-edge decisions) and E scenes, every child of every branching,
// with a column bound among the decisions now and then and one or two decisions added.
TEST(SearchParts, ChildProblemsAreTheProblemsBuiltWhole) {
  Rng rng(43);
  int children = 0, empty = 0, kinds_seen[5] = {0, 0, 0, 0, 0};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Instance& inst : {benchmark_instance(InstanceShape::kRectangles, 10, seed),
                                 benchmark_instance(InstanceShape::kStar, 10, seed),
                                 e_scene(static_cast<Env>(1 + seed % 5), 10, seed)}) {
      const detail::Model m = detail::make_model(inst);
      for (int dive = 0; dive < 4; ++dive) {
        std::vector<detail::Decision> dec;
        for (int depth = 0; depth < 25; ++depth) {
          const detail::LpData<double> parent = detail::build_lp<double>(m, dec);
          LpResult lp;
          int rows = 0;
          long it = 0;
          if (detail::solve_node_lp(parent, nullptr, 0, default_lp_settings(), &lp, &rows, &it) !=
              LpStatus::kOptimal)
            break;
          const detail::Branching b =
              detail::find_violation(m, dec, detail::targets_of(m, lp.x), 1e-9);
          if (b.i < 0) break;
          const std::vector<detail::Decision> ch = detail::children_of(m, b);
          const detail::ChildProblems problems(m, parent, dec.size());
          for (const detail::Decision& c : ch) {
            std::vector<detail::Decision> cdec = dec;
            cdec.push_back(c);
            if (rng.uniform() < 0.3)  // a column bound as the reduced-cost tightening adds
              cdec.push_back({detail::Decision::kColumnBound,
                              static_cast<int>(rng.uniform_int(0, 4 * m.n - 1)),
                              static_cast<int>(rng.uniform_int(0, 1)), 0, rng.uniform(0, 0.3)});
            const detail::LpData<double> whole = detail::build_lp<double>(m, cdec);
            LpProblem got;
            double offset = -1;
            const bool made = problems.child(cdec, &got, &offset);
            EXPECT_EQ(made, !whole.empty);
            EXPECT_EQ(got.num_rows(), static_cast<int>(whole.rows.size()));
            if (made) {
              expect_same_problem(got, detail::to_problem(whole));
              EXPECT_EQ(offset, whole.offset);
            }
            ++children;
            empty += whole.empty;
            for (size_t d = dec.size(); d < cdec.size(); ++d) ++kinds_seen[cdec[d].kind];
          }
          dec.push_back(ch[static_cast<size_t>(rng.uniform_int(0, ch.size() - 1))]);
        }
      }
    }
  }
  EXPECT_GT(children, 500);
  EXPECT_GT(empty, 0);
  for (int k = 0; k < 5; ++k) EXPECT_GT(kinds_seen[k], 0) << "decision kind " << k;
}

TEST(SearchParts, SymmetryOrderIsTheCheapestPermutation) {
  Rng rng(5);
  int classes_seen = 0;
  for (int e = 1; e <= 5; ++e)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Instance inst = e_scene(static_cast<Env>(e), 9, seed);
      detail::Model m = detail::make_model(inst);
      m.order_rows = detail::symmetry_orders(m);
      const auto classes = order_classes(m);
      std::vector<int> seen(m.n, 0);
      for (const auto& cls : classes) {
        ++classes_seen;
        for (int i : cls) ++seen[i];
        const Vec2 p0 = m.start[cls[0]];
        const bool left = p0.x <= m.bbox.min.x, right = p0.x >= m.bbox.max.x;
        const bool below = p0.y <= m.bbox.min.y, above = p0.y >= m.bbox.max.y;
        const int same = std::count_if(cls.begin(), cls.end(), [&](int i) {
          const Vec2 p = m.start[i];
          return (left && p.x <= m.bbox.min.x) || (right && p.x >= m.bbox.max.x) ||
                 (below && p.y <= m.bbox.min.y) || (above && p.y >= m.bbox.max.y);
        });
        EXPECT_GT(same, 0);
      }
      for (int v : seen) EXPECT_LE(v, 1);
      for (int t = 0; t < 20; ++t) {
        std::vector<Vec2> q(m.n);
        for (Vec2& v : q)
          v = {rng.uniform(m.bbox.min.x, m.bbox.max.x), rng.uniform(m.bbox.min.y, m.bbox.max.y)};
        std::vector<Vec2> canon = q;
        detail::canonical_order(m, &canon);
        for (const detail::OrderRow& o : m.order_rows) {
          const double lo = o.c == 0 ? canon[o.lo].x : canon[o.lo].y;
          const double hi = o.c == 0 ? canon[o.hi].x : canon[o.hi].y;
          EXPECT_LE(lo, hi);
        }
        auto key = [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
        std::vector<Vec2> a = q, b = canon;
        std::sort(a.begin(), a.end(), key);
        std::sort(b.begin(), b.end(), key);
        for (int i = 0; i < m.n; ++i) EXPECT_TRUE(a[i].x == b[i].x && a[i].y == b[i].y);
        // Brute force: the least cost over all permutations within each class (classes are
        // independent, so class by class).
        std::vector<Vec2> cur = q;
        for (const auto& cls : classes) {
          if (cls.size() > 7) continue;
          std::vector<int> perm(cls.size());
          std::iota(perm.begin(), perm.end(), 0);
          double least = HUGE_VAL;
          std::vector<Vec2> arg = cur;
          do {
            std::vector<Vec2> r = cur;
            for (size_t k = 0; k < cls.size(); ++k) r[cls[k]] = cur[cls[perm[k]]];
            if (l1_cost(inst, r) < least) {
              least = l1_cost(inst, r);
              arg = r;
            }
          } while (std::next_permutation(perm.begin(), perm.end()));
          cur = arg;
        }
        const double best = l1_cost(inst, cur);
        bool small = true;
        for (const auto& cls : classes) small = small && cls.size() <= 7;
        EXPECT_LE(l1_cost(inst, canon), l1_cost(inst, q) + 1e-12);
        if (small) {
          EXPECT_NEAR(l1_cost(inst, canon), best, 1e-12);
        }
      }
    }
  EXPECT_GE(classes_seen, 20);  // scenes start the robots all around F
}

// Symmetry breaking never changes the answer: on E1-E5 scenes, stars and rectangle unions the
// certified optimum with the order rows equals the one without, and debug-solution mode, given
// the optimum found without them (which often breaks the order: then its canonical permutation
// is the one checked), sees no cut-off.
TEST(SearchParts, SymmetryKeepsTheCertifiedOptimum) {
  std::vector<Instance> insts = {benchmark_instance(InstanceShape::kRectangles, 10, 1),
                                 benchmark_instance(InstanceShape::kStar, 10, 14)};
  for (int e = 1; e <= 5; ++e)
    for (std::uint64_t seed = 1; seed <= 2; ++seed)
      insts.push_back(e_scene(static_cast<Env>(e), 8, seed));
  int reordered = 0;
  for (size_t k = 0; k < insts.size(); ++k) {
    SCOPED_TRACE("instance " + std::to_string(k));
    Settings on = default_settings(), off = on;
    off.symmetry = 0;
    const FormationResult b = closest_balanced_formation(insts[k], off);
    const FormationResult a = closest_balanced_formation(insts[k], on);
    expect_certified(insts[k], a);
    expect_certified(insts[k], b);
    EXPECT_NEAR(a.objective, b.objective, 1e-7);
    detail::Model m = detail::make_model(insts[k]);
    m.order_rows = detail::symmetry_orders(m);
    std::vector<Vec2> canon = b.targets;
    detail::canonical_order(m, &canon);
    for (size_t i = 0; i < canon.size(); ++i)
      if (canon[i].x != b.targets[i].x || canon[i].y != b.targets[i].y) {
        ++reordered;
        break;
      }
    on.debug_solution = b.targets;
    const FormationResult d = closest_balanced_formation(insts[k], on);
    EXPECT_EQ(d.debug_violations, 0) << d.debug_message;
    EXPECT_NEAR(d.objective, b.objective, 1e-7);
  }
  EXPECT_GE(reordered, 1);  // the debug check saw a permuted optimum at least once
}

// The least of |p - q|_1 - lambda . q over F, by enumeration: on F cut into the four quadrants
// around p the function is linear, so its least value is at a vertex of F, where an edge of F
// crosses x = p.x or y = p.y, or at p.
double single_robot_oracle(const Footprint& f, Vec2 p, Vec2 lambda) {
  auto value = [&](Vec2 q) {
    return std::fabs(p.x - q.x) + std::fabs(p.y - q.y) - lambda.x * q.x - lambda.y * q.y;
  };
  double best = f.contains(p) ? value(p) : HUGE_VAL;
  std::vector<Ring> rings = f.holes();
  rings.push_back(f.outer());
  for (const Ring& r : rings)
    for (size_t e = 0; e < r.size(); ++e) {
      const Vec2 a = r[e], b = r[(e + 1) % r.size()];
      best = std::min(best, value(a));
      if ((a.x - p.x) * (b.x - p.x) < 0) {
        const double t = (p.x - a.x) / (b.x - a.x);
        best = std::min(best, value({p.x, a.y + t * (b.y - a.y)}));
      }
      if ((a.y - p.y) * (b.y - p.y) < 0) {
        const double t = (p.y - a.y) / (b.y - a.y);
        best = std::min(best, value({a.x + t * (b.x - a.x), p.y}));
      }
    }
  return best;
}

// A cluster's bound (cluster_cuts.h) is a valid bound and has teeth: for one robot it equals
// the enumeration above (E1-E5 footprints, with cavities in E5, random lambda); for 2-4 robots
// whose optimal targets are close it never exceeds what the certified optimum's targets give
// (so the row never cuts off that formation), and on some of them it is above the sum of the
// robots' single bounds (the spacing's cost, which the LP relaxation misses).
TEST(SearchParts, ClusterBoundIsValidAndTight) {
  Rng rng(11);
  int singles = 0, groups = 0, stronger = 0;
  const auto never = [] { return false; };
  for (int e = 1; e <= 5; ++e)
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const Instance inst = e_scene(static_cast<Env>(e), 8, seed);
      const detail::Model m = detail::make_model(inst);
      Settings plain = default_settings();
      plain.cluster_cut_nodes = 0;
      plain.symmetry = 0;
      const FormationResult opt = closest_balanced_formation(inst, plain);
      expect_certified(inst, opt);
      for (int t = 0; t < 6; ++t) {
        const Vec2 lambda{rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9)};
        long lps = 0;
        for (int i = 0; i < m.n; ++i) {
          const double z =
              detail::cluster_bound(m, {i}, lambda, 100000, default_lp_settings(), never, &lps);
          EXPECT_NEAR(z, single_robot_oracle(inst.footprint, inst.robots[i], lambda), 1e-9);
          ++singles;
        }
        // Groups: a robot and its nearest 1-3 neighbours at the optimum.
        const int i0 = static_cast<int>(rng.uniform_int(0, m.n - 1));
        std::vector<int> order(m.n);
        std::iota(order.begin(), order.end(), 0);
        auto dist = [&](int a) {
          return std::fabs(opt.targets[a].x - opt.targets[i0].x) +
                 std::fabs(opt.targets[a].y - opt.targets[i0].y);
        };
        std::sort(order.begin(), order.end(), [&](int a, int b) { return dist(a) < dist(b); });
        const int k = static_cast<int>(rng.uniform_int(2, 4));
        std::vector<int> c(order.begin(), order.begin() + k);
        std::sort(c.begin(), c.end());
        const double z =
            detail::cluster_bound(m, c, lambda, 100000, default_lp_settings(), never, &lps);
        double at_opt = 0, singles_sum = 0;
        for (int i : c) {
          const Vec2 q = opt.targets[i], p = inst.robots[i];
          at_opt += std::fabs(p.x - q.x) + std::fabs(p.y - q.y) - lambda.x * q.x - lambda.y * q.y;
          singles_sum += single_robot_oracle(inst.footprint, p, lambda);
        }
        EXPECT_LE(z, at_opt + 1e-9);
        EXPECT_GE(z, singles_sum - 1e-9);
        if (z > singles_sum + 1e-6) ++stronger;
        ++groups;
      }
    }
  EXPECT_EQ(singles, 5 * 2 * 6 * 8);
  EXPECT_EQ(groups, 60);
  EXPECT_GE(stronger, 5);
}

// cluster_rows_hold (an open node is not re-solved for new cluster rows its point meets,
// search.cc): the root LP point of E1-E5 N = 8 scenes against rows whose left side is computed
// here from the targets (at a root LP point without cut rows a + b is |X - m|), with right-hand
// sides just below and above it; only the rows from the given index on count, each within tol.
TEST(SearchParts, ClusterRowsHoldAtPointsThatMeetThem) {
  int checked = 0;
  for (int e = 1; e <= 5; ++e) {
    const Instance inst = e_scene(static_cast<Env>(e), 8, 1);
    detail::Model m = detail::make_model(inst);
    LpResult lp;
    int rows = 0;
    long it = 0;
    ASSERT_EQ(detail::solve_node_lp(m, {}, nullptr, 0, default_lp_settings(), &lp, &rows, &it),
              LpStatus::kOptimal);
    const std::vector<Vec2> q = detail::targets_of(m, lp.x);
    const std::vector<int> c = {1, 3, 4};
    const Vec2 lambda{0.4, -0.7};
    double v = 0;
    for (int i : c)
      v += std::fabs(inst.robots[i].x - q[i].x) + std::fabs(inst.robots[i].y - q[i].y) -
           lambda.x * q[i].x - lambda.y * q[i].y;
    SCOPED_TRACE("E" + std::to_string(e) + ", left side " + std::to_string(v));
    const double tol = 1e-9;
    m.cluster_cuts = {{c, lambda, v - 1e-3}, {c, lambda, v + 0.5 * tol}};
    EXPECT_TRUE(detail::cluster_rows_hold(m, 0, lp.x, tol));
    m.cluster_cuts.push_back({c, lambda, v + 1e-6});  // violated by 1e-6
    EXPECT_FALSE(detail::cluster_rows_hold(m, 0, lp.x, tol));
    EXPECT_FALSE(detail::cluster_rows_hold(m, 2, lp.x, tol));
    EXPECT_TRUE(detail::cluster_rows_hold(m, 3, lp.x, tol));  // no row from index 3 on
    EXPECT_TRUE(detail::cluster_rows_hold(m, 2, lp.x, 1e-5));
    m.cluster_cuts = {{c, lambda, v + 1e-3}, {c, lambda, v - 1e-3}};
    EXPECT_FALSE(detail::cluster_rows_hold(m, 0, lp.x, tol));
    EXPECT_TRUE(detail::cluster_rows_hold(m, 1, lp.x, tol));
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

// cluster_bound says what stopped it: *limited only when its LP budget did (a larger budget
// could raise z_C), not when it searched its whole tree or gave up at a cheap placement; the
// incumbent cluster cuts search a group again at 10 times the budget only when it was limited.
TEST(SearchParts, ClusterBoundSaysWhetherItsBudgetStoppedIt) {
  const auto never = [] { return false; };
  int groups = 0;
  for (int e = 1; e <= 5; ++e) {
    const Instance inst = e_scene(static_cast<Env>(e), 8, 1);
    const detail::Model m = detail::make_model(inst);
    const Vec2 lambda{0.3, -0.2};
    for (int i = 0; i + 2 < m.n; ++i) {
      // Three robots whose search is a tree, not the root alone.
      const std::vector<int> c = {i, i + 1, i + 2};
      long whole_lps = 0, lps = 0;
      bool limited = true, gave_up = true;
      const double whole =
          detail::cluster_bound(m, c, lambda, 100000, default_lp_settings(), never, &whole_lps,
                                nullptr, -HUGE_VAL, &gave_up, &limited);
      EXPECT_FALSE(limited);
      EXPECT_FALSE(gave_up);
      if (whole_lps <= 8) continue;
      SCOPED_TRACE("E" + std::to_string(e) + " robots from " + std::to_string(i));
      // Half the LPs it needed: stopped by the budget, with a bound no higher.
      const double part =
          detail::cluster_bound(m, c, lambda, whole_lps / 2, default_lp_settings(), never, &lps,
                                nullptr, -HUGE_VAL, &gave_up, &limited);
      EXPECT_TRUE(limited);
      EXPECT_FALSE(gave_up);
      EXPECT_LE(part, whole + 1e-9);
      // Giving up at any placement (below 1e300): it stops at the first one, not limited.
      std::vector<Vec2> best;
      lps = 0;
      detail::cluster_bound(m, c, lambda, 100000, default_lp_settings(), never, &lps, &best, 1e300,
                            &gave_up, &limited);
      EXPECT_TRUE(gave_up);
      EXPECT_FALSE(limited);
      EXPECT_EQ(best.size(), c.size());
      EXPECT_LE(lps, whole_lps);
      ++groups;
      break;
    }
  }
  EXPECT_GE(groups, 3);
}

// With cluster rows in the root LP the optimal-face search gets a quarter of its budget
// (BranchAndBound::face_search_budget): on benchmark star N = 20 seed 1 (rows kept, no root-cost
// formation) the search spends its whole budget, and at node limit 1 the result counts the
// root and its LPs only; without cluster rows it is not cut to a quarter.
TEST(SearchParts, FaceSearchTakesAQuarterOfItsBudgetWithClusterRows) {
  const Instance inst = benchmark_instance(InstanceShape::kStar, 20, 1);
  Settings s = default_settings();
  s.node_limit = 1;
  s.certify = false;
  s.face_search_nodes = 1000;
  const FormationResult a = closest_balanced_formation(inst, s);
  s.face_search_nodes = 2000;
  const FormationResult b = closest_balanced_formation(inst, s);
  EXPECT_EQ(a.nodes, 1 + 250);
  EXPECT_EQ(b.nodes, 1 + 500);
  // Without cluster rows the whole budget: the face (a larger one, of the root without rows)
  // takes more than a quarter of 1000 LPs before it is exhausted.
  s.face_search_nodes = 1000;
  s.cluster_cut_nodes = 0;
  const FormationResult c = closest_balanced_formation(inst, s);
  EXPECT_GT(c.nodes, 1 + 250);
}

// Cluster cuts change the proof, never the answer: with and without them (and with symmetry
// off too) E1-E5 scenes at N = 9 have the same certified optimum, and debug-solution mode,
// given the optimum, sees no node that contains it cut off.
TEST(SearchParts, ClusterCutsKeepTheCertifiedOptimum) {
  for (int e = 1; e <= 5; ++e)
    for (std::uint64_t seed = 3; seed <= 4; ++seed) {
      const Instance inst = e_scene(static_cast<Env>(e), 9, seed);
      SCOPED_TRACE("E" + std::to_string(e) + " seed " + std::to_string(seed));
      Settings on = default_settings(), off = on, bare = on;
      off.cluster_cut_nodes = 0;
      bare.cluster_cut_nodes = 0;
      bare.symmetry = 0;
      const FormationResult a = closest_balanced_formation(inst, on);
      const FormationResult b = closest_balanced_formation(inst, off);
      const FormationResult c = closest_balanced_formation(inst, bare);
      expect_certified(inst, a);
      expect_certified(inst, b);
      expect_certified(inst, c);
      EXPECT_NEAR(a.objective, b.objective, 1e-7);
      EXPECT_NEAR(a.objective, c.objective, 1e-7);
      on.debug_solution = c.targets;
      const FormationResult d = closest_balanced_formation(inst, on);
      EXPECT_EQ(d.debug_violations, 0) << d.debug_message;
    }
}

// Cluster rows for the contact groups of each new incumbent (added to every open node) change
// the proof, never the answer: E1-E5 scenes at N = 12 keep their certified optimum, and
// debug-solution mode, given it, sees no node containing it cut off. Some tree must change.
TEST(SearchParts, IncumbentClusterCutsKeepTheCertifiedOptimum) {
  int changed = 0;
  for (int e = 1; e <= 5; ++e)
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("E" + std::to_string(e) + " seed " + std::to_string(seed));
      const Instance inst = e_scene(static_cast<Env>(e), 12, seed);
      changed += expect_same_optimum_for(inst, &Settings::incumbent_cluster_cuts, 0, {1.0});
    }
  EXPECT_GE(changed, 2);
}

// The star that reliability branching left open (benchmark star N = 20 seed 1: 650,000 nodes in
// 10 s, gap 0.015 %) closes once its incumbents' groups are rows: certified within 20,000
// nodes, and not without them.
TEST(SearchParts, IncumbentClusterCutsCloseTheOpenStar) {
  const Instance inst = benchmark_instance(InstanceShape::kStar, 20, 1);
  Settings on = default_settings();
  // At 4 strong-branching candidates the tree alone stays open; at the default 8 it proves
  // this star without the incumbent cuts too (4798 nodes, 1107 with them).
  on.strong_branching_candidates = 4;
  on.node_limit = 20000;
  Settings off = on;
  off.incumbent_cluster_cuts = 0;
  const FormationResult a = closest_balanced_formation(inst, on);
  const FormationResult b = closest_balanced_formation(inst, off);
  EXPECT_EQ(a.status, SolveStatus::kOptimal);
  expect_certified(inst, a);
  EXPECT_EQ(b.status, SolveStatus::kNodeLimit);
  EXPECT_GE(b.objective, a.objective - 1e-9);
}

}  // namespace
}  // namespace formbench::milp
