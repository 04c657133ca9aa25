// Brute force on tiny instances: every combination of region (rectangle or convex piece) per
// robot and spacing half-plane per pair is solved as an LP by CGAL's exact LP solver (an
// implementation independent of formbench's), and the best of them must equal the
// branch-and-bound optimum.
#include <gtest/gtest.h>

#include <algorithm>

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include "formbench/lib/generators.h"
#include "formbench/lib/random.h"
#include "formbench/milp/formation.h"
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

}  // namespace
}  // namespace formbench::milp
