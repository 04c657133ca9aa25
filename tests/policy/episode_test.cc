// Episodes and evaluations: determinism for any job count, the success protocol, the CLI.
#include "formbench/policy/episode.h"

#include <gtest/gtest.h>

#include "formbench/lib/error.h"
#include "formbench/policy/scripted.h"
#include "formbench/policy/tune.h"
#include "test_helpers.h"

namespace formbench::policy {
namespace {

using test_helpers::CommandResult;
using test_helpers::fixture_path_for_test;
using test_helpers::run_command_for_test;

TEST(Evaluate, TrajectoryHashesAreTheSameForOneAndTwoJobs) {
  const std::unique_ptr<Controller> actor =
      make_controller(fixture_path_for_test("actor_2x16_tanh_n3.safetensors"), true);
  const LoadFeedbackController scripted;
  EpisodeSettings s;
  s.max_steps = 60;
  s.batch_envs = 3;
  for (const Controller* c :
       {static_cast<const Controller*>(actor.get()), static_cast<const Controller*>(&scripted)}) {
    const EvaluationResult a = evaluate(Env::kE3, 3, 8, 11, *c, s, 1);
    const EvaluationResult b = evaluate(Env::kE3, 3, 8, 11, *c, s, 2);
    ASSERT_EQ(a.episodes.size(), 8u);
    for (size_t k = 0; k < 8; ++k) {
      EXPECT_EQ(a.episodes[k].trajectory_hash, b.episodes[k].trajectory_hash)
          << c->name() << " run " << k;
      EXPECT_EQ(a.episodes[k].seed, 11 + k);
    }
    EXPECT_EQ(a.sr, b.sr);
    EXPECT_EQ(a.mean_return, b.mean_return);
  }
}

TEST(Evaluate, SuccessStepIsTheFirstStepWhereTheLoadCriterionHolds) {
  const LoadFeedbackController c;
  EpisodeSettings s;
  s.max_steps = 400;
  s.record_trajectory = true;
  const EvaluationResult r = evaluate(Env::kE1, 5, 10, 0, c, s, 2);
  int successes = 0;
  for (const EpisodeResult& e : r.episodes) {
    const Scene sc = generate_scene(Env::kE1, 5, e.seed);
    ASSERT_EQ(e.trajectory.size(), static_cast<size_t>(e.steps) + 1);
    // Independent check with lib's load model over the recorded trajectory.
    int first = -1;
    for (size_t t = 1; t < e.trajectory.size() && first < 0; ++t)
      if (evaluate_loads(sc.footprint, sc.com, e.trajectory[t]).success)
        first = static_cast<int>(t);
    EXPECT_EQ(first, e.success_step) << "seed " << e.seed;
    if (e.success) {
      ++successes;
      EXPECT_EQ(e.steps, e.success_step);  // stop at success
      EXPECT_TRUE(e.final_loads.success);
    }
  }
  EXPECT_NEAR(r.sr, successes / 10.0, 1e-12);
  // The scripted reference policy solves a fair share of simple scenes.
  EXPECT_GE(successes, 7);
}

TEST(Evaluate, RejectsAPolicyBuiltForAnotherTeamSize) {
  const std::unique_ptr<Controller> actor =
      make_controller(fixture_path_for_test("actor_2x16_tanh_n3.safetensors"));
  EXPECT_THROW(evaluate(Env::kE1, 5, 2, 0, *actor, EpisodeSettings{}, 1), InputError);
  EXPECT_THROW(make_controller("scripted:nope"), InputError);
}

TEST(EvalCli, JsonReportIsIdenticalForOneAndTwoJobs) {
  const std::string base =
      std::string(FORMBENCH_BINARY) +
      " eval --policy scripted:load-feedback --env E2 --n 5 --runs 6 --max-steps 80 --format json";
  const CommandResult a = run_command_for_test(base + " --jobs 1");
  const CommandResult b = run_command_for_test(base + " --jobs 2");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  for (const char* k : {"sr", "mes", "runs", "mean_return", "collisions_per_episode", "episodes"})
    ASSERT_TRUE(ja.contains(k)) << k;
  EXPECT_EQ(ja["runs"], 6);
  ja.erase("wall_s");
  jb.erase("wall_s");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(ja["episodes"][0]["final_positions"].size(), 5u);
}

// `eval --gains FILE` runs scripted:load-feedback with those gains: the default gains written to
// a file give the same report as no --gains, changed gains other trajectories; with an actor,
// or with a bad gains file, it is bad input.
TEST(EvalCli, GainsFileSetsTheScriptedControllersGains) {
  const std::string dir = ::testing::TempDir();
  const std::string same = dir + "gains_same_" + std::to_string(::getpid()) + ".json";
  const std::string slow = dir + "gains_slow_" + std::to_string(::getpid()) + ".json";
  nlohmann::json g = gains_to_json(LoadFeedbackGains{});
  std::ofstream(same) << g.dump();
  g["k_enter"] = 0.3;
  std::ofstream(slow) << g.dump();
  const std::string base =
      std::string(FORMBENCH_BINARY) +
      " eval --policy scripted:load-feedback --env E1 --n 3 --runs 3 --max-steps 60 --format json";
  const CommandResult plain = run_command_for_test(base);
  const CommandResult with_same = run_command_for_test(base + " --gains " + same);
  const CommandResult with_slow = run_command_for_test(base + " --gains " + slow);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(with_same.exit_code, 0) << with_same.err;
  ASSERT_EQ(with_slow.exit_code, 0) << with_slow.err;
  nlohmann::json a = nlohmann::json::parse(plain.out), b = nlohmann::json::parse(with_same.out),
                 c = nlohmann::json::parse(with_slow.out);
  EXPECT_EQ(a["episodes"], b["episodes"]);
  for (size_t k = 0; k < 3; ++k)
    EXPECT_NE(a["episodes"][k]["trajectory_hash"], c["episodes"][k]["trajectory_hash"]) << k;
  CommandResult r = run_command_for_test(std::string(FORMBENCH_BINARY) + " eval --policy " +
                                         fixture_path_for_test("actor_2x16_tanh_n3.safetensors") +
                                         " --env E1 --n 3 --runs 1 --gains " + same);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--gains applies to scripted:load-feedback only"), std::string::npos)
      << r.err;
  std::ofstream(slow) << R"({"k_enter": "fast"})";
  r = run_command_for_test(base + " --gains " + slow);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(slow), std::string::npos) << r.err;
  std::remove(same.c_str());
  std::remove(slow.c_str());
}

TEST(EvalCli, BadInputExitsWith2) {
  CommandResult r = run_command_for_test(std::string(FORMBENCH_BINARY) +
                                         " eval --policy scripted:load-feedback --env E9 --n 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown environment"), std::string::npos) << r.err;
  r = run_command_for_test(std::string(FORMBENCH_BINARY) +
                           " eval --policy /nonexistent.safetensors --env E1 --n 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent.safetensors: cannot open file"), std::string::npos) << r.err;
  r = run_command_for_test(std::string(FORMBENCH_BINARY) + " eval --policy " +
                           fixture_path_for_test("actor_2x16_tanh_n3.safetensors") +
                           " --env E1 --n 4 --runs 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("N = 3"), std::string::npos) << r.err;
  // Two billion runs ended in std::bad_alloc, an "internal error" with exit code 3.
  r = run_command_for_test(std::string(FORMBENCH_BINARY) +
                           " eval --policy scripted:load-feedback --env E1 --n 3 --runs 2000000000"
                           " --max-steps 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--runs must lie in [1, 1000000]"), std::string::npos) << r.err;
}

