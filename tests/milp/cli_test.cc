// `formbench optimal` end to end: the JSON keys of SPEC §7, infeasible as a status (exit 0),
// malformed input and bad options as exit 2 with a message, and the exported LP and MPS files
// solved by the real CBC to the same objective.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>

#include "formbench/lib/generators.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/random.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "formbench/milp/targets_check.h"
#include "tests/test_util.h"

namespace formbench {
namespace {

using testing::run_formbench;
using testing::temp_dir;
using testing::write_text;

double cbc_objective(const std::string& file) {
  const std::string sol = file + ".sol";
  const std::string cmd = "cbc '" + file + "' -ratioGap 0 -allowableGap 1e-9 -solve -solu '" + sol +
                          "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return NAN;
  std::ifstream in(sol);
  std::string line;
  std::getline(in, line);
  const size_t pos = line.find("objective value");
  return pos == std::string::npos ? NAN : std::atof(line.c_str() + pos + 15);
}

TEST(OptimalCli, JsonHasTheSpecKeysAndExportsAgreeWithCbc) {
  const std::string dir = temp_dir();
  const Instance inst = milp::benchmark_instance(milp::InstanceShape::kRectangles, 5, 42);
  write_text(dir + "/i.json", instance_to_json(inst).dump());
  const auto r =
      run_formbench("optimal --instance '" + dir + "/i.json' --format json --export-lp '" + dir +
                    "/m.lp' --export-mps '" + dir + "/m.mps'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"status", "objective", "bound", "targets", "nodes", "time_s", "certified",
                        "gap", "lp_iterations", "exact_targets"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["targets"].size(), 5u);
  EXPECT_NEAR(j["s_load"].get<double>(), 2.0, 1e-6);
  const double obj = j["objective"].get<double>();
  EXPECT_NEAR(cbc_objective(dir + "/m.lp"), obj, 1e-6);
  EXPECT_NEAR(cbc_objective(dir + "/m.mps"), obj, 1e-6);
}

TEST(OptimalCli, InfeasibleIsAStatusNotAnError) {
  const std::string dir = temp_dir();
  write_text(dir + "/inf.json",
             R"({"footprint": {"rectangles": [[0,0,0.4,0.4]]}, "robots": [[0.1,0.1],[0.3,0.3]],
                 "spacing": 0.5})");
  const auto r = run_formbench("optimal --instance '" + dir + "/inf.json' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_TRUE(j["objective"].is_null());
  EXPECT_TRUE(j["targets"].empty());
  EXPECT_EQ(j["certified"], true);
}

TEST(OptimalCli, BadInputExitsTwoWithAOneLineMessage) {
  const std::string dir = temp_dir();
  write_text(dir + "/bad.json",
             R"({"footprint": {"rectangles": [[0,0,1]]}, "robots": [[0.5,0.5]]})");
  auto r = run_formbench("optimal --instance '" + dir + "/bad.json' --format json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  r = run_formbench("optimal --instance '" + dir + "/missing.json'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos);
  write_text(dir + "/ok.json",
             R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]]})");
  r = run_formbench("optimal --instance '" + dir + "/ok.json' --time-limit -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("time-limit"), std::string::npos) << r.err;
  r = run_formbench("optimal --instance '" + dir + "/ok.json' --export-lp /nonexistent/dir/m.lp");
  EXPECT_EQ(r.exit_code, 2);
}

// Issue 11: `optimal --time-limit 1` on a 20,000-vertex star polygon ran 61 s (over 300 s under
// load on the code before this test) with time_s 0.128: the convex decomposition (cubic
// Hertel-Mehlhorn merging), the exact certificate (rational arithmetic over every edge) and the
// reading of the file were outside the limit. Now the command returns within the limit plus the
// time the reading and decomposition take, and time_s is its wall time.
TEST(OptimalCli, TimeLimitCoversAHugePolygon) {
  const std::string dir = temp_dir();
  Rng rng(3);
  Instance inst;
  inst.footprint = Footprint(star_polygon(rng, {0, 0}, 2.0, 20000, 0.5));
  for (int i = 0; i < 20; ++i) inst.robots.push_back({-1.5 + 3.0 * i / 19, 1.6});
  inst.spacing = 0.1;
  inst.com = inst.footprint.centroid();
  write_text(dir + "/star.json", instance_to_json(inst).dump());
  const double limit = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_formbench("optimal --instance '" + dir + "/star.json' --format json " +
                               "--time-limit " + std::to_string(limit));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double time_s = j["time_s"].get<double>();
  // Reading, checking and decomposing the polygon are not interruptible: 0.2 s in Release, 9.7 s
  // wall in the -O1 ASan + UBSan build at a load average of 4.4 (before the fix: over 300 s).
#if defined(__SANITIZE_ADDRESS__)
  const double margin = 40.0;
#else
  const double margin = 8.0;
#endif
  EXPECT_LT(wall, limit + margin) << j["status"];
  EXPECT_LE(time_s, wall);
  EXPECT_GT(time_s, wall - 2.0) << "time_s " << time_s << " s of a " << wall << " s run";
  if (j["status"] == "time_limit") {
    EXPECT_GE(time_s, limit);
  }
}

