// Test helpers of the bench tests: temporary directories and a method and scorer built only
// from lib, to exercise the registry's plug-in path with non-trivial metrics.
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "formbench/bench/study.h"
#include "formbench/lib/generators.h"
#include "formbench/lib/random.h"

namespace formbench::bench::testing_helpers {

// A fresh, empty directory unique to the running test (ctest runs tests in parallel).
inline std::string fresh_test_dir(const std::string& tag = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("formbench_bench_" + std::string(info->test_suite_name()) + "_" +
                                   info->name() + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Uniform points of the footprint from the run's method seed (SPEC §4's Random, built here from
// lib only so the harness can be tested before the baselines module lands).
inline std::vector<Vec2> uniform_in_footprint(const RunSpec& spec, const Scene& scene) {
  Rng rng(spec.method_seed);
  std::vector<Vec2> out;
  for (int i = 0; i < spec.n; ++i) out.push_back(uniform_point_in(scene.footprint, rng));
  return out;
}

// A balanced formation by translation: the formation shifted so that its mean is the CoM
// (equal loads by SPEC §2's fact when every target is inside). Its L1 cost is, in closed form,
// N * (|dx| + |dy|). Status "optimal" when all targets are inside (standing in for "scored"),
// "infeasible" otherwise: it exercises the scorer plumbing, it is not the MILP.
inline Score centroid_shift_score(const Scene& scene, const std::vector<Vec2>& formation) {
  Vec2 mean{0, 0};
  for (const Vec2& p : formation) mean += p;
  mean = mean / static_cast<double>(formation.size());
  const Vec2 d = scene.com - mean;
  Score s;
  bool inside = true;
  for (const Vec2& p : formation) {
    s.optimal.push_back(p + d);
    inside = inside && scene.footprint.contains(p + d);
  }
  s.status = inside ? "optimal" : "infeasible";
  if (inside) s.l1_cost = formation.size() * (std::abs(d.x) + std::abs(d.y));
  if (!inside) s.optimal.clear();
  return s;
}

inline Scorer centroid_shift_scorer() {
  Scorer s;
  s.name = "centroid_shift_test";
  s.fn = centroid_shift_score;
  return s;
}

}  // namespace formbench::bench::testing_helpers
