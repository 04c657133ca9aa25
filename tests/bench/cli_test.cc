// The harness's command line, end to end through the real formbench binary: every output
// file, --jobs independence, SIGINT/SIGTERM then --resume, shards then merge, compare's exit
// codes, render, and the plain refusals (exit 2).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formbench/policy/policy_file.h"
#include "formbench/policy/safetensors.h"
#include "tests/bench/test_helpers.h"

namespace {

namespace fs = std::filesystem;
using formbench::bench::testing_helpers::fresh_test_dir;
using formbench::bench::testing_helpers::read_file;
using nlohmann::json;

// Runs formbench with args (a shell fragment); stdout and stderr go to files in dir. Returns
// the exit code.
int formbench(const std::string& args, const std::string& dir, std::string* out = nullptr,
              std::string* err = nullptr) {
  const std::string o = dir + "/stdout.txt", e = dir + "/stderr.txt";
  const int rc =
      std::system((std::string(FORMBENCH_BINARY) + " " + args + " > " + o + " 2> " + e).c_str());
  if (out) *out = read_file(o);
  if (err) *err = read_file(e);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::size_t count_dashes(const std::string& svg) {
  std::size_t k = 0;
  for (std::size_t p = svg.find("stroke-dasharray"); p != std::string::npos;
       p = svg.find("stroke-dasharray", p + 1))
    ++k;
  return k;
}

const char* const kOutputs[] = {"runs.csv", "table.md", "table.tex", "summary.json"};

std::size_t run_files(const std::string& dir) {
  std::size_t k = 0;
  if (!fs::exists(dir + "/runs")) return 0;
  for (const auto& e : fs::directory_iterator(dir + "/runs"))
    if (e.path().extension() == ".json") ++k;
  return k;
}

void expect_same_outputs(const std::string& a, const std::string& b) {
  for (const char* f : kOutputs) {
    ASSERT_TRUE(fs::exists(a + "/" + f)) << a << "/" << f;
    ASSERT_TRUE(fs::exists(b + "/" + f)) << b << "/" << f;
    EXPECT_EQ(read_file(a + "/" + f), read_file(b + "/" + f)) << f;
  }
}

const std::string kSmall = "table4 --methods start --n 3,5 --runs 6 --seed 11";

TEST(BenchCli, SmallTable4WritesEveryFile) {
  const std::string d = fresh_test_dir();
  std::string out, err;
  ASSERT_EQ(formbench(kSmall + " --out " + d + "/t", d, &out, &err), 0);
  // stderr is not a terminal here: no progress lines, just the one-line report.
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;
  for (const char* f :
       {"runs.csv", "timings.csv", "table.md", "table.tex", "summary.json", "study.json",
        "figures/formation_start_table4_N3.svg", "figures/formation_start_table4_N5.svg"})
    EXPECT_TRUE(fs::exists(d + "/t/" + f)) << f;
  EXPECT_EQ(run_files(d + "/t"), 12u);
  EXPECT_EQ(out, read_file(d + "/t/table.md"));  // text mode prints the table
  const json s = json::parse(read_file(d + "/t/summary.json"));
  EXPECT_EQ(s["settings"]["runs"], 6);
  EXPECT_EQ(s["settings"]["seed"], 11);
  EXPECT_EQ(s["metrics"].size(), 2u);
  EXPECT_FALSE(s["git_revision"].get<std::string>().empty());
  // runs.csv: header + one row per run.
  const std::string csv = read_file(d + "/t/runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);

  std::string js;
  ASSERT_EQ(formbench(kSmall + " --out " + d + "/j --format json", d, &js), 0);
  EXPECT_EQ(json::parse(js)["metrics"].size(), 2u);  // exactly one JSON object on stdout
}

TEST(BenchCli, RunsCsvIsIdenticalForOneAndTwoJobs) {
  const std::string d = fresh_test_dir();
  const std::string study = "table3 --policy start --envs E1,E4,E5 --n 3,5 --runs 8 --seed 5";
  ASSERT_EQ(formbench(study + " --jobs 1 --out " + d + "/a", d), 0);
  ASSERT_EQ(formbench(study + " --jobs 2 --out " + d + "/b", d), 0);
  expect_same_outputs(d + "/a", d + "/b");
  ASSERT_EQ(formbench(kSmall + " --jobs 1 --out " + d + "/c", d), 0);
  ASSERT_EQ(formbench(kSmall + " --jobs 2 --out " + d + "/e", d), 0);
  expect_same_outputs(d + "/c", d + "/e");
}

// Starts formbench in the background, waits until at least `after` runs are saved, sends sig,
// and returns the child's exit code.
int interrupt_midway(const std::vector<std::string>& args, const std::string& out_dir,
                     std::size_t after, int sig) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string bin = FORMBENCH_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (run_files(out_dir) < after && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

void kill_and_resume(int sig) {
  const std::string d = fresh_test_dir();
  const std::string ref = d + "/ref", cut = d + "/cut";
  const std::string study = "table4 --methods start --n 3,5,10 --runs 10 --seed 3 --jobs 2";
  ASSERT_EQ(formbench(study + " --out " + ref, d), 0);

  const std::vector<std::string> args = {
      "table4", "--methods", "start",          "--n", "3,5,10", "--runs", "10", "--seed", "3",
      "--jobs", "2",         "--run-delay-ms", "40",  "--out",  cut};
  const int rc = interrupt_midway(args, cut, 4, sig);
  EXPECT_EQ(rc, 128 + sig);  // stopped cleanly by its handler, not killed
  const std::size_t saved = run_files(cut);
  EXPECT_GE(saved, 4u);
  EXPECT_LT(saved, 30u) << "the study finished before the signal: not an interruption";
  EXPECT_FALSE(fs::exists(cut + "/runs.csv"));  // no outputs from an incomplete study
  for (const auto& e : fs::directory_iterator(cut + "/runs"))
    EXPECT_EQ(e.path().extension(), ".json") << e.path();  // no half-written file

  std::string err;
  EXPECT_EQ(formbench(study + " --out " + cut, d, nullptr, &err), 2);  // needs --resume
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  ASSERT_EQ(formbench(study + " --resume --out " + cut, d, nullptr, &err), 0) << err;
  EXPECT_NE(err.find(std::to_string(saved) + " resumed"), std::string::npos) << err;
  expect_same_outputs(ref, cut);
}

TEST(BenchCli, SigtermMidwayThenResumeEqualsAnUninterruptedRun) { kill_and_resume(SIGTERM); }
TEST(BenchCli, SigintMidwayThenResumeEqualsAnUninterruptedRun) { kill_and_resume(SIGINT); }

TEST(BenchCli, ResumeWithDifferentSettingsIsRefused) {
  const std::string d = fresh_test_dir();
  ASSERT_EQ(formbench(kSmall + " --out " + d + "/t", d), 0);
  std::string err;
  EXPECT_EQ(
      formbench("table4 --methods start --n 3,5 --runs 6 --seed 12 --resume --out " + d + "/t", d,
                nullptr, &err),
      2);
  EXPECT_NE(err.find("settings.seed"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;  // one line
  // Only the thread count changes: resuming is fine (nothing left to do).
  EXPECT_EQ(formbench(kSmall + " --jobs 2 --resume --out " + d + "/t", d), 0);
}

TEST(BenchCli, TwoShardsMergedEqualTheUnshardedRun) {
  const std::string d = fresh_test_dir();
  ASSERT_EQ(formbench(kSmall + " --out " + d + "/all", d), 0);
  ASSERT_EQ(formbench(kSmall + " --shard 0/2 --out " + d + "/s0", d), 0);
  ASSERT_EQ(formbench(kSmall + " --shard 1/2 --jobs 2 --out " + d + "/s1", d), 0);
  EXPECT_EQ(run_files(d + "/s0") + run_files(d + "/s1"), 12u);
  std::string err;
  EXPECT_EQ(formbench("merge --out " + d + "/bad " + d + "/s0", d, nullptr, &err), 2);
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  ASSERT_EQ(formbench("merge --out " + d + "/m " + d + "/s1 " + d + "/s0", d), 0);
  expect_same_outputs(d + "/all", d + "/m");
  EXPECT_EQ(read_file(d + "/all/study.json"), read_file(d + "/m/study.json"));
  // The merged directory is a complete study: --resume finds nothing to do.
  EXPECT_EQ(formbench(kSmall + " --resume --out " + d + "/m", d, nullptr, &err), 0);
  EXPECT_NE(err.find("12 resumed"), std::string::npos) << err;
  // Shards of different studies do not merge.
  ASSERT_EQ(
      formbench("table4 --methods start --n 3,5 --runs 6 --seed 99 --shard 1/2 --out " + d + "/o1",
                d),
      0);
  EXPECT_EQ(formbench("merge --out " + d + "/m2 " + d + "/s0 " + d + "/o1", d), 2);
}

TEST(BenchCli, CompareExitCodes) {
  const std::string d = fresh_test_dir();
  ASSERT_EQ(formbench(kSmall + " --out " + d + "/a", d), 0);
  ASSERT_EQ(formbench(kSmall + " --jobs 2 --out " + d + "/b", d), 0);
  const std::string a = d + "/a/summary.json";
  std::string out;
  EXPECT_EQ(formbench("compare --baseline " + a + " --current " + d + "/b/summary.json", d, &out),
            0);
  EXPECT_NE(out.find("OK"), std::string::npos) << out;

  json moved = json::parse(read_file(a));
  moved["metrics"][1]["inside_rate"] = moved["metrics"][1]["inside_rate"].get<double>() + 0.25;
  write(d + "/moved.json", moved.dump(2));
  EXPECT_EQ(formbench("compare --baseline " + a + " --current " + d + "/moved.json", d, &out), 1);
  EXPECT_NE(out.find("start/table4/N=5/inside_rate"), std::string::npos) << out;
  std::string js;
  EXPECT_EQ(formbench("compare --baseline " + a + " --current " + d + "/moved.json --format json",
                      d, &js),
            1);
  EXPECT_EQ(json::parse(js)["failed"].size(), 1u);

  write(d + "/loose.json", R"({"metrics": {"inside_rate": {"abs": 0.3}}})");
  EXPECT_EQ(formbench("compare --baseline " + a + " --current " + d + "/moved.json --tolerances " +
                          d + "/loose.json",
                      d),
            0);

  std::string err;
  write(d + "/truncated.json", read_file(a).substr(0, 100));
  EXPECT_EQ(formbench("compare --baseline " + a + " --current " + d + "/truncated.json", d, nullptr,
                      &err),
            2);
  EXPECT_NE(err.find("truncated.json"), std::string::npos) << err;
  write(d + "/nometrics.json", R"({"kind": "table4"})");
  EXPECT_EQ(formbench("compare --baseline " + d + "/nometrics.json --current " + a, d), 2);
  write(d + "/badtol.json", R"({"metrics": {"inside_rate": {"abs": -1}}})");
  EXPECT_EQ(
      formbench(
          "compare --baseline " + a + " --current " + a + " --tolerances " + d + "/badtol.json", d),
      2);
  EXPECT_EQ(formbench("compare --baseline " + d + "/absent.json --current " + a, d), 2);
}

TEST(BenchCli, PlainRefusalsExitTwo) {
  const std::string d = fresh_test_dir();
  std::string err;
  EXPECT_EQ(formbench("table3 --policy weights.st --out " + d + "/p", d, nullptr, &err), 2);
  EXPECT_NE(err.find("weights.st: cannot open file"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d + "/p"));  // no partial output
  EXPECT_EQ(formbench("table4 --methods nope --out " + d + "/u", d, nullptr, &err), 2);
  EXPECT_NE(err.find("unknown method 'nope'"), std::string::npos) << err;
  EXPECT_EQ(formbench(kSmall + " --shard 2/2 --out " + d + "/s", d, nullptr, &err), 2);
  EXPECT_EQ(formbench(kSmall + " --runs 0 --out " + d + "/r", d), 2);
  EXPECT_EQ(formbench("table3 --policy start --envs E9 --out " + d + "/e", d), 2);
  // A policy built for N = 3 fails at the first N = 5 run, after the study directory was made;
  // it was left behind with study.json and an empty runs/.
  const std::string weights =
      std::string(FORMBENCH_SOURCE_DIR) + "/tests/policy/fixtures/actor_2x16_tanh_n3.safetensors";
  EXPECT_EQ(formbench("table3 --policy " + weights + " --n 5 --envs E1 --runs 1 --out " + d + "/w",
                      d, nullptr, &err),
            2);
  EXPECT_NE(err.find("built for N = 3"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d + "/w"));
}

// CLI11 wrapped "--seed -1" to 2^64 - 1 and saturated seeds beyond 2^64 - 1, so distinct
// seeds on the command line silently ran the same scenes.
TEST(BenchCli, SeedsOutsideUnsigned64BitsAreRefused) {
  const std::string d = fresh_test_dir();
  std::string out, err;
  for (const char* seed : {"-1", "18446744073709551616", "1e3"}) {
    EXPECT_EQ(
        formbench(std::string("scene --env E1 --n 3 --format json --seed ") + seed, d, &out, &err),
        2)
        << seed;
    EXPECT_TRUE(out.empty()) << seed << ": " << out;
    EXPECT_NE(err.find("--seed"), std::string::npos) << err;
  }
  EXPECT_EQ(formbench(kSmall + " --seed -1 --out " + d + "/neg", d), 2);
  EXPECT_FALSE(fs::exists(d + "/neg"));
  EXPECT_EQ(formbench("eval --policy scripted:load-feedback --env E1 --n 3 --runs 1 --seed -1", d),
            2);
  ASSERT_EQ(formbench("scene --env E1 --n 3 --format json --seed 18446744073709551615", d, &out),
            0);
  EXPECT_EQ(json::parse(out)["seed"].get<std::uint64_t>(), 18446744073709551615ull);
}

TEST(BenchCli, RenderWritesSvgFigures) {
  const std::string d = fresh_test_dir();
  ASSERT_EQ(formbench("render scene --env E5 --n 5 --seed 2 --out " + d + "/e5.svg", d), 0);
  EXPECT_NE(read_file(d + "/e5.svg").find("<svg"), std::string::npos);
  ASSERT_EQ(formbench("scene --env table4 --n 3 --seed 4 --out " + d + "/inst.json", d), 0);
  write(d + "/targets.json", R"({"targets": [[0.0, 0.0], [0.01, 0.0], [0.0, 0.01]]})");
  ASSERT_EQ(formbench("render formation --instance " + d + "/inst.json --targets " + d +
                          "/targets.json --out " + d + "/f.svg",
                      d),
            0);
  EXPECT_EQ(count_dashes(read_file(d + "/f.svg")), 6u);
  write(d + "/traj.json", R"({"trajectories": [[[0,0],[0.1,0.1]], [[0.2,0],[0.3,0]], []]})");
  ASSERT_EQ(formbench("render trajectory --instance " + d + "/inst.json --trajectory " + d +
                          "/traj.json --out " + d + "/t.svg",
                      d),
            0);
  write(d + "/targets_bad.json", R"({"targets": [[0.0, 0.0]]})");
  EXPECT_EQ(formbench("render formation --instance " + d + "/inst.json --targets " + d +
                          "/targets_bad.json --out " + d + "/g.svg",
                      d),
            2);
  EXPECT_FALSE(fs::exists(d + "/g.svg"));
  ASSERT_EQ(formbench(kSmall + " --out " + d + "/study", d), 0);
  ASSERT_EQ(formbench("render run --study " + d + "/study --index 7 --out " + d + "/r.svg", d), 0);
  EXPECT_NE(read_file(d + "/r.svg").find("Start, table4, N=5, run 1"), std::string::npos);
  EXPECT_EQ(formbench("render run --study " + d + "/study --index 99 --out " + d + "/x.svg", d), 2);
}

}  // namespace

namespace {

json summary_of(const std::string& dir) { return json::parse(read_file(dir + "/summary.json")); }
json run_record(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "/runs/%08d.json", index);
  return json::parse(read_file(dir + name));
}

// table3/table4 ran every policy on the default physics whatever its weights file said (eval
// honoured it): a file with dt 0.05 and drag 0.5 gave runs identical to the defaults, and
// summary.json recorded dt 0.1. Now each method runs, and is recorded, on its own physics.
TEST(BenchCli, Table3AndTable4RunEachPolicyOnItsOwnPhysics) {
  using namespace formbench::policy;
  const std::string d = fresh_test_dir();
  const std::string orig =
      std::string(FORMBENCH_SOURCE_DIR) + "/tests/policy/fixtures/actor_2x16_tanh_n3.safetensors";
  LoadedPolicy p = load_policy(orig);
  p.meta.physics.dt = 0.05;
  p.meta.physics.drag = 0.5;
  const std::string slow = d + "/slow.safetensors";
  write(slow, serialize_safetensors(policy_to_safetensors(p.actor, p.meta)));
  const std::string args = " --envs E1 --n 3 --runs 2 --max-steps 30 --seed 3";
  ASSERT_EQ(formbench("table3 --policy " + orig + args + " --out " + d + "/a", d), 0);
  ASSERT_EQ(formbench("table3 --policy " + slow + args + " --out " + d + "/b", d), 0);
  const json a = summary_of(d + "/a"), b = summary_of(d + "/b");
  EXPECT_EQ(a["physics"]["policy:" + orig]["dt"], 0.1);
  EXPECT_EQ(b["physics"]["policy:" + slow]["dt"], 0.05);
  EXPECT_EQ(b["physics"]["policy:" + slow]["drag"], 0.5);
  EXPECT_EQ(b["methods"]["policy:" + slow]["description"]["physics"]["dt"], 0.05);
  EXPECT_NE(run_record(d + "/a", 0)["formation"], run_record(d + "/b", 0)["formation"]);
  // Table IV likewise; the scripted controller records the defaults beside it.
  ASSERT_EQ(formbench("table4 --methods policy:" + slow +
                          ",scripted:load-feedback --n 3 --runs 1 --seed 3 --out " + d + "/t4",
                      d),
            0);
  const json t4 = summary_of(d + "/t4");
  EXPECT_EQ(t4["physics"]["policy:" + slow]["dt"], 0.05);
  EXPECT_EQ(t4["physics"]["scripted:load-feedback"]["dt"], 0.1);
  EXPECT_EQ(t4["physics"]["scripted:load-feedback"]["line_min_dist"], 4 / 6e2);
}

// --no-stop runs every rollout to the step limit and scores the last step; SR (success at some
// step) is unchanged, the sustained rate (success at the last step) is reported beside it.
TEST(BenchCli, NoStopRunsToTheLimitAndReportsTheSustainedRate) {
  const std::string d = fresh_test_dir();
  const std::string args =
      " --policy scripted:load-feedback --envs E1,E2 --n 3 --runs 4 --max-steps 120 --seed 2";
  ASSERT_EQ(formbench("table3" + args + " --out " + d + "/stop", d), 0);
  ASSERT_EQ(formbench("table3" + args + " --no-stop --out " + d + "/all", d), 0);
  const json stop = summary_of(d + "/stop"), all = summary_of(d + "/all");
  EXPECT_FALSE(stop["settings"].contains("stop_at_success"));  // defaults keep old settings
  EXPECT_EQ(stop["protocol"]["stop_at_success"], true);
  EXPECT_EQ(all["settings"]["stop_at_success"], false);
  EXPECT_EQ(all["protocol"]["stop_at_success"], false);
  ASSERT_EQ(stop["metrics"].size(), all["metrics"].size());
  double reached = 0;
  for (std::size_t k = 0; k < all["metrics"].size(); ++k) {
    const json &s = stop["metrics"][k], &a = all["metrics"][k];
    EXPECT_EQ(s["sr"], a["sr"]);
    EXPECT_EQ(s["mes"], a["mes"]);
    EXPECT_EQ(s["sustained_sr"], s["sr"]);  // stopped at success: the scored step succeeds
    EXPECT_LE(a["sustained_sr"].get<double>(), a["sr"].get<double>());
    reached += a["sr"].get<double>();
  }
  EXPECT_GT(reached, 0);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(run_record(d + "/all", i)["steps"], 120) << i;
  EXPECT_NE(read_file(d + "/all/table.md").find("Sustained success"), std::string::npos);
  EXPECT_NE(read_file(d + "/all/table.md").find("no stop at success"), std::string::npos);
  // Resuming with the other protocol is refused.
  EXPECT_EQ(formbench("table3" + args + " --resume --out " + d + "/stop --no-stop", d), 2);
}

// Table IV's protocol knobs: recorded in summary.json (settings keep their old form at the
// defaults), and they change the scenes; out-of-range values are refused without output.
TEST(BenchCli, Table4ProtocolKnobsAreRecordedAndChangeTheScenes) {
  const std::string d = fresh_test_dir();
  const std::string args = "table4 --methods start --n 3,5 --runs 3 --seed 4";
  ASSERT_EQ(formbench(args + " --out " + d + "/base", d), 0);
  ASSERT_EQ(formbench(args + " --object-scale 2 --com-shift-scale 0.5 --out " + d + "/big", d), 0);
  ASSERT_EQ(formbench(args + " --random-object-pose --out " + d + "/pose", d), 0);
  const json base = summary_of(d + "/base"), big = summary_of(d + "/big"),
             pose = summary_of(d + "/pose");
  EXPECT_EQ(base["protocol"], json({{"stop_at_success", true},
                                    {"object_scale", 1.0},
                                    {"com_shift_scale", 1.0},
                                    {"random_object_pose", false}}));
  EXPECT_EQ(big["protocol"]["object_scale"], 2.0);
  EXPECT_EQ(big["settings"]["com_shift_scale"], 0.5);
  EXPECT_EQ(pose["protocol"]["random_object_pose"], true);
  // Same start positions (the scene seed and the start draw do not depend on the object), other
  // objects: the share of start positions inside differs somewhere.
  EXPECT_NE(read_file(d + "/base/runs.csv"), read_file(d + "/big/runs.csv"));
  EXPECT_NE(read_file(d + "/base/runs.csv"), read_file(d + "/pose/runs.csv"));
  std::string err;
  EXPECT_EQ(formbench(args + " --object-scale 0 --out " + d + "/zero", d, nullptr, &err), 2);
  EXPECT_NE(err.find("--object-scale"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d + "/zero"));
}

}  // namespace
