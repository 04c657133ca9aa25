// Differential test against CBC (Debian coinor-cbc), run for real on the exported MPS file:
// over 200 seeded instances across N = 3, 5, 10 (and a few 15, 20; rectangle unions and star
// polygons with cavities), both solvers prove optimality and agree within 1e-6; every
// formation passes the independent feasibility check, the exact check, and has S_load = 2.
// A seed where CBC's default settings are wrong is checked separately below.
#include <gtest/gtest.h>

#include "formbench/lib/instance.h"
#include "formbench/lib/scene.h"
#include "formbench/milp/cbc.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "tests/milp/feasibility_checker_test_helper.h"

namespace formbench::milp {
namespace {

void compare_one(const Instance& inst) {
  {
    const FormationResult r = closest_balanced_formation(inst);
    CbcResult c = solve_with_cbc(inst, 120);
    ASSERT_TRUE(c.ran) << c.message;
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    // CBC 2.10.8's default preprocessing can return a suboptimal point as "optimal" (seed 3023
    // at N = 10: 0.51387574 against the certified 0.51386865). A CBC objective above formbench's
    // is re-checked with preprocessing off, which must then agree; one below it never passes.
    if (c.status == "optimal" && c.objective > r.objective + 1e-6)
      c = solve_with_cbc(inst, 120, "-preprocess off");
    ASSERT_EQ(c.status, "optimal");
    EXPECT_NEAR(r.objective, c.objective, 1e-6);
    EXPECT_TRUE(r.certified);
    EXPECT_EQ(testing::feasibility_problem(inst, r.targets), "");
    EXPECT_NEAR(testing::l1_cost(inst, r.targets), r.objective, 1e-9);
    EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
    EXPECT_NEAR(testing::s_load_of(inst, r.targets), 2.0, 1e-6);
    EXPECT_LE(r.bound, r.objective + 1e-12);
  }
}

void compare_with_cbc(InstanceShape shape, int n, int count, std::uint64_t first_seed) {
  for (int k = 0; k < count; ++k) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
    SCOPED_TRACE("shape " + std::to_string(static_cast<int>(shape)) + " N " + std::to_string(n) +
                 " seed " + std::to_string(seed));
    compare_one(benchmark_instance(shape, n, seed));
  }
}

TEST(FormationVsCbc, RectanglesN3) { compare_with_cbc(InstanceShape::kRectangles, 3, 110, 1000); }
TEST(FormationVsCbc, RectanglesN5) { compare_with_cbc(InstanceShape::kRectangles, 5, 65, 2000); }
TEST(FormationVsCbc, RectanglesN10) { compare_with_cbc(InstanceShape::kRectangles, 10, 25, 3000); }
TEST(FormationVsCbc, RectanglesN15) { compare_with_cbc(InstanceShape::kRectangles, 15, 2, 4000); }
TEST(FormationVsCbc, RectanglesN20) { compare_with_cbc(InstanceShape::kRectangles, 20, 1, 5000); }
TEST(FormationVsCbc, StarWithCavitiesN3) { compare_with_cbc(InstanceShape::kStar, 3, 6, 6000); }
TEST(FormationVsCbc, StarWithCavitiesN5) { compare_with_cbc(InstanceShape::kStar, 5, 3, 7000); }

// E1-E5 scenes from the robots' start positions (robots far outside F, general polygons:
// strong branching over region and spacing candidates), one per environment.
TEST(FormationVsCbc, SceneE1ToE5N6) {
  for (int e = 1; e <= 5; ++e) {
    SCOPED_TRACE("E" + std::to_string(e));
    compare_one(scene_instance(generate_scene(static_cast<Env>(e), 6, static_cast<unsigned>(e))));
  }
}

TEST(FormationVsCbc, CbcDefaultPreprocessingIsSuboptimalOnSeed3023) {
  // Documents the one disagreement seen: formbench's certified optimum is lower than what CBC
  // with default settings calls optimal, and CBC without preprocessing agrees with formbench.
  const Instance inst = benchmark_instance(InstanceShape::kRectangles, 10, 3023);
  const FormationResult r = closest_balanced_formation(inst);
  ASSERT_TRUE(r.certified);
  EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
  const CbcResult plain = solve_with_cbc(inst, 120),
                  nopre = solve_with_cbc(inst, 120, "-preprocess off");
  ASSERT_EQ(nopre.status, "optimal");
  EXPECT_NEAR(nopre.objective, r.objective, 1e-6);
  ASSERT_EQ(plain.status, "optimal");
  EXPECT_GE(plain.objective, r.objective - 1e-6);  // never below a certified optimum
}

}  // namespace
}  // namespace formbench::milp
