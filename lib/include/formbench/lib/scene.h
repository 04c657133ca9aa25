// Whole scenes: the paper's environments E1-E5 (paper §IV-A, Fig. 4) and Table IV objects.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formbench/lib/generators.h"
#include "formbench/lib/geometry.h"

namespace formbench {

enum class Env { kE1 = 1, kE2, kE3, kE4, kE5, kTable4 };

// "E1".."E5" or "table4"; throws InputError on anything else.
Env parse_env(const std::string& name);
std::string env_name(Env env);

// Agent radius r_a of the paper's Table I: 0.05 for N <= 5, 0.02 for larger teams.
double default_agent_radius(int n);

struct SceneSettings {
  double arena_half_size = 1.0;       // arena [-1, 1]^2
  double object_center_range = 0.45;  // object centre uniform in [-r, r]^2
  StarSettings star{};                // E1-E5 object
  CavitySettings cavities{};          // E5
  RectUnionSettings rectangles{};     // Table IV object (size scaled by 2 for N >= 15)
  double com_sigma_factor = 0.1;      // CoM shift sigma = factor * (P_s / 2)
  int num_obstacles = 10;             // n_O
  double e2_obstacle_radius = 0.05;   // r_O
  double e3_circle_min = 0.06, e3_circle_max = 0.16;  // r_O^c
  double e3_box_w_min = 0.12, e3_box_w_max = 0.35;    // w_O^c
  double e3_box_h_min = 0.06, e3_box_h_max = 0.20;    // h_O^c
  double obstacle_clearance = 0.0;  // extra gap between an obstacle and the footprint
  double start_clearance = 0.01;    // extra gap between start positions and anything else
  int max_tries = 100000;           // rejection-sampling budget per placed item
  double agent_radius = 0;          // 0: default_agent_radius(N)
  // Table IV only: the rectangle union at a random pose (uniform rotation, then a translation
  // uniform in [-object_center_range, object_center_range]^2 narrowed so that its bounding box
  // stays in the arena), as the paper's task description states. Off by default (the object is
  // centred at the origin, axis-aligned); drawn after the footprint, so the default stream of
  // random numbers is unchanged.
  bool random_object_pose = false;
};

struct Scene {
  Env env = Env::kE1;
  std::uint64_t seed = 0;
  int n = 0;
  double agent_radius = 0.05;
  double object_size = 0.4;
  Footprint footprint;
  Vec2 com;
  std::vector<Obstacle> obstacles;
  std::vector<Vec2> starts;      // robot start positions, collision-free
  std::vector<double> headings;  // start headings (radians)
};

// Generates the scene of environment env for n robots from seed. Obstacles never intersect
// the footprint; start positions are uniform in the arena, inside it by the agent radius, and
// clear of each other and of obstacles. Throws InputError when a budget runs out.
Scene generate_scene(Env env, int n, std::uint64_t seed, const SceneSettings& s = {});

}  // namespace formbench
