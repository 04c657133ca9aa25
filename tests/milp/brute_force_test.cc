// Brute force on tiny instances: every combination of region (rectangle or convex piece) per
// robot and spacing half-plane per pair is solved as an LP by CGAL's exact LP solver (an
// implementation independent of formbench's), and the best of them must equal the
// branch-and-bound optimum. The same CGAL solver is the oracle of the exact LP (esolver) that
// ends the incumbent's exact re-solve.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include "formbench/lib/generators.h"
#include "formbench/lib/random.h"
#include "formbench/milp/formation.h"
#include "milp/src/exact_lp.h"
#include "tests/milp/feasibility_checker_test_helper.h"

namespace formbench::milp {
namespace {

using Program = CGAL::Quadratic_program<double>;
using Solution = CGAL::Quadratic_program_solution<CGAL::Gmpzf>;

struct Piece {
  Box box;
  Ring ring;  // empty for rectangles
};

// min sum u + v over X, Y, u, v for one choice of regions and half-planes (CGAL exact LP).
double solve_choice(const Instance& inst, const std::vector<Piece>& pieces,
                    const std::vector<int>& region, const std::vector<int>& dir) {
  const int n = static_cast<int>(inst.robots.size());
  // Variables: X_i = 4i, Y_i = 4i+1, u_i = 4i+2, v_i = 4i+3.
  Program lp(CGAL::LARGER, false, 0, false, 0);
  int row = 0;
  auto add = [&](std::vector<std::pair<int, double>> terms, CGAL::Comparison_result rel, double b) {
    for (auto [j, a] : terms) lp.set_a(j, row, a);
    lp.set_r(row, rel);
    lp.set_b(row, b);
    ++row;
  };
  for (int i = 0; i < n; ++i) {
    const Piece& p = pieces[region[i]];
    lp.set_l(4 * i, true, p.box.min.x);
    lp.set_u(4 * i, true, p.box.max.x);
    lp.set_l(4 * i + 1, true, p.box.min.y);
    lp.set_u(4 * i + 1, true, p.box.max.y);
    lp.set_l(4 * i + 2, true, 0);
    lp.set_l(4 * i + 3, true, 0);
    lp.set_c(4 * i + 2, 1);
    lp.set_c(4 * i + 3, 1);
    const Vec2 s = inst.robots[i];
    add({{4 * i + 2, 1}, {4 * i, -1}}, CGAL::LARGER, -s.x);
    add({{4 * i + 2, 1}, {4 * i, 1}}, CGAL::LARGER, s.x);
    add({{4 * i + 3, 1}, {4 * i + 1, -1}}, CGAL::LARGER, -s.y);
    add({{4 * i + 3, 1}, {4 * i + 1, 1}}, CGAL::LARGER, s.y);
    for (size_t e = 0; e < p.ring.size(); ++e) {
      const Vec2 a = p.ring[e], b = p.ring[(e + 1) % p.ring.size()];
      add({{4 * i, -(b.y - a.y)}, {4 * i + 1, b.x - a.x}}, CGAL::LARGER,
          -(b.y - a.y) * a.x + (b.x - a.x) * a.y);
    }
  }
  std::vector<std::pair<int, double>> cx, cy;
  for (int i = 0; i < n; ++i) {
    cx.push_back({4 * i, 1});
    cy.push_back({4 * i + 1, 1});
  }
  add(cx, CGAL::EQUAL, n * inst.com.x);
  add(cy, CGAL::EQUAL, n * inst.com.y);
  int pair = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++pair) {
      const int d = dir[pair], c = d / 2;
      const double sg = d % 2 == 0 ? 1 : -1;
      add({{4 * i + c, sg}, {4 * j + c, -sg}}, CGAL::LARGER, inst.spacing);
    }
  const Solution sol = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  if (!sol.is_optimal()) return HUGE_VAL;
  return CGAL::to_double(sol.objective_value());
}

double brute_force(const Instance& inst, const std::vector<Piece>& pieces) {
  const int n = static_cast<int>(inst.robots.size()), pairs = n * (n - 1) / 2;
  const int k = static_cast<int>(pieces.size());
  double best = HUGE_VAL;
  std::vector<int> region(n, 0), dir(pairs, 0);
  long combos = 1;
  for (int i = 0; i < n; ++i) combos *= k;
  for (int p = 0; p < pairs; ++p) combos *= 4;
  for (long c = 0; c < combos; ++c) {
    long r = c;
    for (int i = 0; i < n; ++i, r /= k) region[i] = static_cast<int>(r % k);
    for (int p = 0; p < pairs; ++p, r /= 4) dir[p] = static_cast<int>(r % 4);
    best = std::min(best, solve_choice(inst, pieces, region, dir));
  }
  return best;
}

Instance tiny_rect_instance(int n, std::uint64_t seed, double spacing) {
  Rng rng(seed);
  RectUnionSettings rs;
  rs.max_count = 3;
  Instance inst;
  inst.footprint = Footprint::from_rectangles(random_rectangle_union(rng, {0, 0}, rs));
  inst.com = inst.footprint.centroid();
  // Half the instances shift the CoM to a random point of the footprint.
  if (seed % 2) inst.com = uniform_point_in(inst.footprint, rng);
  for (int i = 0; i < n; ++i)
    inst.robots.push_back({rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)});
  inst.spacing = spacing;
  return inst;
}

