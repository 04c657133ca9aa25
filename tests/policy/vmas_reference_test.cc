// The VMAS replica against real VMAS 1.4.3 (tests/policy/fixtures/vmas-reference, README there):
// every case's trajectory (positions, velocities, headings, angular velocities, lidar) against
// the float64 diagnostic run, which a double-precision replica of the same formulas reaches to
// ~1e-11, and against the float32 run (how VMAS runs) within float32 noise where the case is not
// chaotic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "formbench/lib/error.h"
#include "formbench/policy/vmas_case.h"
#include "policy/test_helpers.h"

namespace formbench::policy {
namespace {

using namespace test_helpers;

std::string ref_path(const std::string& rel) {
  return fixture_path_for_test("vmas-reference/" + rel);
}

VmasCase load_case(const std::string& name) {
  const std::string path = ref_path("cases/" + name + ".json");
  return parse_vmas_case(read_text_file_for_test(path), path);
}

nlohmann::json load_traj(const std::string& name, const std::string& kind) {
  return nlohmann::json::parse(
      read_text_file_for_test(ref_path("vmas/" + name + "." + kind + ".json")))["traj"];
}

// Largest |a - b| over every number of the nested arrays a, b of snapshots [first, last]
// (headings compared modulo 2 pi).
double max_dev(const nlohmann::json& a, const nlohmann::json& b, bool angle, size_t first = 0,
               size_t last = SIZE_MAX) {
  double m = 0;
  const std::function<void(const nlohmann::json&, const nlohmann::json&)> rec =
      [&](const nlohmann::json& x, const nlohmann::json& y) {
        if (x.is_array()) {
          EXPECT_EQ(x.size(), y.size());
          for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) rec(x[i], y[i]);
          return;
        }
        double d = x.get<double>() - y.get<double>();
        if (angle) d = std::remainder(d, 2 * M_PI);
        m = std::max(m, std::abs(d));
      };
  EXPECT_EQ(a.size(), b.size());
  const size_t end = std::min({a.size(), b.size(), last == SIZE_MAX ? SIZE_MAX : last + 1});
  for (size_t t = first; t < end; ++t) rec(a[t], b[t]);
  return m;
}

struct Devs {
  double pos, vel, rot, ang_vel, lidar;
};
Devs devs(const nlohmann::json& got, const nlohmann::json& want, size_t last = SIZE_MAX) {
  return {max_dev(got["pos"], want["pos"], false, 0, last),
          max_dev(got["vel"], want["vel"], false, 0, last),
          max_dev(got["rot"], want["rot"], true, 0, last),
          max_dev(got["ang_vel"], want["ang_vel"], false, 0, last),
          max_dev(got["lidar"], want["lidar"], false, 0, last)};
}

const char* const kCases[] = {"agents_n3_headon", "agents_n5",   "free_n3",        "free_n5",
                              "mixed_n5",         "obst_box_n4", "obst_sphere_n3", "walls_n3"};

PhysicsSettings culled() {
  PhysicsSettings p;
  p.broad_phase_skip = true;
  return p;
}

// With the broad-phase skip (num_envs = 1, as the references were made), every case matches the
// float64 run: positions to 1e-9 (measured: <= 3.1e-12), lidar to 1e-6 (measured: <= 1.1e-11).
TEST(VmasReference, EveryCaseMatchesTheFloat64RunWithTheCull) {
  for (const char* name : kCases) {
    const VmasCase c = load_case(name);
    ASSERT_EQ(c.name, name);
    const nlohmann::json got = simulate_vmas_case(c, culled());
    const nlohmann::json want = load_traj(name, "f64");
    ASSERT_EQ(got["pos"].size(), static_cast<size_t>(c.steps + 1));
    const Devs d = devs(got, want);
    EXPECT_LE(d.pos, 1e-9) << name;
    EXPECT_LE(d.vel, 1e-8) << name;
    EXPECT_LE(d.rot, 1e-9) << name;
    EXPECT_LE(d.ang_vel, 1e-9) << name;
    EXPECT_LE(d.lidar, 1e-6) << name;
  }
}

// Without the skip (what batched training sees) the six cases where VMAS's skip never fires are
// the same; in obst_box_n4 and mixed_n5 the trajectories agree up to the step where the skip
// drops a force (README: t = 27 and t = 63) and then differ.
TEST(VmasReference, WithoutTheCullOnlyTheTwoSkippedForcesDiffer) {
  for (const char* name : kCases) {
    const VmasCase c = load_case(name);
    const nlohmann::json got = simulate_vmas_case(c, PhysicsSettings{});
    const nlohmann::json want = load_traj(name, "f64");
    const std::string s = name;
    if (s == "obst_box_n4" || s == "mixed_n5") {
      const size_t skip_t = s == "obst_box_n4" ? 27 : 63;
      // Snapshot skip_t is the state before the step whose force VMAS skipped.
      EXPECT_LE(max_dev(got["pos"], want["pos"], false, 0, skip_t), 1e-9) << name;
      EXPECT_LE(max_dev(got["lidar"], want["lidar"], false, 0, skip_t), 1e-6) << name;
      EXPECT_GT(max_dev(got["vel"], want["vel"], false, skip_t + 1, skip_t + 1), 1e-4) << name;
      EXPECT_GT(max_dev(got["pos"], want["pos"], false), 1e-3) << name;
    } else {
      const Devs d = devs(got, want);
      EXPECT_LE(d.pos, 1e-9) << name;
      EXPECT_LE(d.lidar, 1e-6) << name;
    }
  }
}

// Against VMAS's float32 run, within float32 noise: the whole trajectory where the case is not
// chaotic, the first steps of agents_n5 and mixed_n5 (where VMAS's own f32 and f64 runs part by
// 4.9e-3 and 4.3e-3; they exceed 1e-5 from t = 17 and t = 65).
TEST(VmasReference, EveryCaseMatchesTheFloat32RunWithinFloat32Noise) {
  for (const char* name : kCases) {
    const std::string s = name;
    const bool chaotic = s == "agents_n5" || s == "mixed_n5";
    const size_t last = s == "agents_n5" ? 15 : (s == "mixed_n5" ? 60 : SIZE_MAX);
    const VmasCase c = load_case(name);
    const nlohmann::json got = simulate_vmas_case(c, culled());
    const Devs d = devs(got, load_traj(name, "f32"), last);
    EXPECT_LE(d.pos, chaotic ? 1e-5 : 5e-5) << name;  // measured <= 2.3e-5 (obst_sphere_n3)
    EXPECT_LE(d.vel, 5e-4) << name;                   // measured <= 1.7e-4
    EXPECT_LE(d.rot, 2e-5) << name;                   // measured <= 9.1e-6
    EXPECT_LE(d.ang_vel, 1e-6) << name;               // float32 rounding of omega
    EXPECT_LE(d.lidar, 5e-4) << name;                 // measured <= 8.4e-5
  }
}

// The command line prints the same numbers (shortest round-trip decimals).
TEST(SimulateCli, JsonOutputMatchesTheFloat64Run) {
  const std::string path = ref_path("cases/obst_box_n4.json");
  const CommandResult r = run_command_for_test(std::string(FORMBENCH_BINARY) + " simulate --case " +
                                               path + " --vmas-cull --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json got = nlohmann::json::parse(r.out);
  const nlohmann::json want = load_traj("obst_box_n4", "f64");
  EXPECT_LE(max_dev(got["pos"], want["pos"], false), 1e-9);
  EXPECT_LE(max_dev(got["lidar"], want["lidar"], false), 1e-6);
  EXPECT_EQ(got["physics"]["broad_phase_skip"], true);
  EXPECT_EQ(got["physics"]["line_min_dist"], 4 / 6e2);
}

TEST(SimulateCli, BadCaseFilesExitTwoWithOneLine) {
  const std::string dir = ::testing::TempDir();
  const struct {
    const char* text;
    const char* message;
  } bad[] = {
      {"{\"n\": 1, \"steps\": 0", "not valid JSON"},
      {"[1, 2]", "must be a JSON object"},
      {R"({"n": 1, "steps": 0, "starts": [[0, 0]], "headings": [0]})", "'actions' is missing"},
      {R"({"n": 0, "steps": 0, "starts": [], "headings": [], "actions": []})", "n is out of range"},
      {R"({"n": 1, "steps": 1, "starts": [[0, 0]], "headings": [0], "actions": []})",
       "actions must have 1 entries"},
      {R"({"n": 1, "steps": 1, "starts": [[0, 0]], "headings": [0], "actions": [[[0, "x"]]]})",
       "actions[0][0][1] must be a number"},
      {R"({"n": 1, "steps": 0, "starts": [[1e300, 0]], "headings": [0], "actions": []})",
       "starts[0][0] is out of range"},
      {R"({"n": 1, "steps": 0, "starts": [[0, 0]], "headings": [0], "actions": [],
          "boxes": [[0, 0, -1, 1, 0]]})",
       "boxes[0] length is out of range"},
      {R"({"n": 1, "steps": 0, "starts": [[0, 0]], "headings": [0], "actions": [], "extra": 1})",
       "key 'extra' is unknown"},
      {R"({"n": 1, "steps": 0, "starts": [[0, 0]], "headings": [0], "actions": [],
          "physics": {"diff_drive": "old"}})",
       "physics.diff_drive"},
  };
  int k = 0;
  for (const auto& b : bad) {
    const std::string path =
        dir + "simulate_bad_" + std::to_string(::getpid()) + "_" + std::to_string(k++) + ".json";
    { std::ofstream(path) << b.text; }
    const CommandResult r =
        run_command_for_test(std::string(FORMBENCH_BINARY) + " simulate --case " + path);
    EXPECT_EQ(r.exit_code, 2) << b.text;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
    std::remove(path.c_str());
  }
}

}  // namespace
}  // namespace formbench::policy
