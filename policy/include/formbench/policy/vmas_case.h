// Seeded rollouts of the VMAS replica: a case file (initial state, obstacles, per-step actions,
// the format of tests/policy/fixtures/vmas-reference/cases) and the trajectory it produces,
// shaped like the `traj` of real VMAS's reference files (README there).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/scene.h"
#include "formbench/policy/world.h"

namespace formbench::policy {

struct VmasCase {
  std::string name, note;
  int n = 0;                 // agents
  double radius = 0.05;      // every agent's radius (mass 1)
  int steps = 0;             // T
  std::vector<Vec2> starts;  // [N], agents start at rest
  std::vector<double> headings;
  std::vector<Circle> circles;             // immovable
  std::vector<OrientedBox> boxes;          // [cx, cy, length (local x), width (local y), angle]
  std::vector<std::vector<Vec2>> actions;  // [T][N] of (v, omega)
  int lidar_rays = 12;
  double lidar_range = 0.35;
  PhysicsSettings physics{};  // the case's optional "physics" object over the defaults
};

// Parses a case file's text. Keys: name, note (strings, optional), n (integer in [1, 200]),
// radius (in (0, 10]), steps (integer in [0, 100000]), starts [N][2], headings [N], circles
// [[cx, cy, r], ...], boxes [[cx, cy, length, width, angle], ...], actions [T][N][2]; optional
// lidar_rays (integer in [1, 4096]), lidar_range (in (0, 1e6]) and physics (PhysicsSettings
// JSON). Every number finite, coordinates within 1e6; unknown keys are refused. Any problem
// throws InputError naming source and the key.
VmasCase parse_vmas_case(const std::string& text, const std::string& source);

// The case as a Scene for World (circles first, then boxes, VMAS's entity order; no footprint).
Scene vmas_case_scene(const VmasCase& c);

// Steps the world with the case's actions: {"pos": [T+1][N][2], "vel": [T+1][N][2], "rot":
// [T+1][N] (not wrapped), "ang_vel": [T+1][N], "lidar": [T+1][N][rays]}, snapshot 0 the initial
// state, the lidar measured at each snapshot.
nlohmann::json simulate_vmas_case(const VmasCase& c, const PhysicsSettings& physics);

}  // namespace formbench::policy