TEST(OptimalCli, TextFormatAndBenchCommandRun) {
  const std::string dir = temp_dir();
  write_text(dir + "/ok.json",
             R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5],[0.9,0.9]]})");
  auto r = run_formbench("optimal --instance '" + dir + "/ok.json'");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("status optimal"), std::string::npos);
  r = run_formbench("bench-milp --n 3 --instances 2 --shapes rect --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 1u);
  EXPECT_EQ(j["rows"][0]["cbc"]["disagree"], 0);
  EXPECT_EQ(j["rows"][0]["cbc"]["proven"], 2);
  EXPECT_EQ(j["rows"][0]["formbench"]["certified"], 2);
}

}  // namespace
}  // namespace formbench

namespace formbench {
namespace {

// --euclidean on the closed-form case of euclidean_polish_test: two robots at c -+ (a, a),
// Euclidean optimum sqrt(s^2 - 4a^2) - 2a, inscribed-square bound s / sqrt(2) - 2a.
TEST(OptimalCli, EuclideanPolishJsonAndText) {
  const std::string dir = temp_dir();
  write_text(dir + "/d.json",
             R"({"footprint": {"rectangles": [[0,0,4,4]]}, "com": [2,2],
                 "robots": [[1.8,1.8],[2.2,2.2]], "spacing": 1.0})");
  const auto r =
      testing::run_formbench("optimal --instance '" + dir + "/d.json' --euclidean --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("euclidean"));
  const nlohmann::json& e = j["euclidean"];
  for (const char* k : {"status", "objective", "lower_bound", "targets", "ipopt_status"})
    EXPECT_TRUE(e.contains(k)) << k;
  EXPECT_EQ(e["status"], "polished");
  EXPECT_EQ(e["ipopt_status"], "Solve_Succeeded");
  EXPECT_NEAR(e["objective"].get<double>(), std::sqrt(1 - 4 * 0.04) - 0.4, 1e-7);
  EXPECT_NEAR(e["lower_bound"].get<double>(), 1 / std::sqrt(2.0) - 0.4, 1e-8);
  EXPECT_EQ(e["targets"].size(), 2u);
  EXPECT_NEAR(j["objective"].get<double>(), 0.6, 1e-9);

  const auto t = testing::run_formbench("optimal --instance '" + dir +
                                        "/d.json' --euclidean --spacing-facets 8");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("euclidean: status polished"), std::string::npos) << t.out;
}

TEST(OptimalCli, EuclideanOnAnInfeasibleInstanceReportsAStatus) {
  const std::string dir = temp_dir();
  write_text(dir + "/inf.json",
             R"({"footprint": {"rectangles": [[0,0,0.4,0.4]]}, "robots": [[0.1,0.1],[0.3,0.3]],
                 "spacing": 0.5})");
  const auto r =
      testing::run_formbench("optimal --instance '" + dir + "/inf.json' --euclidean --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["euclidean"]["status"], "no_milp_targets");
  EXPECT_TRUE(j["euclidean"]["objective"].is_null());
  // The L-infinity MILP is infeasible, but the box's diagonal (0.566) exceeds s = 0.5: the
  // Euclidean problem is feasible, and so is its inscribed-square relaxation (apothem 0.354).
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_EQ(j["euclidean"]["lower_bound_status"], "optimal");
  EXPECT_TRUE(j["euclidean"]["lower_bound"].is_number());
}

TEST(BenchPolishCli, BadFacetsIsExit2) {
  const auto r = testing::run_formbench("bench-polish --spacing-facets 2");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace formbench

namespace formbench {
namespace {

// Issue 11: the exact optimum of an E1-E5 scene often lies on an edge of the footprint, and its
// nearest double fell outside (`load` then gave a zero load and S_load far below tau_s). The
// printed doubles must pass the checks a user applies: lib's contains, exact containment, and
// `formbench load` with every robot inside, success and strict success. Each case below printed
// a target outside before the fix (E5 N=5 seed 1 is the milp README's own example).
TEST(OptimalCli, PrintedTargetsOfSceneInstancesPassLoad) {
  struct Case {
    const char* env;
    int n, seed;
  };
  const std::string dir = temp_dir();
  for (const Case& c : std::vector<Case>{
           Case{"E1", 3, 5}, {"E1", 5, 1},  {"E1", 10, 4}, {"E2", 3, 2},  {"E2", 5, 1},
           {"E2", 5, 2},     {"E2", 10, 2}, {"E3", 3, 2},  {"E3", 5, 2},  {"E3", 5, 6},
           {"E3", 10, 4},    {"E4", 3, 2},  {"E4", 3, 6},  {"E4", 5, 2},  {"E4", 10, 2},
           {"E5", 3, 2},     {"E5", 5, 1},  {"E5", 5, 5},  {"E5", 10, 2}, {"E5", 10, 4}}) {
    SCOPED_TRACE(std::string(c.env) + " N=" + std::to_string(c.n) +
                 " seed=" + std::to_string(c.seed));
    const std::string inst_file = dir + "/scene.json", targets_file = dir + "/targets.json";
    const auto s = run_formbench(std::string("scene --env ") + c.env + " --n " +
                                 std::to_string(c.n) + " --seed " + std::to_string(c.seed));
    ASSERT_EQ(s.exit_code, 0) << s.err;
    write_text(inst_file, s.out);
    const auto r = run_formbench("optimal --instance '" + inst_file + "' --format json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["status"], "optimal");
    EXPECT_EQ(j["certified"], true);
    const Instance inst = read_instance(inst_file);
    std::vector<Vec2> t;
    for (const auto& p : j["targets"]) t.push_back({p[0].get<double>(), p[1].get<double>()});
    ASSERT_EQ(t.size(), static_cast<size_t>(c.n));
    for (size_t i = 0; i < t.size(); ++i) EXPECT_TRUE(inst.footprint.contains(t[i])) << i;
    const milp::TargetsCheck chk = milp::check_targets(inst, t);
    EXPECT_EQ(chk.exactly_inside, c.n);
    EXPECT_LE(chk.centroid_error, 1e-15);
    EXPECT_LE(chk.spacing_shortfall, 1e-15);
    EXPECT_EQ(j["targets_check"]["inside"], c.n);
    EXPECT_EQ(j["targets_check"]["exactly_inside"], c.n);
    EXPECT_EQ(j["targets_objective"].get<double>(), chk.l1_cost);
    EXPECT_NEAR(chk.l1_cost, j["objective"].get<double>(), 1e-13);
    // The certificate is still the exact targets.
    std::vector<std::pair<std::string, std::string>> exact;
    for (const auto& p : j["exact_targets"]) exact.push_back({p[0], p[1]});
    EXPECT_EQ(milp::exact_feasibility_violation(inst, exact), "");
    EXPECT_EQ(milp::exact_l1_cost(inst, exact), j["exact_objective"].get<std::string>());
    // What `formbench load` says about the printed targets, through the binary.
    nlohmann::json as_instance = nlohmann::json::parse(s.out);
    as_instance["robots"] = j["targets"];
    write_text(targets_file, as_instance.dump());
    const auto l = run_formbench("load --instance '" + targets_file + "' --format json");
    ASSERT_EQ(l.exit_code, 0) << l.err;
    const nlohmann::json lj = nlohmann::json::parse(l.out);
    EXPECT_EQ(lj["num_inside"], c.n);
    EXPECT_EQ(lj["success"], true);
    EXPECT_EQ(lj["strict_success"], true);
    for (const auto& load : lj["loads"]) EXPECT_NEAR(load.get<double>(), 1.0 / c.n, 1e-9);
  }
}

// check_targets against values known in closed form, on the triangle x, y >= 0, x + y <= 1.
TEST(TargetsCheck, ExactMembershipCentroidAndSpacing) {
  Instance inst;
  inst.footprint = Footprint(Ring{{0, 0}, {1, 0}, {0, 1}});
  inst.com = {0.25, 0.25};
  inst.spacing = 0.1;
  inst.robots = {{0.2, 0.2}, {0.3, 0.3}};
  auto c = milp::check_targets(inst, {{0.2, 0.2}, {0.3, 0.3}});
  EXPECT_EQ(c.n, 2);
  EXPECT_EQ(c.inside, 2);
  EXPECT_EQ(c.exactly_inside, 2);
  EXPECT_EQ(c.l1_cost, 0.0);
  EXPECT_LE(c.centroid_error, 1e-16);  // (0.2 + 0.3) / 2 vs 0.25 in the doubles' exact values
  // The doubles 0.3 - 0.2 = 0.09999999999999997780 < 0.1000000000000000055 = s: exactly, this
  // pair misses the spacing by about 3e-17.
  EXPECT_GT(c.spacing_shortfall, 0.0);
  EXPECT_LT(c.spacing_shortfall, 1e-16);
  c = milp::check_targets(inst, {{0.2, 0.2}, {0.25, 0.25}});
  EXPECT_EQ(c.l1_cost, 2 * (0.3 - 0.25));  // 0.3 - 0.25 is exact in doubles (Sterbenz)
  EXPECT_NEAR(c.spacing_shortfall, 0.05, 1e-16);
  EXPECT_NEAR(c.centroid_error, 0.025, 1e-16);
  EXPECT_EQ(c.exactly_inside, 2);
  // The doubles 0.1 and 0.9 both exceed their decimals (0.1 + 5.6e-18, 0.9 + 2.2e-17), so the
  // point lies beyond the hypotenuse in exact arithmetic; lib's floating-point test may say
  // either, and check_targets must report both views.
  c = milp::check_targets(inst, {{0.1, 0.9}, {0.5, 0.1}});
  EXPECT_EQ(c.exactly_inside, 1);
  EXPECT_EQ(c.inside, 1 + (inst.footprint.contains({0.1, 0.9}) ? 1 : 0));
  // A target strictly inside by a margin far above rounding passes both.
  c = milp::check_targets(inst, {{0.1, 0.8}, {0.5, 0.1}});
  EXPECT_EQ(c.inside, 2);
  EXPECT_EQ(c.exactly_inside, 2);
}

}  // namespace
}  // namespace formbench