TEST(Tune, NloptImprovesOrKeepsTheTrainingScoreWithinItsBudget) {
  TuneSettings s;
  s.envs = {Env::kE1};
  s.team_sizes = {3};
  s.runs = 2;
  s.max_evaluations = 4;
  s.episode.max_steps = 60;
  int calls = 0;
  const TuneResult r = tune_load_feedback(LoadFeedbackGains{}, s,
                                          [&](int, double, const LoadFeedbackGains&) { ++calls; });
  EXPECT_EQ(r.evaluations, 4);
  EXPECT_EQ(calls, 4);
  EXPECT_LE(r.best_score, r.initial_score);
  // The reported best is reproducible: its score recomputed from scratch is the same.
  EXPECT_DOUBLE_EQ(training_score(r.best, s, nullptr, nullptr), r.best_score);
  for (int i = 0; i < LoadFeedbackGains::kCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    EXPECT_GE(r.best.to_array()[k], LoadFeedbackGains::lower_bounds()[k] - 1e-12);
    EXPECT_LE(r.best.to_array()[k], LoadFeedbackGains::upper_bounds()[k] + 1e-12);
  }
}

// N = 0 or --jobs 0 made every evaluation throw inside NLopt's objective; the exception was
// taken for a stopping reason and tune printed "tuned in 0 evaluations" with exit code 0. And
// "--n 3abc" was read as 3.
TEST(TuneCli, BadTeamSizesAndJobsExitTwo) {
  for (const char* args : {" --n 0", " --n 3 --jobs 0", " --n 3abc", " --n 3,x"}) {
    const CommandResult r = run_command_for_test(std::string(FORMBENCH_BINARY) +
                                                 " tune --envs E1 --runs 1 --max-evals 1" + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
  }
  TuneSettings s;
  s.envs = {Env::kE1};
  s.team_sizes = {0};
  s.runs = 1;
  s.max_evaluations = 1;
  EXPECT_THROW_MSG(tune_load_feedback(LoadFeedbackGains{}, s, {}), InputError,
                   "--n must lie in [1, 200]");
}

TEST(TuneCli, RefusesEvaluationSeeds) {
  const CommandResult r =
      run_command_for_test(std::string(FORMBENCH_BINARY) + " tune --seed 0 --runs 1 --max-evals 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("disjoint from evaluation seeds"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace formbench::policy
