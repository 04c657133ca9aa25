// A replica of the VMAS (>= 1.4.2) physics the paper's environments ran on (SPEC §5, paper
// §III-C, §IV-A): DiffDrive agents (an RK4 unicycle displacement turned into a force and a
// torque), VMAS's semi-implicit Euler with drag, soft penalty contacts sphere-sphere and
// sphere-box, and the arena's position clamp. Every constant lives in PhysicsSettings.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/scene.h"
#include "formbench/lib/vec2.h"

namespace formbench::policy {

// VMAS's constants with its defaults (vmas/simulator/core.py, utils.py). Units: simulator
// metres, seconds, kilograms.
// The largest accepted action range u_range (VMAS's default is 1): beyond it the float actions
// and the integration overflow, so weights or settings asking for more are rejected as bad input.
inline constexpr double kMaxActionRange = 1e3;

struct PhysicsSettings {
  double dt = 0.1;               // seconds per environment step
  int substeps = 1;              // physics substeps per step (sub_dt = dt / substeps)
  double drag = 0.25;            // velocities are multiplied by (1 - drag) once per step
  double collision_force = 100;  // penalty stiffness
  double contact_margin = 1e-3;  // k of the soft penetration log(1 + exp((d_min - d)/k)) * k
  double line_min_dist = 4e-4;   // VMAS's LINE_MIN_DIST, added to sphere-box contact distances
  double min_dist = 1e-6;        // centres closer than this exert no force (VMAS)
  double agent_mass = 1.0;       // kilograms; moment of inertia m r^2 / 2 (a disc)
  double u_range = 1.0;          // actions (v, omega) are clamped to [-u_range, u_range]
  double arena_half_size = 1.0;  // agent centres are clamped to [-h, h]^2 (x/y_semidim)
  bool rk4 = true;               // DiffDrive integration: RK4 (VMAS's default) or Euler
};

// Settings as a JSON object (every field) and back; missing keys keep their defaults, unknown
// keys or out-of-range values (dt outside [1e-9, 10] s, substeps not an integer in [1, 1000],
// u_range above kMaxActionRange, ...) throw InputError naming source.
nlohmann::json physics_to_json(const PhysicsSettings& s);
PhysicsSettings physics_from_json(const nlohmann::json& j, const std::string& source);

// Kinematic state of one agent (VMAS's pos, vel, rot, ang_vel).
struct AgentState {
  Vec2 pos;
  Vec2 vel;
  double rot = 0;
  double ang_vel = 0;
};

// Displacement (dx, dy, dtheta) of the unicycle x' = v cos(theta), y' = v sin(theta),
// theta' = omega over dt from heading theta, by classic RK4 (or one Euler step), as VMAS's
// DiffDrive.runge_kutta computes it (paper Eq. 4).
struct Displacement {
  double dx = 0, dy = 0, dtheta = 0;
};
Displacement diff_drive_displacement(double theta, double v, double omega, double dt, bool rk4);

// VMAS's soft penalty force on a body at pos_a from a body at pos_b that must keep their
// centres dist_min apart: collision_force * k * log(1 + exp((dist_min - d)/k)) along the unit
// centre line, zero when d > dist_min or d < min_dist. The force on b is the opposite.
Vec2 penalty_force(Vec2 pos_a, Vec2 pos_b, double dist_min, const PhysicsSettings& s);

// VMAS's sphere-box contact force on a sphere of the given radius from a (fixed) oriented box:
// the penalty between the sphere's centre and the point at depth d inside the box along the line
// from the centre to the box's closest boundary point, with dist_min = radius + line_min_dist + d.
Vec2 sphere_box_force(Vec2 sphere, double radius, const OrientedBox& box, const PhysicsSettings& s);

// The closest point of a box's boundary to p (the minimum over its four edges, as VMAS's
// _get_closest_point_box), also when p lies inside the box.
Vec2 box_boundary_closest_point(const OrientedBox& box, Vec2 p);

// The world of one episode: the scene's agents (discs of the scene's agent radius) and its
// immovable obstacles. The footprint is not a body: the object hovers over the robots.
class World {
 public:
  // Agents start at the scene's start positions and headings, at rest.
  World(const Scene& scene, const PhysicsSettings& s);

  // One environment step: clamps each action (v, omega) to u_range, computes the DiffDrive
  // force and torque from the state at the start of the step, then for each substep adds the
  // contact forces of the current positions and integrates (drag on the first substep,
  // v += F/m sub_dt, p += v sub_dt, positions clamped to the arena). actions.size() must be N.
  void step(const std::vector<Vec2>& actions);

  const Scene& scene() const { return *scene_; }
  const PhysicsSettings& settings() const { return settings_; }
  int num_agents() const { return static_cast<int>(agents_.size()); }
  double agent_radius() const { return scene_->agent_radius; }
  const std::vector<AgentState>& agents() const { return agents_; }
  std::vector<AgentState>& mutable_agents() { return agents_; }
  std::vector<Vec2> positions() const;

  // Net contact force on every agent at the current positions (agents and obstacles).
  std::vector<Vec2> contact_forces() const;
  // True for every agent that touches another agent or an obstacle (centre distance below the
  // contact distance, where the penalty force is non-zero).
  std::vector<bool> colliding() const;

 private:
  const Scene* scene_;
  PhysicsSettings settings_;
  std::vector<AgentState> agents_;
};

}  // namespace formbench::policy
