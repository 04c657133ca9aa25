// The study runner: seed derivation, plans and shards, run records against lib's load model,
// the method registry, determinism for any thread count, resume and merge at library level.
#include "formbench/bench/study.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include <gtest/gtest.h>

#include "formbench/bench/report.h"
#include "formbench/lib/error.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/random.h"
#include "tests/bench/test_helpers.h"
#include "tests/test_util.h"

namespace formbench::bench {
namespace {

using testing_helpers::centroid_shift_scorer;
using testing_helpers::fresh_test_dir;
using testing_helpers::read_file;
using testing_helpers::uniform_in_footprint;

StudySettings small_table4(std::vector<std::string> methods) {
  StudySettings s;
  s.kind = StudyKind::kTable4;
  s.methods = std::move(methods);
  s.ns = {3, 5};
  s.envs = {Env::kTable4};
  s.runs = 6;
  s.seed = 42;
  return s;
}

MethodRegistry test_registry() {
  MethodRegistry reg = builtin_registry();
  reg.register_method("uniform", uniform_in_footprint, {{"what", "test: uniform in footprint"}});
  return reg;
}

TEST(StudySeeds, SceneSeedIsTheDocumentedStreamChainAndSharedByMethods) {
  // Independent recomputation of the documented rule.
  const std::uint64_t a = Rng::stream(42, static_cast<std::uint64_t>(Env::kTable4)).bits();
  const std::uint64_t b = Rng::stream(a, 5).bits();
  EXPECT_EQ(derive_scene_seed(42, Env::kTable4, 5, 3), Rng::stream(b, 3).bits());

  const std::vector<RunSpec> plan = plan_study(small_table4({"start", "uniform"}));
  ASSERT_EQ(plan.size(), 2u * 2u * 6u);
  std::set<std::uint64_t> scene_seeds, method_seeds;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(plan[i].index, i);
    scene_seeds.insert(plan[i].scene_seed);
    method_seeds.insert(plan[i].method_seed);
    for (const RunSpec& o : plan)
      if (o.n == plan[i].n && o.run == plan[i].run) {
        EXPECT_EQ(o.scene_seed, plan[i].scene_seed);
      }
  }
  EXPECT_EQ(scene_seeds.size(), 2u * 6u);       // one per (N, run), shared by both methods
  EXPECT_EQ(method_seeds.size(), plan.size());  // never shared
}

TEST(StudyShards, ShardsPartitionThePlan) {
  const std::vector<RunSpec> plan = plan_study(small_table4({"start", "uniform"}));
  std::vector<int> owner(plan.size(), -1);
  for (int i = 0; i < 3; ++i)
    for (const RunSpec& r : shard_runs(plan, Shard{i, 3})) {
      EXPECT_EQ(owner[r.index], -1) << "run " << r.index << " in two shards";
      owner[r.index] = i;
    }
  for (int o : owner) EXPECT_NE(o, -1);
  EXPECT_EQ(parse_shard("2/5"), (Shard{2, 5}));
  for (const char* bad : {"5/5", "-1/2", "1", "a/b", "1/0", "1/2x"})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

TEST(StudyRecord, StartRecordMatchesTheLoadModelOnTheSceneStarts) {
  const MethodRegistry reg = test_registry();
  for (const RunSpec& spec : plan_study(small_table4({"start"}))) {
    const RunRecord r = run_one(spec, reg.resolve("start"), unscored_scorer(), true);
    const Scene scene = generate_scene(spec.env, spec.n, spec.scene_seed);
    const LoadResult lr = evaluate_loads(scene.footprint, scene.com, scene.starts);
    EXPECT_EQ(r.formation, scene.starts);
    EXPECT_EQ(r.num_inside, lr.num_inside);
    EXPECT_EQ(r.success, lr.success);
    EXPECT_EQ(r.strict_success, lr.strict_success);
    EXPECT_EQ(r.s_load, lr.s_load);
    EXPECT_EQ(r.max_load_diff, lr.max_load_diff);
    EXPECT_EQ(r.tau_s, success_threshold(spec.n, 0.15));
    EXPECT_EQ(r.score.status, "unscored");
    EXPECT_TRUE(std::isnan(r.score.l1_cost));
    EXPECT_EQ(r.success_step.has_value(), lr.success);  // the never-moving controller
  }
}

TEST(StudyRecord, JsonRoundTripIsExact) {
  const MethodRegistry reg = test_registry();
  const RunSpec spec = plan_study(small_table4({"uniform"}))[3];
  const RunRecord r = run_one(spec, reg.resolve("uniform"), centroid_shift_scorer(), true);
  const RunRecord back = record_from_json(record_to_json(r), "mem");
  EXPECT_EQ(back.formation, r.formation);
  EXPECT_EQ(back.score.optimal, r.score.optimal);
  EXPECT_EQ(runs_csv({back}), runs_csv({r}));
  EXPECT_EQ(record_to_json(back).dump(), record_to_json(r).dump());
  nlohmann::json broken = record_to_json(r);
  broken.erase("s_load");
  EXPECT_THROW(record_from_json(broken, "x.json"), InputError);
}

TEST(StudyRegistry, ResolvesPlugsInAndRefusesWithPlainMessages) {
  MethodRegistry reg = test_registry();
  reg.register_unavailable("ccvt", "needs the baselines module (not available yet)");
  reg.register_unavailable("policy:", "needs --policy rollouts (not available yet)");
  reg.register_family("scripted", [](const std::string& arg) {
    Method m;
    m.is_rollout = true;
    m.description = {{"controller", arg}};
    m.run = [](const RunSpec&, const Scene& s) {
      MethodOutcome o;
      o.formation = s.starts;
      o.rollout = true;
      return o;
    };
    return m;
  });
  EXPECT_EQ(reg.resolve("scripted:hold").name, "scripted:hold");
  EXPECT_EQ(reg.resolve("scripted:hold").description["controller"], "hold");
  try {
    reg.resolve("ccvt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not available yet"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reg.resolve("policy:w.st"), InputError);
  try {
    reg.resolve("nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("known: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("uniform"), std::string::npos) << e.what();
  }
}

TEST(StudyRecord, AMethodReturningTheWrongCountIsABug) {
  MethodRegistry reg;
  reg.register_method("short", [](const RunSpec&, const Scene& s) {
    return std::vector<Vec2>(s.starts.begin(), s.starts.end() - 1);
  });
  const RunSpec spec = plan_study(small_table4({"short"}))[0];
  EXPECT_THROW(run_one(spec, reg.resolve("short"), unscored_scorer(), false), std::logic_error);
}

TEST(StudyRun, SameRecordsForAnyThreadCountAndAggregatesMatchBruteForce) {
  const StudySettings s = small_table4({"start", "uniform"});
  const MethodRegistry reg = test_registry();
  std::string csv[3];
  const int jobs[3] = {1, 2, 5};
  for (int k = 0; k < 3; ++k) {
    ExecutionOptions ex;
    ex.jobs = jobs[k];
    ex.out_dir = fresh_test_dir("_j" + std::to_string(jobs[k]));
    const StudyResult r = run_study(s, reg, centroid_shift_scorer(), ex);
    ASSERT_TRUE(r.complete);
    EXPECT_EQ(r.executed, 24u);
    csv[k] = read_file(ex.out_dir + "/runs.csv");
    EXPECT_EQ(csv[k], runs_csv(r.records));
    if (k == 0) {
      // Aggregates recomputed here from the records, independently of summarize().
      for (const CellSummary& c : summarize(s, r.records)) {
        double sum = 0, sum2 = 0, l1 = 0;
        int count = 0, succ = 0, scored = 0;
        for (const RunRecord& x : r.records) {
          if (x.spec.method != c.method || x.spec.n != c.n) continue;
          ++count;
          sum += x.s_load;
          succ += x.success;
          if (x.score.status == "optimal") {
            ++scored;
            l1 += x.score.l1_cost;
          }
        }
        const double mean = sum / count;
        for (const RunRecord& x : r.records)
          if (x.spec.method == c.method && x.spec.n == c.n)
            sum2 += (x.s_load - mean) * (x.s_load - mean);
        EXPECT_EQ(c.runs, 6);
        EXPECT_NEAR(c.s_load.mean, mean, 1e-12);
        EXPECT_NEAR(c.s_load.std, std::sqrt(sum2 / count), 1e-12);
        EXPECT_DOUBLE_EQ(c.success_rate, static_cast<double>(succ) / count);
        EXPECT_EQ(c.l1.count, scored);
        if (scored > 0) {
          EXPECT_NEAR(c.l1.mean, l1 / scored, 1e-12);
        }
      }
      // The uniform method puts every robot inside: a real, non-trivial metric.
      for (const RunRecord& x : r.records)
        if (x.spec.method == "uniform") {
          EXPECT_TRUE(x.all_inside);
        }
    }
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_EQ(csv[0], csv[2]);
}

TEST(StudyRun, StopFlagKeepsFinishedRunsAndResumeCompletesThem) {
  const StudySettings s = small_table4({"start", "uniform"});
  const MethodRegistry reg = test_registry();
  ExecutionOptions full;
  full.out_dir = fresh_test_dir("_full");
  ASSERT_TRUE(run_study(s, reg, unscored_scorer(), full).complete);

  std::atomic<bool> stop{true};  // already set: nothing may start
  ExecutionOptions ex;
  ex.out_dir = fresh_test_dir("_cut");
  ex.stop = &stop;
  const StudyResult cut = run_study(s, reg, unscored_scorer(), ex);
  EXPECT_FALSE(cut.complete);
  EXPECT_EQ(cut.executed, 0u);
  EXPECT_FALSE(std::filesystem::exists(ex.out_dir + "/runs.csv"));

  // Without --resume an existing study is refused; with it, it completes.
  ex.stop = nullptr;
  EXPECT_THROW(run_study(s, reg, unscored_scorer(), ex), InputError);
  ex.resume = true;
  ex.jobs = 3;
  const StudyResult done = run_study(s, reg, unscored_scorer(), ex);
  EXPECT_TRUE(done.complete);
  for (const char* f : {"runs.csv", "table.md", "table.tex", "summary.json"})
    EXPECT_EQ(read_file(ex.out_dir + "/" + f), read_file(full.out_dir + "/" + f)) << f;

  // A second resume computes nothing; different settings are refused.
  EXPECT_EQ(run_study(s, reg, unscored_scorer(), ex).executed, 0u);
  StudySettings other = s;
  other.seed = 43;
  EXPECT_THROW(run_study(other, reg, unscored_scorer(), ex), InputError);
}

TEST(StudyRun, MergedShardsEqualTheUnshardedStudy) {
  StudySettings s = small_table4({"start", "uniform"});
  const MethodRegistry reg = test_registry();
  ExecutionOptions full;
  full.out_dir = fresh_test_dir("_full");
  ASSERT_TRUE(run_study(s, reg, centroid_shift_scorer(), full).complete);
  std::vector<std::string> dirs;
  for (int i = 0; i < 3; ++i) {
    s.shard = Shard{i, 3};
    ExecutionOptions ex;
    ex.out_dir = fresh_test_dir("_shard" + std::to_string(i));
    ASSERT_TRUE(run_study(s, reg, centroid_shift_scorer(), ex).complete);
    dirs.push_back(ex.out_dir);
  }
  const std::string merged = fresh_test_dir("_merged") + "/out";
  EXPECT_THROW(merge_shards(merged, {dirs[0], dirs[1]}), InputError);  // shard 2 missing
  EXPECT_THROW(merge_shards(merged, {dirs[0], dirs[0], dirs[1]}), InputError);
  merge_shards(merged, dirs);
  for (const char* f : {"runs.csv", "table.md", "table.tex", "summary.json", "study.json"})
    EXPECT_EQ(read_file(merged + "/" + f), read_file(full.out_dir + "/" + f)) << f;
  EXPECT_EQ(read_file(merged + "/figures/formation_uniform_table4_N5.svg"),
            read_file(full.out_dir + "/figures/formation_uniform_table4_N5.svg"));
}

TEST(StudySettingsJson, RoundTripAndValidation) {
  StudySettings s = small_table4({"start"});
  s.shard = Shard{1, 4};
  const StudySettings back = settings_from_json(settings_to_json(s), "mem");
  EXPECT_EQ(settings_to_json(back), settings_to_json(s));
  StudySettings bad = s;
  bad.ns = {3, 3};
  EXPECT_THROW(validate(bad), InputError);
  bad = s;
  bad.runs = 0;
  EXPECT_THROW(validate(bad), InputError);
  bad = s;
  bad.envs = {Env::kE1};
  EXPECT_THROW(validate(bad), InputError);  // table4 is the rectangle-union environment
  // A plan beyond 10^6 runs is refused before it is built (200 N x 10^6 runs: 2e8 specs).
  bad = s;
  bad.ns.clear();
  for (int n = 1; n <= 200; ++n) bad.ns.push_back(n);
  bad.runs = 1000000;
  EXPECT_THROW_MSG(validate(bad), InputError, "the study plans 200000000 runs");
  bad.runs = 5000;  // 200 x 5000 = 10^6: allowed
  EXPECT_NO_THROW(validate(bad));
}

TEST(StudyRun, Table3RequiresRollouts) {
  StudySettings s;
  s.kind = StudyKind::kTable3;
  s.methods = {"uniform"};
  s.ns = {3};
  s.envs = {Env::kE1};
  s.runs = 2;
  ExecutionOptions ex;
  ex.out_dir = fresh_test_dir();
  EXPECT_THROW(run_study(s, test_registry(), unscored_scorer(), ex), InputError);
  s.methods = {"start"};
  const StudyResult r = run_study(s, test_registry(), unscored_scorer(), ex);
  EXPECT_TRUE(r.complete);
  for (const RunRecord& x : r.records) EXPECT_TRUE(x.rollout);
}
}  // namespace
}  // namespace formbench::bench

namespace formbench::bench {
namespace {

// A real (simple) rollout built on lib: every robot walks in a straight line to the CoM plus
// its own offset from the team centroid, in max_steps/2 equal steps, and the load model is
// evaluated after every step; success_step is the first step where success holds.
MethodOutcome walk_to_balance(const RunSpec& spec, const Scene& scene) {
  Vec2 mean{0, 0};
  for (const Vec2& p : scene.starts) mean += p;
  mean = mean / static_cast<double>(scene.starts.size());
  std::vector<Vec2> goal;
  for (const Vec2& p : scene.starts) goal.push_back(scene.com + (p - mean) * 0.05);
  MethodOutcome out;
  out.rollout = true;
  out.trajectory.assign(scene.starts.size(), {});
  std::vector<Vec2> pos = scene.starts;
  const int k = spec.max_steps / 2;
  for (int step = 0; step <= spec.max_steps; ++step) {
    for (std::size_t i = 0; i < pos.size(); ++i) out.trajectory[i].push_back(pos[i]);
    if (evaluate_loads(scene.footprint, scene.com, pos).success) {
      out.success_step = step;
      break;
    }
    if (step == spec.max_steps) break;
    const double t = std::min(1.0, (step + 1.0) / k);
    for (std::size_t i = 0; i < pos.size(); ++i)
      pos[i] = scene.starts[i] + (goal[i] - scene.starts[i]) * t;
    out.steps = step + 1;
  }
  out.formation = pos;
  return out;
}

TEST(StudyRun, Table3AggregatesRolloutsAndKeepsRunZeroTrajectories) {
  StudySettings s;
  s.kind = StudyKind::kTable3;
  s.methods = {"scripted:walk"};
  s.ns = {3, 5};
  s.envs = {Env::kE1, Env::kE4};
  s.runs = 5;
  s.max_steps = 20;
  MethodRegistry reg = builtin_registry();
  reg.register_rollout("scripted:walk", walk_to_balance);
  ExecutionOptions ex;
  ex.jobs = 2;
  ex.out_dir = fresh_test_dir();
  const StudyResult r = run_study(s, reg, unscored_scorer(), ex);
  ASSERT_TRUE(r.complete);
  int reached_total = 0;
  for (const CellSummary& c : summarize(s, r.records)) {
    std::vector<double> steps;
    int reached = 0;
    for (const RunRecord& x : r.records) {
      if (x.spec.env != c.env || x.spec.n != c.n) continue;
      EXPECT_EQ(x.trajectory.empty(), x.spec.run != 0);  // kept for run 0 only
      if (x.success_step) {
        ++reached;
        steps.push_back(*x.success_step);
        EXPECT_TRUE(x.success);  // the final formation is the succeeding one
      }
    }
    reached_total += reached;
    EXPECT_DOUBLE_EQ(c.sr, reached / 5.0);
    if (reached > 0) {
      double sum = 0;
      for (double v : steps) sum += v;
      EXPECT_NEAR(c.mes.mean, sum / reached, 1e-12);
    }
    EXPECT_TRUE(std::filesystem::exists(ex.out_dir + "/figures/trajectory_scripted_walk_" +
                                        env_name(c.env) + "_N" + std::to_string(c.n) + ".svg"));
    EXPECT_TRUE(std::filesystem::exists(ex.out_dir + "/figures/scene_" + env_name(c.env) + "_N" +
                                        std::to_string(c.n) + ".svg"));
  }
  EXPECT_GT(reached_total, 0);  // walking to the CoM does balance some teams
  const nlohmann::json sum = nlohmann::json::parse(read_file(ex.out_dir + "/summary.json"));
  EXPECT_TRUE(sum["metrics"][0].contains("sr"));
  EXPECT_TRUE(sum["metrics"][0].contains("mes"));
}
}  // namespace
}  // namespace formbench::bench

namespace formbench::bench {
namespace {

TEST(StudyRun, ResumeRefusesACorruptOrForeignRunFile) {
  const StudySettings s = small_table4({"start"});
  ExecutionOptions ex;
  ex.out_dir = fresh_test_dir();
  ASSERT_TRUE(run_study(s, builtin_registry(), unscored_scorer(), ex).complete);
  ex.resume = true;
  const std::string f = ex.out_dir + "/runs/00000003.json";
  const std::string good = read_file(f);
  std::ofstream(f, std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 2);
  try {
    run_study(s, builtin_registry(), unscored_scorer(), ex);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("00000003.json"), std::string::npos) << e.what();
  }
  // Another run's record under this name does not belong to the plan.
  std::ofstream(f, std::ios::binary | std::ios::trunc)
      << read_file(ex.out_dir + "/runs/00000004.json");
  EXPECT_THROW(run_study(s, builtin_registry(), unscored_scorer(), ex), InputError);
}
// Inputs of fuzz/fuzz_study and fuzz/fuzz_run_record: a number beyond double range in study.json
// or a run file escaped as an internal error (nlohmann's out_of_range, exit 3), and a float
// where an integer belongs was cast (undefined behaviour for 1e300, silently truncated for 2.5).
TEST(StudyFiles, OutOfRangeAndNonIntegerNumbersAreInputErrors) {
  const std::string dir = fresh_test_dir();
  ExecutionOptions ex;
  ex.out_dir = dir;
  ASSERT_TRUE(
      run_study(small_table4({"start"}), builtin_registry(), unscored_scorer(), ex).complete);
  const nlohmann::json study = nlohmann::json::parse(read_file(dir + "/study.json"));
  const nlohmann::json run = nlohmann::json::parse(read_file(dir + "/runs/00000000.json"));
  // The file's JSON with one value replaced by raw text.
  const auto with = [](nlohmann::json& j, nlohmann::json* slot_in_copy, const std::string& raw) {
    *slot_in_copy = "@@";
    std::string text = j.dump();
    return text.replace(text.find("\"@@\""), 4, raw);
  };
  const auto expect_refused = [](const std::function<void()>& f, const std::string& file,
                                 const std::string& what) {
    try {
      f();
      ADD_FAILURE() << what << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  };
  for (const std::string& bad : std::vector<std::string>{"1e999", "1e300", "6.5", "-1e300"}) {
    nlohmann::json j = study;
    std::ofstream(dir + "/study.json", std::ios::trunc) << with(j, &j["settings"]["runs"], bad);
    expect_refused([&] { read_study_dir(dir); }, "study.json", "study runs " + bad);
  }
  std::ofstream(dir + "/study.json", std::ios::trunc) << study.dump(2);
  EXPECT_NO_THROW(read_study_dir(dir));
  for (const char* key : {"n", "run", "steps", "num_inside", "index", "scene_seed"}) {
    for (const std::string& bad : std::vector<std::string>{"1e999", "1e300", "2.5", "-1"}) {
      // -1 is out of range for the unsigned index and seed only (the others are ints).
      const bool unsigned_key = std::string(key) == "index" || std::string(key) == "scene_seed";
      if (bad == "-1" && !unsigned_key) continue;
      nlohmann::json j = run;
      const std::string path = dir + "/runs/00000000.json";
      std::ofstream(path, std::ios::trunc) << with(j, &j[key], bad);
      expect_refused([&] { read_run_record(path); }, "00000000.json", std::string(key) + " " + bad);
    }
  }
}

}  // namespace
}  // namespace formbench::bench

namespace formbench::bench {
namespace {

// --resume validates every stored record against the study's own scenes: hand-edited records
// with impossible values (they used to enter the tables) are refused, naming the file.
TEST(StudyRun, ResumeRefusesRecordsWithImpossibleValues) {
  const StudySettings s = small_table4({"start"});
  ExecutionOptions ex;
  ex.out_dir = fresh_test_dir();
  ASSERT_TRUE(run_study(s, builtin_registry(), centroid_shift_scorer(), ex).complete);
  ex.resume = true;
  const std::string f = ex.out_dir + "/runs/00000003.json";
  const nlohmann::json good = nlohmann::json::parse(read_file(f));
  struct Edit {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
  };
  const std::vector<Edit> edits = {
      {"negative L1", [](nlohmann::json& j) { j["score"]["l1_cost"] = -1.0; }},
      {"L1 below bound",
       [](nlohmann::json& j) {
         j["score"]["bound"] = 5.0;
         j["score"]["l1_cost"] = 1.0;
       }},
      {"S_load 1e308", [](nlohmann::json& j) { j["s_load"] = 1e308; }},
      {"S_load -0.5", [](nlohmann::json& j) { j["s_load"] = -0.5; }},
      {"S_load edited", [](nlohmann::json& j) { j["s_load"] = 0.123456; }},
      {"more inside than N", [](nlohmann::json& j) { j["num_inside"] = 99; }},
      {"success flipped", [](nlohmann::json& j) { j["success"] = !j["success"].get<bool>(); }},
      {"NaN max_load_diff", [](nlohmann::json& j) { j["max_load_diff"] = nullptr; }},
      {"formation of another size", [](nlohmann::json& j) { j["formation"].erase(0); }},
      {"unknown status", [](nlohmann::json& j) { j["score"]["status"] = "great"; }},
      {"negative time", [](nlohmann::json& j) { j["method_s"] = -3.0; }},
      {"wrong seed", [](nlohmann::json& j) { j["scene_seed"] = 7; }},
  };
  for (const Edit& e : edits) {
    nlohmann::json j = good;
    e.edit(j);
    std::ofstream(f, std::ios::binary | std::ios::trunc) << j.dump();
    try {
      run_study(s, builtin_registry(), centroid_shift_scorer(), ex);
      ADD_FAILURE() << e.what << ": accepted";
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find("00000003.json"), std::string::npos)
          << e.what << ": " << err.what();
    }
  }
  std::ofstream(f, std::ios::binary | std::ios::trunc) << good.dump();
  EXPECT_TRUE(run_study(s, builtin_registry(), centroid_shift_scorer(), ex).complete);
}

}  // namespace
}  // namespace formbench::bench
