// `formbench formation` end to end: the real binary on instance files.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "formbench/lib/geometry.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"

namespace formbench {
namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "formation_cli_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun run_cli(const std::string& args) {
  const std::string err_path = temp_path("stderr.txt");
  const std::string cmd = std::string(FORMBENCH_BINARY) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t got;
  while ((got = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), got);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_path);
  std::remove(err_path.c_str());
  return r;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

std::string table4_instance(int n, std::uint64_t seed) {
  return write_temp("t4_" + std::to_string(n) + "_" + std::to_string(seed) + ".json",
                    scene_to_json(generate_scene(Env::kTable4, n, seed)).dump());
}

TEST(FormationCli, JsonHasTargetsAndLoadMetrics) {
  const std::string inst_path = table4_instance(5, 3);
  const Instance inst = read_instance(inst_path);
  for (const char* method : {"random", "dud_em", "ccvt"}) {
    const CliRun r = run_cli(std::string("formation --method ") + method + " --instance " +
                             inst_path + " --seed 4 --format json");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);  // exactly one object
    ASSERT_TRUE(j.is_object());
    for (const char* key : {"targets", "loads", "inside", "s_load", "tau_s", "max_load_diff",
                            "success", "strict_success", "num_inside", "method", "seed"})
      EXPECT_TRUE(j.contains(key)) << method << " lacks " << key;
    EXPECT_EQ(j["method"], method);
    ASSERT_EQ(j["targets"].size(), 5u);
    // The printed metrics are those of the printed targets (recomputed here).
    std::vector<Vec2> t;
    for (const auto& p : j["targets"]) t.push_back({p[0].get<double>(), p[1].get<double>()});
    for (const Vec2& q : t) EXPECT_TRUE(inst.footprint.contains(q));
    const LoadResult lr = evaluate_loads(inst.footprint, inst.com, t);
    EXPECT_NEAR(j["s_load"].get<double>(), lr.s_load, 1e-9);
    EXPECT_EQ(j["success"].get<bool>(), lr.success);
  }
}

TEST(FormationCli, SameSeedSameOutput) {
  const std::string inst_path = table4_instance(3, 5);
  const std::string args = "formation --method ccvt --instance " + inst_path + " --format json";
  const CliRun a = run_cli(args + " --seed 9"), b = run_cli(args + " --seed 9"),
               c = run_cli(args + " --seed 10");
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
}

TEST(FormationCli, WritesTheComparisonFigure) {
  const std::string inst_path = table4_instance(5, 1);
  const std::string svg = temp_path("fig.svg");
  const CliRun r = run_cli("formation --method dud_em --instance " + inst_path + " --svg " + svg +
                           " --format json");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(svg);
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  for (const char* m : {"random", "dud_em", "ccvt"}) EXPECT_NE(text.find(m), std::string::npos);
  std::remove(svg.c_str());
}

TEST(FormationCli, TextOutputForPeople) {
  const CliRun r = run_cli("formation --method random --instance " + table4_instance(3, 2));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("S_load"), std::string::npos);
}

TEST(FormationCli, UnknownMethodExitsTwoWithAMessage) {
  const CliRun r =
      run_cli("formation --method simplex --instance " + table4_instance(3, 2) + " --format json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("unknown method 'simplex'"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(FormationCli, BadInstancesExitTwoNamingTheFile) {
  const std::string missing = temp_path("does_not_exist.json");
  const std::string malformed = write_temp("malformed.json", "{\"footprint\": ");
  const std::string com_outside = write_temp(
      "com_outside.json",
      R"({"footprint": {"rectangles": [[0,0,1,1]]}, "com": [3, 3], "robots": [[0.5, 0.5]]})");
  const std::string no_robots =
      write_temp("no_robots.json", R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": []})");
  for (const std::string& path : {missing, malformed, com_outside, no_robots}) {
    const CliRun r = run_cli("formation --method ccvt --instance " + path + " --format json");
    EXPECT_EQ(r.code, 2) << path << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << path;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliRun r = run_cli("formation --method ccvt");
  EXPECT_EQ(r.code, 2);
  // --svg also runs ccvt, whose error did not name the file nor say why a random formation
  // failed. A CoM on the edge of the hull passes the instance check (a mass on the boundary
  // has it) but no positive density has it.
  const std::string com_on_edge = write_temp(
      "com_on_edge.json",
      R"({"footprint": {"rectangles": [[0,0,1,1]]}, "com": [1, 0.5], "robots": [[0.5, 0.5]]})");
  const std::string svg = temp_path("com_outside.svg");
  const CliRun f = run_cli("formation --method random --instance " + com_on_edge + " --svg " + svg);
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(f.out.empty()) << f.out;
  EXPECT_NE(f.err.find(com_on_edge + ": --svg draws every baseline, and ccvt failed"),
            std::string::npos)
      << f.err;
  EXPECT_TRUE(slurp(svg).empty());
}

}  // namespace
}  // namespace formbench
