// Issue 11's data-safety defects of the harness, end to end with real processes: two studies on
// one --out, resumed run records with impossible values.
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/test_util.h"

namespace formbench {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::temp_dir;

// Starts `formbench args` in the background; its exit code lands in tag.rc, stderr in tag.err.
void start_background(const std::string& dir, const std::string& tag, const std::string& args) {
  const std::string cmd = "( '" + std::string(FORMBENCH_BINARY) + "' " + args + " >'" + dir + "/" +
                          tag + ".out' 2>'" + dir + "/" + tag + ".err'; echo $? >'" + dir + "/" +
                          tag + ".rc.tmp'; mv '" + dir + "/" + tag + ".rc.tmp' '" + dir + "/" +
                          tag + ".rc' ) &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
}

int wait_rc(const std::string& dir, const std::string& tag) {
  const std::string rc = dir + "/" + tag + ".rc";
  for (int i = 0; i < 1200 && !fs::exists(rc); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return fs::exists(rc) ? std::stoi(read_text(rc)) : -1;
}

std::string study_args(const std::string& out, int seed) {
  return "table4 --methods start --n 3 --runs 30 --run-delay-ms 40 --seed " + std::to_string(seed) +
         " --out '" + out + "'";
}

// A second study on a --out whose study is running is refused (exit 2) before it writes
// anything, also with --resume (it used to run alongside and mix runs/).
TEST(StudyLock, ASecondStudyOnTheSameOutIsRefusedWhileTheFirstRuns) {
  const std::string d = temp_dir(), out = d + "/s";
  start_background(d, "a", study_args(out, 1));
  for (int i = 0; i < 400 && !fs::exists(out + "/study.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_TRUE(fs::exists(out + "/study.json"));
  const auto b = testing::run_formbench(study_args(out, 1) + " --resume");
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find("another formbench study is running"), std::string::npos) << b.err;
  EXPECT_EQ(wait_rc(d, "a"), 0) << read_text(d + "/a.err");
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

// Started at the same moment with different seeds: exactly one runs, the other is refused, and
// the directory holds the winner's study alone.
TEST(StudyLock, TwoStudiesStartedTogetherNeverMix) {
  const std::string d = temp_dir(), out = d + "/s";
  start_background(d, "a", study_args(out, 1));
  start_background(d, "b", study_args(out, 2));
  const int ra = wait_rc(d, "a"), rb = wait_rc(d, "b");
  ASSERT_TRUE((ra == 0 && rb == 2) || (ra == 2 && rb == 0))
      << ra << " " << rb << "\n"
      << read_text(d + "/a.err") << read_text(d + "/b.err");
  const int winner_seed = ra == 0 ? 1 : 2;
  const nlohmann::json study = nlohmann::json::parse(read_text(out + "/study.json"));
  EXPECT_EQ(study["settings"]["seed"], winner_seed);
  int runs = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs"))
    runs += e.path().extension() == ".json";
  EXPECT_EQ(runs, 30);
  // Every stored run is the winner's (a resume validates each against study.json's plan).
  const auto r = testing::run_formbench(study_args(out, winner_seed) + " --resume");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("30 resumed, 0 computed"), std::string::npos) << r.err;
}

// A hand-edited record is refused by --resume from the command line too: exit 2 naming the file.
TEST(ResumeCli, AnImpossibleRecordIsRefusedNamingItsFile) {
  const std::string d = temp_dir(), out = d + "/s";
  const std::string args = "table4 --methods start --n 3 --runs 4 --out '" + out + "'";
  ASSERT_EQ(testing::run_formbench(args).exit_code, 0);
  const std::string f = out + "/runs/00000002.json";
  nlohmann::json j = nlohmann::json::parse(read_text(f));
  j["s_load"] = 1e308;
  testing::write_text(f, j.dump());
  const auto r = testing::run_formbench(args + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(f + ": impossible run record"), std::string::npos) << r.err;
}

TEST(MessagesCli, AnUnknownSubcommandIsNamed) {
  auto r = testing::run_formbench("frobnicate --n 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.err;
  r = testing::run_formbench("render frob");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'frob' of render"), std::string::npos) << r.err;
  EXPECT_EQ(testing::run_formbench("scene --env E1 --n 3").exit_code, 0);
}

// render used to draw targets at 1e308 and trajectories of another robot count.
TEST(MessagesCli, RenderRefusesTargetsOutOfRangeAndTrajectoriesOfAnotherTeam) {
  const std::string d = temp_dir();
  ASSERT_EQ(testing::run_formbench("scene --env table4 --n 3 --seed 4 --out " + d + "/inst.json")
                .exit_code,
            0);
  testing::write_text(d + "/t.json", R"({"targets": [[1e308, 0.0], [0.01, 0.0], [0.0, 0.01]]})");
  auto r = testing::run_formbench("render formation --instance " + d + "/inst.json --targets " + d +
                                  "/t.json --out " + d + "/f.svg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d + "/t.json: coordinate out of range"), std::string::npos) << r.err;
  testing::write_text(d + "/tr.json", R"({"trajectories": [[[0,0],[0.1,0.1]], [[0.2,0]]]})");
  r = testing::run_formbench("render trajectory --instance " + d + "/inst.json --trajectory " + d +
                             "/tr.json --out " + d + "/t.svg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2 trajectories for 3 robots"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d + "/f.svg"));
  EXPECT_FALSE(fs::exists(d + "/t.svg"));
}

// MES when no run succeeded is undefined: it was printed as 0.
TEST(MessagesCli, EvalMesIsUndefinedWhenNothingSucceeded) {
  const std::string args =
      "eval --policy scripted:load-feedback --env E1 --n 3 --runs 2 --max-steps 1";
  auto r = testing::run_formbench(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("SR 0.00% MES – "), std::string::npos) << r.out;
  r = testing::run_formbench(args + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sr"], 0.0);
  EXPECT_TRUE(j["mes"].is_null()) << j.dump();
}

}  // namespace
}  // namespace formbench
