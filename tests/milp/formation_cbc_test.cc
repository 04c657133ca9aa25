// Differential test against CBC (Debian coinor-cbc), run for real on the exported MPS file:
// over 200 seeded instances across N = 3, 5, 10 (and a few 15, 20; rectangle unions and star
// polygons with cavities), both solvers prove optimality and agree within 1e-6; every
// formation passes the independent feasibility check, the exact check, and has S_load = 2.
#include <gtest/gtest.h>

#include "formbench/milp/cbc.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "tests/milp/feasibility_checker_test_helper.h"

namespace formbench::milp {
namespace {

void compare_with_cbc(InstanceShape shape, int n, int count, std::uint64_t first_seed) {
  for (int k = 0; k < count; ++k) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
    SCOPED_TRACE("shape " + std::to_string(static_cast<int>(shape)) + " N " + std::to_string(n) +
                 " seed " + std::to_string(seed));
    const Instance inst = benchmark_instance(shape, n, seed);
    const FormationResult r = closest_balanced_formation(inst);
    const CbcResult c = solve_with_cbc(inst, 120);
    ASSERT_TRUE(c.ran) << c.message;
    ASSERT_EQ(c.status, "optimal");
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    EXPECT_NEAR(r.objective, c.objective, 1e-6);
    EXPECT_TRUE(r.certified);
    EXPECT_EQ(testing::feasibility_problem(inst, r.targets), "");
    EXPECT_NEAR(testing::l1_cost(inst, r.targets), r.objective, 1e-9);
    EXPECT_EQ(exact_feasibility_violation(inst, r.exact_targets), "");
    EXPECT_NEAR(testing::s_load_of(inst, r.targets), 2.0, 1e-6);
    EXPECT_LE(r.bound, r.objective + 1e-12);
  }
}

TEST(FormationVsCbc, RectanglesN3) { compare_with_cbc(InstanceShape::kRectangles, 3, 95, 1000); }
TEST(FormationVsCbc, RectanglesN5) { compare_with_cbc(InstanceShape::kRectangles, 5, 65, 2000); }
TEST(FormationVsCbc, RectanglesN10) { compare_with_cbc(InstanceShape::kRectangles, 10, 30, 3000); }
TEST(FormationVsCbc, RectanglesN15) { compare_with_cbc(InstanceShape::kRectangles, 15, 2, 4000); }
TEST(FormationVsCbc, RectanglesN20) { compare_with_cbc(InstanceShape::kRectangles, 20, 1, 5000); }
TEST(FormationVsCbc, StarWithCavitiesN3) { compare_with_cbc(InstanceShape::kStar, 3, 6, 6000); }
TEST(FormationVsCbc, StarWithCavitiesN5) { compare_with_cbc(InstanceShape::kStar, 5, 3, 7000); }

}  // namespace
}  // namespace formbench::milp
