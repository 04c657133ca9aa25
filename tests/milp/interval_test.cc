// Outward-rounded intervals (milp/src/interval.h) against GMP rationals: every operation's
// result encloses the exact one, exact operations stay exact, and the interval safe bounds of
// real branch-and-bound nodes (rect, star and E-scene instances, random dives) are never above
// the rational Neumaier-Shcherbina bound and within 1e-9 of it; a Farkas ray the intervals
// accept is accepted by the rationals too.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "formbench/lib/scene.h"
#include "formbench/milp/instances.h"
#include "milp/src/branching.h"
#include "milp/src/exact.h"
#include "milp/src/interval.h"
#include "milp/src/node_lp.h"

namespace formbench::milp::detail {
namespace {

bool encloses(const Interval& v, const mpq_class& exact) {
  return mpq_class(v.lo()) <= exact && exact <= mpq_class(v.hi());
}

TEST(Interval, OperationsEncloseTheExactResult) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  std::uniform_int_distribution<int> e(-40, 40);
  for (int t = 0; t < 20000; ++t) {
    const double a = std::ldexp(u(rng), e(rng)), b = std::ldexp(u(rng), e(rng));
    const Interval x(a), y(b);
    IntervalFlag::undecided() = false;
    EXPECT_TRUE(encloses(x + y, mpq_class(a) + mpq_class(b)));
    EXPECT_TRUE(encloses(x - y, mpq_class(a) - mpq_class(b)));
    EXPECT_TRUE(encloses(x * y, mpq_class(a) * mpq_class(b)));
    // Products and sums of enclosures enclose the products and sums of what they enclose.
    const Interval xy = x * y, s = xy + x;
    EXPECT_TRUE(encloses(
        s * y - x, (mpq_class(a) * mpq_class(b) + mpq_class(a)) * mpq_class(b) - mpq_class(a)));
    EXPECT_FALSE(IntervalFlag::undecided());
    // At most one ulp wide per rounding.
    const Interval p = x * y;
    EXPECT_LE(p.hi(), std::nextafter(p.lo(), HUGE_VAL));
  }
  const Interval exact = Interval(0.5) + Interval(0.25) * Interval(4.0);
  EXPECT_EQ(exact.lo(), 1.5);
  EXPECT_EQ(exact.hi(), 1.5);
}

// min_product is the least corner product rounded down (at most one ulp below the exact least
// one), on nonnegative boxes (its one-product path) and on boxes that reach below zero, for
// enclosures of d below, across and above zero.
TEST(Interval, MinProductIsTheLeastCornerProductRoundedDown) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-2, 2), w(0, 1e-3);
  int nonnegative = 0;
  for (int t = 0; t < 20000; ++t) {
    const double dl = u(rng), dh = dl + (t % 3 == 0 ? 0.0 : w(rng));
    double xl = u(rng), xu = xl + std::fabs(u(rng));
    if (t % 2 == 0) {  // a nonnegative box
      xu = std::fabs(xu) + std::fabs(xl);
      xl = std::fabs(xl);
      ++nonnegative;
    }
    IntervalFlag::undecided() = false;
    const double got = Interval::min_product(Interval(dl, dh), Interval(xl), Interval(xu));
    ASSERT_FALSE(IntervalFlag::undecided());
    mpq_class least = mpq_class(dl) * mpq_class(xl);
    for (double d : {dl, dh})
      for (double x : {xl, xu}) least = std::min(least, mpq_class(mpq_class(d) * mpq_class(x)));
    EXPECT_LE(mpq_class(got), least) << t;
    EXPECT_GE(mpq_class(std::nextafter(got, HUGE_VAL)), least) << t;
  }
  EXPECT_GT(nonnegative, 5000);
}

TEST(Interval, NextDownIsNextafterTowardMinusInfinity) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  std::uniform_int_distribution<int> e(-1070, 1020);
  std::vector<double> v = {1.0,
                           -1.0,
                           0.5,
                           -0.5,
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::min(),
                           -std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min()};
  for (int t = 0; t < 100000; ++t) v.push_back(std::ldexp(u(rng), e(rng)));
  for (double x : v) {
    if (x == 0) continue;
    EXPECT_EQ(Interval::next_down(x), std::nextafter(x, -HUGE_VAL)) << x;
  }
}

