// A replica of the VMAS (>= 1.4.2; 1.4.2, 1.4.3 and 1.5.2 are identical in physics) physics the
// paper's environments ran on (SPEC §5, paper §III-C, §IV-A): DiffDrive agents (an RK4 unicycle
// displacement turned into a force and a torque), VMAS's semi-implicit Euler with drag, soft
// penalty contacts sphere-sphere and sphere-box, and the arena's position clamp. Every constant
// lives in PhysicsSettings. The formulas follow VMAS operation by operation (its float64 runs
// are matched to ~1e-11 over 200 steps, tests/policy/fixtures/vmas-reference).
#pragma once

#include <string>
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

// VMAS's LINE_MIN_DIST (vmas/simulator/utils.py): 4 / 6e2.
inline constexpr double kVmasLineMinDist = 4.0 / 6e2;

// The DiffDrive force law. VMAS >= 1.4.2 (commit be5deac): F = m (dxy - v dt) / dt^2, torque
// I (dtheta - omega dt) / dt^2 (the force that lands the agent on the RK4 displacement in one
// step, before drag: a constant command settles at 1 / (1 + drag) of it, 0.8 with drag 0.25).
// VMAS <= 1.4.1: F = m dxy / dt, torque I dtheta / dt, with no velocity feedback, so a constant
// command settles at dt / drag of it (0.4 with dt 0.1, drag 0.25).
enum class DiffDriveModel { kVmas142, kVmas141 };

struct PhysicsSettings {
  double dt = 0.1;               // seconds per environment step
  int substeps = 1;              // physics substeps per step (sub_dt = dt / substeps)
  double drag = 0.25;            // velocities are multiplied by (1 - drag) once per step
  double collision_force = 100;  // penalty stiffness
  double contact_margin = 1e-3;  // k of the soft penetration log(1 + exp((d_min - d)/k)) * k
  double line_min_dist = kVmasLineMinDist;  // added to sphere-box contact distances (VMAS)
  double min_dist = 1e-6;                   // centres closer than this exert no force (VMAS)
  double agent_mass = 1.0;                  // kilograms; moment of inertia m r^2 / 2 (a disc)
  double u_range = 1.0;                     // actions (v, omega) are clamped to [-u_range, u_range]
  double arena_half_size = 1.0;             // agent centres are clamped to [-h, h]^2 (x/y_semidim)
  bool rk4 = true;                          // DiffDrive integration: RK4 (VMAS's default) or Euler
  DiffDriveModel diff_drive = DiffDriveModel::kVmas142;
  // VMAS's broad phase (World.collides): a pair whose centres are farther apart than the sum of
  // the shapes' circumscribed radii gets no contact force. VMAS evaluates it with .any() over
  // all parallel environments, so in batched training it almost never fires (the default,
  // false); a single VMAS environment (num_envs = 1) has it on. Only agent-box pairs are
  // affected: it drops the force in the outer part of the contact band near a box's corners.
  bool broad_phase_skip = false;
};

// JSON names of the DiffDrive models: "vmas>=1.4.2", "vmas<=1.4.1".
const char* diff_drive_name(DiffDriveModel m);
// One line naming the VMAS physics the settings assume (weights metadata "vmas_physics").
std::string vmas_physics_note(const PhysicsSettings& s);

// Settings as a JSON object (every field) and back; missing keys keep their defaults, unknown
// keys or out-of-range values (dt outside [1e-9, 10] s, substeps not an integer in [1, 1000],
// u_range above kMaxActionRange, line_min_dist above 1, diff_drive not one of the names above,
// broad_phase_skip not a boolean, ...) throw InputError naming source. A file written before
// these fields existed keeps its line_min_dist (often 4e-4, formbench's earlier value) and gets
// the defaults for the others.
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
// centres dist_min apart: collision_force * k * logaddexp(0, (dist_min - d)/k) along the unit
// centre line, zero when d > dist_min or d < min_dist. The force on b is the opposite.
Vec2 penalty_force(Vec2 pos_a, Vec2 pos_b, double dist_min, const PhysicsSettings& s);

// VMAS's sphere-box contact force on a sphere of the given radius from a (fixed) oriented box:
// the penalty between the sphere's centre and the point at depth d inside the box along the line
// from the centre to the box's closest boundary point, with dist_min = radius + line_min_dist + d.
// With s.broad_phase_skip, zero when the centres are farther apart than radius plus the box's
// circumscribed radius (VMAS's World.collides).
Vec2 sphere_box_force(Vec2 sphere, double radius, const OrientedBox& box, const PhysicsSettings& s);

// The closest point of a box's boundary to p (the first minimum over its four edges in VMAS's
// order, as _get_closest_point_box), also when p lies inside the box.
Vec2 box_boundary_closest_point(const OrientedBox& box, Vec2 p);

// Half the diagonal of a box (VMAS's Box.circumscribed_radius).
double box_circumscribed_radius(const OrientedBox& box);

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

  // Net contact force on every agent at the current positions (agents and obstacles), summed in
  // VMAS's order: circles, other agents by index, boxes.
  std::vector<Vec2> contact_forces() const;
  // True for every agent that touches another agent or an obstacle (centre distance below the
  // contact distance, where the penalty force is non-zero).
  std::vector<bool> colliding() const;

 private:
  // Adds the contact forces to f (one entry per agent) in VMAS's order.
  void add_contact_forces(std::vector<Vec2>& f) const;

  const Scene* scene_;
  PhysicsSettings settings_;
  std::vector<AgentState> agents_;
};

}  // namespace formbench::policy
