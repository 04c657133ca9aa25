// The scene and load subcommands end to end, and every kind of bad input the foundation owns.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/test_util.h"

namespace formbench {
namespace {

using testing::run_formbench;
using testing::temp_dir;
using testing::write_text;

struct BadCase {
  const char* name;
  const char* content;
  const char* message;  // must appear in the one-line error
};

TEST(Cli, BadInstancesExitTwoWithAMessageNamingTheProblem) {
  const std::string dir = temp_dir();
  const BadCase cases[] = {
      {"malformed", R"({"footprint": )", "malformed JSON"},
      {"not_object", R"([1, 2, 3])", "must be a JSON object"},
      {"missing_footprint", R"({"robots": [[0.5, 0.5]]})", "missing key \"footprint\""},
      {"missing_robots", R"({"footprint": {"rectangles": [[0,0,1,1]]}})", "missing key \"robots\""},
      {"nan", R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[NaN, 0.5]]})",
       "malformed JSON"},
      {"inf", R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[1e999, 0.5]]})",
       "not finite"},
      {"self_intersecting",
       R"({"footprint": {"polygon": {"outer": [[0,0],[1,1],[1,0],[0,1]]}}, "robots": [[0.5,0.5]]})",
       "self-intersecting"},
      {"hole_outside",
       R"({"footprint": {"polygon": {"outer": [[0,0],[1,0],[1,1],[0,1]], "holes": [[[2,2],[3,2],[3,3]]]}}, "robots": [[0.5,0.5]]})",
       "not strictly inside"},
      {"hole_crossing",
       R"({"footprint": {"polygon": {"outer": [[0,0],[1,0],[1,1],[0,1]], "holes": [[[0.5,0.5],[1.5,0.5],[0.5,0.7]]]}}, "robots": [[0.5,0.5]]})",
       "hole 0"},
      {"empty_robots", R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": []})",
       "\"robots\" is empty"},
      {"bad_point", R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5]]})",
       "robots[0] must be an [x, y] pair"},
      {"bad_rect", R"({"footprint": {"rectangles": [[0,0,1]]}, "robots": [[0.5,0.5]]})",
       "rectangles[0]"},
      {"both_kinds",
       R"({"footprint": {"rectangles": [[0,0,1,1]], "polygon": {"outer": []}}, "robots": [[0.5,0.5]]})",
       "exactly one of"},
      {"disconnected",
       R"({"footprint": {"rectangles": [[0,0,1,1],[3,3,4,4]]}, "robots": [[0.5,0.5]]})",
       "not connected"},
      {"huge_rectangle",
       R"({"footprint": {"rectangles": [[0,0,1e200,1e200]]}, "robots": [[0.5,0.5]]})",
       "rectangles[0] is out of range"},
      {"huge_robot",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[1e308, 1e308], [0.5, 0.5]]})",
       "robots[0][0] is out of range"},
      {"huge_com",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5, 0.5]], "com": [1e300, 1e300]})",
       "com[0] is out of range"},
      {"bad_com",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]], "com": "x"})",
       "com must be an [x, y] pair"},
  };
  for (const BadCase& c : cases) {
    const std::string path = dir + "/" + c.name + ".json";
    write_text(path, c.content);
    const auto r = run_formbench("load --instance '" + path + "' --format json");
    EXPECT_EQ(r.exit_code, 2) << c.name;
    EXPECT_TRUE(r.out.empty()) << c.name << ": " << r.out;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << c.name << " names the file: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": one line: " << r.err;
  }
  const auto missing = run_formbench("load --instance /nonexistent/file.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
  // A directory read as nothing and was reported as malformed JSON.
  const auto directory = run_formbench("load --instance '" + dir + "'");
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_NE(directory.err.find(dir + ": is a directory, not a file"), std::string::npos)
      << directory.err;
}

TEST(Cli, BadOptionsExitTwo) {
  auto r = run_formbench("scene --env E9 --n 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown environment 'E9'"), std::string::npos) << r.err;
  r = run_formbench("scene --env E1 --n 0");
  EXPECT_EQ(r.exit_code, 2);
  r = run_formbench("scene --env E1 --n abc");
  EXPECT_EQ(r.exit_code, 2);
  r = run_formbench("no-such-command");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, LoadReportsTheSpecKeys) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/i.json";
  // Three robots whose centroid is the CoM: equal loads, S_load = 2.
  write_text(path, R"({"footprint": {"rectangles": [[0,0,1,1],[0.5,0.5,2,1]]},
                       "com": [0.5, 0.5], "robots": [[0.2,0.3],[0.8,0.3],[0.5,0.9]]})");
  const auto r = run_formbench("load --instance '" + path + "' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"loads", "inside", "s_load", "tau_s", "max_load_diff", "success"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["s_load"].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(j["tau_s"].get<double>(), 1.6049, 1e-4);
  EXPECT_TRUE(j["success"].get<bool>());
  for (const auto& l : j["loads"]) EXPECT_NEAR(l.get<double>(), 1.0 / 3, 1e-9);
}

TEST(Cli, SceneIsByteIdenticalForASeedAndWritesSvg) {
  const std::string dir = temp_dir();
  for (const char* env : {"E1", "E2", "E3", "E4", "E5"}) {
    const std::string base = dir + "/" + env;
    const auto a = run_formbench(std::string("scene --env ") + env +
                                 " --n 5 --seed 9 --format json --svg '" + base + ".svg'");
    const auto b =
        run_formbench(std::string("scene --env ") + env + " --n 5 --seed 9 --format json");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(a.out, b.out);
    const auto j = nlohmann::json::parse(a.out);
    EXPECT_EQ(j["robots"].size(), 5u);
    EXPECT_EQ(j["env"], env);
    const std::string svg = testing::read_text(base + ".svg");
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    // The scene parses back as an instance: `load` accepts it.
    testing::write_text(base + ".json", a.out);
    EXPECT_EQ(run_formbench("load --instance '" + base + ".json'").exit_code, 0);
  }
}

}  // namespace
}  // namespace formbench