TEST(Interval, UndecidableComparisonsAndOverflowAreFlagged) {
  IntervalFlag::undecided() = false;
  const Interval third = Interval(1.0) * Interval(0.1);  // an exact product: degenerate
  EXPECT_FALSE(third < Interval(0.1));
  EXPECT_FALSE(IntervalFlag::undecided());
  const Interval wide(1.0, 2.0);
  EXPECT_TRUE(Interval(0.5) < wide);
  EXPECT_FALSE(IntervalFlag::undecided());
  (void)(Interval(1.5) < wide);
  EXPECT_TRUE(IntervalFlag::undecided());
  IntervalFlag::undecided() = false;
  (void)(Interval(1e300) * Interval(1e300));
  EXPECT_TRUE(IntervalFlag::undecided());
}

// Node LPs along random dives: decisions, LP status and duals (or Farkas rays).
struct Node {
  std::vector<Decision> dec;
  LpStatus status;
  Eigen::VectorXd dual;
};

std::vector<Node> random_dives(const Model& m, std::uint64_t seed, int dives) {
  std::mt19937_64 rng(seed);
  std::vector<Node> out;
  for (int d = 0; d < dives; ++d) {
    std::vector<Decision> dec;
    for (int depth = 0; depth < 30; ++depth) {
      LpResult lp;
      int rows = 0;
      long it = 0;
      const LpStatus st = solve_node_lp(m, dec, nullptr, 0, default_lp_settings(), &lp, &rows, &it);
      out.push_back({dec, st, lp.row_dual});
      if (st != LpStatus::kOptimal) break;
      const Branching b = find_violation(m, dec, targets_of(m, lp.x), 1e-9);
      if (b.i < 0) break;
      const std::vector<Decision> ch = children_of(m, b);
      dec.push_back(ch[std::uniform_int_distribution<size_t>(0, ch.size() - 1)(rng)]);
    }
  }
  return out;
}

void check_instance(const Instance& inst, std::uint64_t seed, int* bounds, int* rays) {
  const Model m = make_model(inst);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 1e-3);
  for (const Node& n : random_dives(m, seed, 6)) {
    if (n.status == LpStatus::kOptimal) {
      // The LP's duals and a perturbed (suboptimal) copy.
      for (int pert = 0; pert < 2; ++pert) {
        Eigen::VectorXd y = n.dual;
        if (pert)
          for (Eigen::Index r = 0; r < y.size(); ++r) y[r] += noise(rng);
        const double exact = rational_safe_bound(m, n.dec, y);
        const IntervalBound ib = interval_bound(m, n.dec, y);
        ASSERT_TRUE(ib.ok);
        IntervalFlag::undecided() = false;
        const double lo = ib.sum_down();
        ASSERT_FALSE(IntervalFlag::undecided());
        EXPECT_LE(lo, exact);
        EXPECT_GE(lo, exact - 1e-9 * (1 + std::fabs(exact)));
        EXPECT_EQ(safe_bound(m, n.dec, y), lo);
        ++*bounds;
      }
    } else if (n.status == LpStatus::kInfeasible && n.dual.size() > 0) {
      if (interval_infeasible(m, n.dec, n.dual)) {
        EXPECT_EQ(rational_safe_infeasibility(m, n.dec, n.dual), HUGE_VAL);
        ++*rays;
      }
    }
  }
}

TEST(Interval, SafeBoundsOfRealNodesMatchTheRationalOnes) {
  int bounds = 0, rays = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    check_instance(benchmark_instance(InstanceShape::kRectangles, 12, seed), seed, &bounds, &rays);
    check_instance(benchmark_instance(InstanceShape::kStar, 10, seed), seed, &bounds, &rays);
    check_instance(scene_instance(generate_scene(static_cast<Env>(1 + seed % 5), 10, seed)), seed,
                   &bounds, &rays);
  }
  EXPECT_GT(bounds, 200);
  EXPECT_GT(rays, 0);
}