void check_against_brute_force(const Instance& inst, const std::vector<Piece>& pieces) {
  const double expected = brute_force(inst, pieces);
  const FormationResult r = closest_balanced_formation(inst);
  if (expected == HUGE_VAL) {
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);
    EXPECT_TRUE(r.certified);
    return;
  }
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.objective, expected, 1e-9);
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(testing::feasibility_problem(inst, r.targets), "");
}

TEST(BruteForce, RectangleUnionsN2AndN3) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int n = seed <= 8 ? 2 : 3;
    // Spacing from small to larger than most footprints (then infeasible).
    const double spacing = 0.05 * static_cast<double>(1 + seed % 5);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Instance inst = tiny_rect_instance(n, seed, spacing);
    std::vector<Piece> pieces;
    for (const Rect& r : inst.footprint.rectangles())
      pieces.push_back({Box{{r.xmin, r.ymin}, {r.xmax, r.ymax}}, {}});
    check_against_brute_force(inst, pieces);
  }
}

TEST(BruteForce, StarPolygonsN2) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    StarSettings st;
    st.max_vertices = 7;
    Instance inst;
    inst.footprint = Footprint(random_star_polygon(rng, {0, 0}, st));
    inst.com = inst.footprint.centroid() + Vec2{rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)};
    if (!inst.footprint.contains(inst.com)) inst.com = inst.footprint.centroid();
    for (int i = 0; i < 2; ++i)
      inst.robots.push_back({rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)});
    inst.spacing = 0.1;
    std::vector<Piece> pieces;
    for (const Ring& ring : inst.footprint.convex_decomposition()) {
      Box b{ring[0], ring[0]};
      for (Vec2 v : ring) {
        b.min = {std::min(b.min.x, v.x), std::min(b.min.y, v.y)};
        b.max = {std::max(b.max.x, v.x), std::max(b.max.y, v.y)};
      }
      pieces.push_back({b, ring});
    }
    check_against_brute_force(inst, pieces);
  }
}

TEST(BruteForce, PolygonWithAHoleAroundTheComN2) {
  // The CoM sits in the middle of a hole, so the relaxation wants both robots inside it and the
  // tiered hole disjunctions (outer pieces, hole-piece edges) have to do the work.
  for (int variant = 0; variant < 4; ++variant) {
    SCOPED_TRACE("variant " + std::to_string(variant));
    Rng rng(100 + variant);
    Ring outer, hole;
    for (int k = 0; k < 6; ++k)
      outer.push_back({0.3 * std::cos(k * M_PI / 3), 0.3 * std::sin(k * M_PI / 3)});
    const double r = 0.05 + 0.02 * variant;
    for (int k = 0; k < 5; ++k) {
      const double rad = r * (k % 2 ? 0.6 : 1.0);  // a non-convex (star) hole
      hole.push_back(
          {rad * std::cos(2 * k * M_PI / 5 + 0.3), rad * std::sin(2 * k * M_PI / 5 + 0.3)});
    }
    std::reverse(hole.begin(), hole.end());
    Instance inst;
    inst.footprint = Footprint(outer, {hole});
    inst.com = {0.001 * variant, -0.002};
    for (int i = 0; i < 2; ++i)
      inst.robots.push_back({rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)});
    inst.spacing = 0.05;
    std::vector<Piece> pieces;
    for (const Ring& ring : inst.footprint.convex_decomposition()) {
      Box b{ring[0], ring[0]};
      for (Vec2 v : ring) {
        b.min = {std::min(b.min.x, v.x), std::min(b.min.y, v.y)};
        b.max = {std::max(b.max.x, v.x), std::max(b.max.y, v.y)};
      }
      pieces.push_back({b, ring});
    }
    check_against_brute_force(inst, pieces);
  }
}

