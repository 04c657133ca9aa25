#include "formbench/baselines/formation.h"

#include <gtest/gtest.h>

#include "baselines/test_helpers.h"
#include "formbench/lib/error.h"
#include "formbench/lib/scene.h"

namespace formbench::baselines {
namespace {

// Expects statement to throw InputError whose message contains needle.
#define EXPECT_INPUT_ERROR(statement, needle)                                       \
  do {                                                                              \
    try {                                                                           \
      statement;                                                                    \
      ADD_FAILURE() << "no InputError from " #statement;                            \
    } catch (const InputError& e) {                                                 \
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what(); \
    }                                                                               \
  } while (0)

TEST(Formation, ParsesMethodNames) {
  EXPECT_EQ(parse_method("random"), Method::kRandom);
  EXPECT_EQ(parse_method("dud_em"), Method::kDudEm);
  EXPECT_EQ(parse_method("CCVT"), Method::kCcvt);
  for (Method m : all_methods()) EXPECT_EQ(parse_method(method_name(m)), m);
  EXPECT_INPUT_ERROR(parse_method("milp"), "unknown method 'milp'");
  EXPECT_INPUT_ERROR(parse_method(""), "expected random, dud_em or ccvt");
}

TEST(Formation, EveryMethodGivesNFeasibleTargets) {
  // Feasible inputs for the MILP scorer: N finite points, each inside the footprint, on the
  // Table IV objects (N = 3, 5, 10 and the doubled object at 15, 20) and on E5's cavities.
  for (Env env : {Env::kTable4, Env::kE5})
    for (int n : {3, 5, 10, 15, 20})
      for (std::uint64_t seed = 0; seed < 2; ++seed) {
        const FormationProblem p = problem_from_scene(generate_scene(env, n, seed));
        for (Method m : all_methods()) {
          const std::vector<Vec2> f = make_formation(m, p);
          ASSERT_EQ(f.size(), static_cast<size_t>(n));
          for (const Vec2& q : f) {
            EXPECT_TRUE(is_finite(q));
            EXPECT_TRUE(p.footprint.contains(q))
                << method_name(m) << " " << env_name(env) << " n=" << n << " seed=" << seed;
          }
        }
      }
}

TEST(Formation, DeterministicAndSeedDependent) {
  FormationProblem p = problem_from_scene(generate_scene(Env::kTable4, 5, 3));
  for (Method m : all_methods()) {
    const std::vector<Vec2> a = make_formation(m, p);
    EXPECT_EQ(a, make_formation(m, p)) << method_name(m);
  }
  FormationProblem q = p;
  q.seed = p.seed + 1;
  EXPECT_NE(make_formation(Method::kRandom, p), make_formation(Method::kRandom, q));
  EXPECT_NE(make_formation(Method::kCcvt, p), make_formation(Method::kCcvt, q));
}

TEST(Formation, DudEmKeepsRobotOrderAndUsesTheStarts) {
  // DUD+EM moves each robot from its own start: reversing the starts permutes the result
  // only approximately, but robot i ends nearer its own start than a random robot on average.
  FormationProblem p = problem_from_scene(generate_scene(Env::kTable4, 10, 6));
  const std::vector<Vec2> f = make_formation(Method::kDudEm, p);
  double own = 0, other = 0;
  for (int i = 0; i < p.n; ++i) {
    own += distance(f[i], p.starts[i]);
    for (int j = 0; j < p.n; ++j) other += distance(f[j], p.starts[i]) / p.n;
  }
  EXPECT_LT(own, other);
  // Without starts, they are drawn from the seed: still a valid, deterministic formation.
  p.starts.clear();
  const std::vector<Vec2> g = make_formation(Method::kDudEm, p);
  EXPECT_EQ(g, make_formation(Method::kDudEm, p));
  for (const Vec2& q : g) EXPECT_TRUE(p.footprint.contains(q));
}

TEST(Formation, RejectsInvalidProblems) {
  FormationProblem p = problem_from_scene(generate_scene(Env::kTable4, 5, 1));
  FormationProblem bad = p;
  bad.n = 0;
  bad.starts.clear();
  EXPECT_INPUT_ERROR(make_formation(Method::kRandom, bad), "N must be at least 1");
  bad = p;
  bad.starts.pop_back();
  EXPECT_INPUT_ERROR(make_formation(Method::kDudEm, bad), "4 start positions for N = 5");
  bad = p;
  bad.com = {std::nan(""), 0};
  EXPECT_INPUT_ERROR(make_formation(Method::kCcvt, bad), "CoM is not finite");
  bad = p;
  bad.com = {5, 5};
  EXPECT_INPUT_ERROR(make_formation(Method::kCcvt, bad), "outside the footprint");
}

TEST(Formation, ReportsDiagnostics) {
  const FormationProblem p = problem_from_scene(generate_scene(Env::kTable4, 5, 2));
  const FormationReport d = run_formation(Method::kDudEm, p);
  const FormationReport c = run_formation(Method::kCcvt, p);
  auto get = [](const FormationReport& r, const std::string& k) {
    for (const auto& [name, v] : r.diagnostics)
      if (name == k) return v;
    return -1.0;
  };
  EXPECT_EQ(get(d, "unfinished"), 0.0);
  EXPECT_GE(get(d, "em_iterations"), 1.0);
  EXPECT_EQ(get(c, "stable"), 1.0);
  EXPECT_EQ(get(c, "samples"), 5.0 * 820);  // m = max(256, ceil(4096 / 5))
  EXPECT_EQ(make_formation(Method::kCcvt, p), c.positions);
}

}  // namespace
}  // namespace formbench::baselines