// The interval rows kept by an IntervalRowsCache (the rows no decision changes, built once, and
// each decision's rows, built once per decision) give the bounds and ray proofs that building
// the node's LP whole gives, to the bit: on models with hull rows for every robot and slanted
// hull edge (as the cluster models have) and a cluster row, at the nodes of random dives (every
// node reads the cache, so later nodes reuse the blocks of earlier ones).
TEST(Interval, KeptRowsGiveTheSameBounds) {
  int bounds = 0, rays = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Instance& inst :
         {benchmark_instance(InstanceShape::kStar, 10, seed),
          scene_instance(generate_scene(static_cast<Env>(1 + seed % 5), 10, seed))}) {
      Model m = make_model(inst);
      const size_t h = m.hull.size();
      for (int i = 0; i < m.n; ++i)
        for (size_t e = 0; e < h; ++e)
          if (m.hull[e].x != m.hull[(e + 1) % h].x && m.hull[e].y != m.hull[(e + 1) % h].y)
            m.hull_cuts.push_back({i, static_cast<int>(e)});
      m.cluster_cuts.push_back({{0, 1}, {0.25, -0.5}, -1e3});
      ASSERT_GT(m.hull_cuts.size(), 0u);
      IntervalRowsCache cache;
      for (const Node& n : random_dives(m, seed, 6)) {
        std::vector<const LpData<Interval>*> blocks;
        ASSERT_TRUE(cache.node_rows(m, n.dec, &blocks));  // the kept rows, not the fallback
        if (n.status == LpStatus::kOptimal) {
          const IntervalBound a = interval_bound(m, n.dec, n.dual),
                              b = interval_bound(m, n.dec, n.dual, &cache);
          ASSERT_EQ(a.ok, b.ok);
          EXPECT_EQ(a.rows_lo, b.rows_lo);
          EXPECT_EQ(a.term_lo, b.term_lo);
          EXPECT_EQ(safe_bound(m, n.dec, n.dual), safe_bound(m, n.dec, n.dual, &cache));
          ++bounds;
        } else if (n.status == LpStatus::kInfeasible && n.dual.size() > 0) {
          EXPECT_EQ(interval_infeasible(m, n.dec, n.dual),
                    interval_infeasible(m, n.dec, n.dual, &cache));
          EXPECT_EQ(safe_infeasibility(m, n.dec, n.dual),
                    safe_infeasibility(m, n.dec, n.dual, &cache));
          ++rays;
        }
      }
    }
  }
  EXPECT_GT(bounds, 50);
  EXPECT_GT(rays, 0);
}

bool same_interval(const Interval& a, const Interval& b) {
  return a.lo() == b.lo() && a.hi() == b.hi();
}

// The columns an IntervalRowsCache keeps (costs, offset and the columns of robots without a
// region decision) and builds (the others, then the column bounds) are add_columns<Interval>
// of the node's decisions, to the bit: at the nodes of random dives on stars with cavities
// (outer-piece and hole-edge decisions) and scenes, with column-bound decisions added now and
// then (one empties its column), alternating a cluster model's lambda and the starts of
// another scene of the same size, so that each call follows the model it is given.
TEST(Interval, KeptColumnsAreTheColumnsBuiltWhole) {
  std::mt19937_64 rng(5);
  int nodes = 0, touched = 0, empty = 0;
  IntervalRowsCache cache;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Instance& inst :
         {benchmark_instance(InstanceShape::kStar, 10, seed),
          scene_instance(generate_scene(static_cast<Env>(1 + seed % 5), 10, seed))}) {
      const Model base = make_model(inst);
      Model lambda = base;
      lambda.lambda = {0.25, -0.5};
      Model moved = base;
      for (Vec2& p : moved.start) p.x += 0.125;
      for (const Node& n : random_dives(base, seed, 4)) {
        std::vector<Decision> dec = n.dec;
        if (rng() % 3 == 0)
          dec.push_back({Decision::kColumnBound, static_cast<int>(rng() % (4 * base.n)),
                         static_cast<int>(rng() % 2), 0, 0.05 * static_cast<double>(rng() % 8)});
        if (rng() % 11 == 0) dec.push_back({Decision::kColumnBound, 3, 1, 0, 1e3});
        const Model* const models[] = {&base, &lambda, &moved, &base};
        for (const Model* m : models) {
          LpData<Interval> whole;
          whole.cols = 4 * m->n;
          add_columns(*m, dec, Interval(0), &whole);
          LpData<Interval> kept;
          ASSERT_TRUE(cache.node_columns(*m, dec, &kept));
          ASSERT_EQ(kept.cols, whole.cols);
          ASSERT_EQ(kept.col_lo.size(), whole.col_lo.size());
          for (size_t c = 0; c < whole.col_lo.size(); ++c) {
            EXPECT_TRUE(same_interval(kept.col_lo[c], whole.col_lo[c])) << "column " << c;
            EXPECT_TRUE(same_interval(kept.col_hi[c], whole.col_hi[c])) << "column " << c;
            EXPECT_TRUE(same_interval(kept.col_cost[c], whole.col_cost[c])) << "column " << c;
          }
          EXPECT_TRUE(same_interval(kept.offset, whole.offset));
          EXPECT_EQ(kept.empty, whole.empty);
          ++nodes;
          empty += whole.empty;
        }
        for (const Decision& d : dec)
          touched += d.kind == Decision::kRegion || d.kind == Decision::kOuter;
      }
    }
  }
  EXPECT_GT(nodes, 200);
  EXPECT_GT(touched, 50);
  EXPECT_GT(empty, 0);
}