mpq_class to_q(const CGAL::Gmpzf& f) {
  const mpq_class q{mpz_class(f.man())};
  const mpz_class two_e = mpz_class(1) << static_cast<mp_bitcnt_t>(std::labs(f.exp()));
  return f.exp() >= 0 ? mpq_class(q * two_e) : mpq_class(q / two_e);
}

// Random boxed LPs with dyadic data (as every LP of the solver has: built from doubles by + - x),
// some rows scaled by 2^-50 (long exact decimals in the LP file): esolver's status and optimum
// equal CGAL's exact solver's, and its point satisfies every bound and row exactly.
TEST(ExactLp, EsolverMatchesCgalsExactSolver) {
  Rng rng(77);
  int optimal = 0, infeasible = 0;
  for (int t = 0; t < 60; ++t) {
    const int n = 2 + t % 5, m = 1 + (t / 5) % 4;
    auto dyadic = [&](int lo, int hi) {
      return static_cast<double>(lo + static_cast<int>(rng.uniform(0, 1) * (hi - lo + 1))) / 8;
    };
    detail::LpData<mpq_class> lp;
    Program prog(CGAL::SMALLER, true, 0, true, 0);
    lp.cols = n;
    for (int c = 0; c < n; ++c) {
      const double lo = dyadic(-16, 0), hi = lo + dyadic(0, 16), cost = dyadic(-8, 8);
      lp.col_lo.push_back(mpq_class(lo));
      lp.col_hi.push_back(mpq_class(hi));
      lp.col_cost.push_back(mpq_class(cost));
      prog.set_l(c, true, lo);
      prog.set_u(c, true, hi);
      prog.set_c(c, cost);
    }
    int row = 0;
    for (int r = 0; r < m; ++r) {
      const double scale = r == 1 && t % 3 == 0 ? std::ldexp(1.0, -50) : 1.0;
      std::vector<std::pair<int, mpq_class>> terms;
      std::vector<std::pair<int, double>> dterms;
      for (int c = 0; c < n; ++c) {
        const double a = dyadic(-4, 4) * scale;
        if (a == 0) continue;
        terms.push_back({c, mpq_class(a)});
        dterms.push_back({c, a});
      }
      const double rhs = dyadic(-8, 8) * scale, width = dyadic(0, 8) * scale;
      const int kind = (t + r) % 4;  // >=, <=, =, ranged
      lp.rows.push_back(terms);
      lp.row_lo.push_back(mpq_class(rhs));
      lp.row_hi.push_back(mpq_class(kind == 3 ? rhs + width : rhs));
      lp.row_lo_inf.push_back(kind == 1);
      lp.row_hi_inf.push_back(kind == 0);
      auto add = [&](CGAL::Comparison_result rel, double b) {
        for (const auto& [c, a] : dterms) prog.set_a(c, row, a);
        prog.set_r(row, rel);
        prog.set_b(row, b);
        ++row;
      };
      if (kind == 0 || kind == 3) add(CGAL::LARGER, rhs);
      if (kind == 1) add(CGAL::SMALLER, rhs);
      if (kind == 2) add(CGAL::EQUAL, rhs);
      if (kind == 3) add(CGAL::SMALLER, rhs + width);
    }
    const Solution ref = CGAL::solve_linear_program(prog, CGAL::Gmpzf());
    std::vector<mpq_class> x;
    const bool ok = detail::solve_exact_lp(lp, &x);
    ASSERT_EQ(ok, ref.is_optimal()) << "LP " << t;
    if (!ok) {
      ++infeasible;
      continue;
    }
    ++optimal;
    mpq_class obj = 0;
    for (int c = 0; c < n; ++c) {
      EXPECT_TRUE(x[c] >= lp.col_lo[c] && x[c] <= lp.col_hi[c]) << "LP " << t;
      obj += lp.col_cost[c] * x[c];
    }
    for (size_t r = 0; r < lp.rows.size(); ++r) {
      mpq_class v = 0;
      for (const auto& [c, a] : lp.rows[r]) v += a * x[c];
      EXPECT_TRUE(lp.row_lo_inf[r] || v >= lp.row_lo[r]) << "LP " << t << " row " << r;
      EXPECT_TRUE(lp.row_hi_inf[r] || v <= lp.row_hi[r]) << "LP " << t << " row " << r;
    }
    const auto value = ref.objective_value();
    EXPECT_EQ(obj * to_q(value.denominator()), to_q(value.numerator())) << "LP " << t;
  }
  EXPECT_GE(optimal, 20);
  EXPECT_GE(infeasible, 5);
}

}  // namespace
}  // namespace formbench::milp
