// The parallel tree search (issue 13): batches of Settings::parallel_nodes nodes branched on at
// once by Settings::threads threads. The search must be the same, bit for bit, whatever the
// number of threads (SPEC's determinism rule), one node per batch must be the sequential
// search, and a batched search must prove the sequential search's optimum, certified. The
// worker pool itself: every index of a loop exactly once, over many loops, and exceptions
// carried to the caller; a cluster's own search in batches, the same on any threads.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "formbench/lib/instance.h"
#include "formbench/lib/scene.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "milp/src/cluster_cuts.h"
#include "milp/src/model.h"
#include "milp/src/parallel.h"
#include "tests/milp/feasibility_checker_test_helper.h"

namespace formbench::milp {
namespace {

using detail::WorkerPool;

TEST(WorkerPool, RunsEveryIndexOnceInEveryLoop) {
  for (int threads : {1, 2, 3, 8}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int loop = 0; loop < 2000; ++loop) {
      const int n = loop % 7;  // 0 and 1 too
      std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
      for (auto& h : hits) h.store(0);
      pool.run(n, [&](int k) { hits[static_cast<size_t>(k)].fetch_add(1); });
      for (int k = 0; k < n; ++k) ASSERT_EQ(hits[static_cast<size_t>(k)].load(), 1) << loop;
    }
  }
}

TEST(WorkerPool, UsesItsThreadsAndSleepsBetweenLoops) {
  WorkerPool pool(2);
  // Tasks long enough that the calling thread cannot take all of them before the worker
  // claims one; a pause longer than the spin makes the worker sleep, and it must wake again.
  for (int loop = 0; loop < 3; ++loop) {
    std::atomic<int> other{0};
    const auto caller = std::this_thread::get_id();
    pool.run(8, [&](int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (std::this_thread::get_id() != caller) other.fetch_add(1);
    });
    EXPECT_GT(other.load(), 0) << loop;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

TEST(WorkerPool, ANestedLoopRunsOnItsCallersThread) {
  WorkerPool pool(2);
  std::atomic<int> inner{0}, moved{0};
  pool.run(4, [&](int) {
    const auto me = std::this_thread::get_id();
    pool.run(3, [&](int) {
      inner.fetch_add(1);
      if (std::this_thread::get_id() != me) moved.fetch_add(1);
    });
  });
  EXPECT_EQ(inner.load(), 12);
  EXPECT_EQ(moved.load(), 0);
}

TEST(WorkerPool, CarriesAnExceptionToTheCaller) {
  WorkerPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.run(6,
                        [&](int k) {
                          ran.fetch_add(1);
                          if (k == 3) throw std::runtime_error("task 3");
                        }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 6);                     // the other calls still ran
  pool.run(4, [&](int) { ran.fetch_add(1); });  // and the pool still works
  EXPECT_EQ(ran.load(), 10);
}

// A cluster's own search expanded in batches (cluster_bound's width, Settings::parallel_nodes):
// the same search on the pool's threads as on one, a bound no higher than the whole search's
// (width 1), the same bound when the whole tree is searched, and a placement that reaches it.
TEST(ParallelSearch, ClusterSearchesInBatchesAreTheSameOnAnyThreads) {
  const auto never = [] { return false; };
  WorkerPool pool(2);
  int limited_searches = 0, trees = 0;
  for (int e = 1; e <= 5; ++e) {
    const Instance inst = scene_instance(generate_scene(static_cast<Env>(e), 8, 1));
    const detail::Model m = detail::make_model(inst);
    const Vec2 lambda{0.3, -0.2};
    for (int i = 0; i + 3 < m.n; i += 2) {
      const std::vector<int> c = {i, i + 1, i + 2, i + 3};
      long whole_lps = 0;
      std::vector<Vec2> whole_best;
      const double whole = detail::cluster_bound(m, c, lambda, 100000, default_lp_settings(), never,
                                                 &whole_lps, &whole_best);
      if (whole_lps <= 8) continue;
      ++trees;
      for (long budget : {100000L, whole_lps / 2}) {
        for (int width : {2, 3}) {
          SCOPED_TRACE("E" + std::to_string(e) + " robots from " + std::to_string(i) + ", width " +
                       std::to_string(width) + ", budget " + std::to_string(budget));
          long lps1 = 0, lps2 = 0;
          std::vector<Vec2> best1, best2;
          bool lim1 = false, lim2 = false, gave1 = false, gave2 = false;
          const double z1 =
              detail::cluster_bound(m, c, lambda, budget, default_lp_settings(), never, &lps1,
                                    &best1, -HUGE_VAL, &gave1, &lim1, width, nullptr);
          const double z2 =
              detail::cluster_bound(m, c, lambda, budget, default_lp_settings(), never, &lps2,
                                    &best2, -HUGE_VAL, &gave2, &lim2, width, &pool);
          EXPECT_EQ(z1, z2);
          EXPECT_EQ(lps1, lps2);
          EXPECT_EQ(lim1, lim2);
          EXPECT_EQ(best1.size(), best2.size());
          for (size_t k = 0; k < best1.size() && k < best2.size(); ++k) {
            EXPECT_EQ(best1[k].x, best2[k].x);
            EXPECT_EQ(best1[k].y, best2[k].y);
          }
          EXPECT_LE(lps1, budget);
          EXPECT_LE(z1, whole + 1e-7);
          if (budget == 100000) {
            EXPECT_FALSE(lim1);
            EXPECT_NEAR(z1, whole, 1e-7);
          } else {
            limited_searches += lim1;
          }
        }
      }
    }
  }
  EXPECT_GE(trees, 5);
  EXPECT_GT(limited_searches, 0);
}

// bench-milp's class "scene": E1..E5 in turn over the seeds.
Instance scene_benchmark_instance(int n, std::uint64_t seed) {
  return scene_instance(generate_scene(static_cast<Env>(1 + (seed - 1) % 5), n, seed));
}

// Instances whose trees have hundreds to thousands of nodes (scene N = 15 seeds 4, 6, 10, 14:
// 2261, 1815, 1799, 999 nodes sequentially; N = 10 seed 19: 646).
std::vector<Instance> tree_instances() {
  std::vector<Instance> out;
  for (std::uint64_t seed : {4, 6, 10, 14}) out.push_back(scene_benchmark_instance(15, seed));
  out.push_back(scene_benchmark_instance(10, 19));
  out.push_back(benchmark_instance(InstanceShape::kStar, 15, 4));
  out.push_back(benchmark_instance(InstanceShape::kRectangles, 50, 3));
  return out;
}

Settings with(int parallel_nodes, int threads) {
  Settings s = default_settings();
  s.parallel_nodes = parallel_nodes;
  s.threads = threads;
  return s;
}

void expect_same_search(const FormationResult& a, const FormationResult& b, const char* what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.nodes, b.nodes) << what;
  EXPECT_EQ(a.lp_iterations, b.lp_iterations) << what;
  EXPECT_EQ(a.objective, b.objective) << what;  // to the bit
  EXPECT_EQ(a.bound, b.bound) << what;
  EXPECT_EQ(a.safe_bound, b.safe_bound) << what;
  EXPECT_EQ(a.certified, b.certified) << what;
  EXPECT_EQ(a.exact_targets, b.exact_targets) << what;
}

TEST(ParallelSearch, TheSameSearchWithAnyNumberOfThreads) {
  long nodes = 0;
  for (const Instance& inst : tree_instances()) {
    for (int width : {2, 3}) {
      const FormationResult one = closest_balanced_formation(inst, with(width, 1));
      ASSERT_TRUE(one.call_ok) << one.call_error;
      nodes += one.nodes;
      for (int threads : {2, 4}) {
        const FormationResult many = closest_balanced_formation(inst, with(width, threads));
        expect_same_search(
            one, many,
            (std::to_string(width) + " nodes per batch, " + std::to_string(threads) + " threads")
                .c_str());
      }
    }
  }
  EXPECT_GT(nodes, 10000);  // trees, not root proofs
}

TEST(ParallelSearch, OneNodePerBatchIsTheSequentialSearchOnAnyThreads) {
  // With threads, the cluster bounds' searches run beforehand, in parallel (cluster_cuts.cc);
  // a small budget makes them stop at it and be searched again at 10 times it.
  for (double cluster_nodes : {2000.0, 30.0})
    for (const Instance& inst : tree_instances()) {
      Settings one = with(1, 1), two = with(1, 2);
      one.cluster_cut_nodes = two.cluster_cut_nodes = cluster_nodes;
      expect_same_search(closest_balanced_formation(inst, one),
                         closest_balanced_formation(inst, two), "1 node, 2 threads");
    }
}

TEST(ParallelSearch, BatchesProveTheSequentialOptimumCertified) {
  for (const Instance& inst : tree_instances()) {
    const FormationResult seq = closest_balanced_formation(inst, with(1, 1));
    ASSERT_EQ(seq.status, SolveStatus::kOptimal);
    for (int width : {2, 4}) {
      const FormationResult r = closest_balanced_formation(inst, with(width, 2));
      ASSERT_EQ(r.status, SolveStatus::kOptimal);
      EXPECT_TRUE(r.certified);
      EXPECT_NEAR(r.objective, seq.objective, 1e-8 * (1 + seq.objective));
      EXPECT_LE(r.safe_bound, r.objective + 1e-12);
      EXPECT_GE(r.safe_bound, seq.objective - 1e-7);
      EXPECT_EQ(testing::feasibility_problem(inst, r.targets), "");
      EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
    }
  }
}

TEST(ParallelSearch, TheTimeLimitHoldsWithThreads) {
  // scene N = 20 seed 3 is open after 60 s (milp/README).
  const Instance inst = scene_benchmark_instance(20, 3);
  Settings s = with(4, 2);
  s.time_limit_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const FormationResult r = closest_balanced_formation(inst, s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
  EXPECT_LT(wall, 3.0);
  EXPECT_LE(r.bound, r.objective);
}

TEST(ParallelSearch, BadCountsAreRejected) {
  for (double v : {0.0, 1.5, 300.0}) {
    Settings s = default_settings();
    s.threads = v;
    EXPECT_FALSE(closest_balanced_formation(scene_benchmark_instance(10, 1), s).call_ok) << v;
    s = default_settings();
    s.parallel_nodes = v;
    EXPECT_FALSE(closest_balanced_formation(scene_benchmark_instance(10, 1), s).call_ok) << v;
  }
}

}  // namespace
}  // namespace formbench::milp