// A cache handed another model (other anchors) drops the decision rows it kept: alternating
// two instances of one shape and size, whose decisions have the same indices, every bound is
// the one built whole.
TEST(Interval, KeptRowsFollowAnotherModel) {
  const Model a = make_model(scene_instance(generate_scene(Env::kE1, 10, 1)));
  const Model b = make_model(scene_instance(generate_scene(Env::kE1, 10, 2)));
  const std::vector<Node> na = random_dives(a, 1, 3), nb = random_dives(b, 2, 3);
  IntervalRowsCache cache;
  int compared = 0;
  for (size_t t = 0; t < std::min(na.size(), nb.size()); ++t)
    for (const auto& [m, n] : {std::pair{&a, &na[t]}, std::pair{&b, &nb[t]}}) {
      if (n->status != LpStatus::kOptimal) continue;
      EXPECT_EQ(safe_bound(*m, n->dec, n->dual, &cache), safe_bound(*m, n->dec, n->dual));
      ++compared;
    }
  EXPECT_GT(compared, 20);
}

// The interval rows a search keeps for its closed leaves follow every change of the model's
// rows: cluster cuts appended, cleared and replaced by as many others, order rows set, hull cuts
// cut back, the centroid rows switched off; each time they are the rows built afresh.
TEST(Interval, RowsCacheFollowsTheModelsRows) {
  Model m = make_model(benchmark_instance(InstanceShape::kStar, 10, 2));
  const size_t h = m.hull.size();
  for (int i = 0; i < m.n; ++i)
    for (size_t e = 0; e < h; ++e) m.hull_cuts.push_back({i, static_cast<int>(e)});
  IntervalRowsCache cache;
  const std::vector<std::function<void(Model*)>> changes = {
      [](Model*) {},
      [](Model* x) {
        x->cluster_cuts.push_back({{0, 1}, {0.25, -0.5}, -1e3});
      },
      [](Model*) {},  // unchanged: the kept rows
      [](Model* x) {
        x->cluster_cuts.clear();
        x->cluster_cuts.push_back({{2, 3}, {0.25, -0.5}, -1e3});  // as many, another robot set
      },
      [](Model* x) { x->cluster_cuts[0].rhs = -2e3; },
      [](Model* x) { x->cluster_cuts[0].lambda.y = 0.5; },
      [](Model* x) {
        x->order_rows = {{0, 1, 0}, {2, 3, 1}};
      },
      [](Model* x) { x->order_rows[1].c = 0; },
      [](Model* x) { x->hull_cuts.resize(x->hull_cuts.size() / 2); },
      [](Model* x) { x->hull_cuts.back().second = 0; },
      [](Model* x) { x->centroid_rows = false; },
  };
  for (size_t t = 0; t < changes.size(); ++t) {
    SCOPED_TRACE("change " + std::to_string(t));
    changes[t](&m);
    const LpData<Interval>* kept = cache.rows(m);
    ASSERT_NE(kept, nullptr);
    const LpData<Interval> fresh = node_independent_rows<Interval>(m);
    ASSERT_EQ(kept->rows.size(), fresh.rows.size());
    for (size_t r = 0; r < fresh.rows.size(); ++r) {
      ASSERT_EQ(kept->rows[r].size(), fresh.rows[r].size()) << "row " << r;
      for (size_t k = 0; k < fresh.rows[r].size(); ++k) {
        EXPECT_EQ(kept->rows[r].begin()[k].first, fresh.rows[r].begin()[k].first);
        EXPECT_TRUE(
            same_interval(kept->rows[r].begin()[k].second, fresh.rows[r].begin()[k].second));
      }
      EXPECT_TRUE(same_interval(kept->row_lo[r], fresh.row_lo[r])) << "row " << r;
      EXPECT_TRUE(same_interval(kept->row_hi[r], fresh.row_hi[r])) << "row " << r;
    }
    EXPECT_EQ(kept->row_lo_inf, fresh.row_lo_inf);
    EXPECT_EQ(kept->row_hi_inf, fresh.row_hi_inf);
  }
}

}  // namespace
}  // namespace formbench::milp::detail
