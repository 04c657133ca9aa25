#include "formbench/policy/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formbench/lib/error.h"

namespace formbench::policy {
namespace {

// torch.linalg.vector_norm of a 2-vector: sqrt(x^2 + y^2), not hypot (they differ in the last
// bit, and the replica follows VMAS's float64 runs to ~1e-11).
double vnorm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

// VMAS's _get_closest_point_line (limit_to_line_length true): the point of the segment centred at
// line_pos with direction angle line_rot and the given length closest to p.
Vec2 closest_point_line(Vec2 line_pos, double line_rot, double length, Vec2 p) {
  const Vec2 dir{std::cos(line_rot), std::sin(line_rot)};
  const Vec2 delta = line_pos - p;
  const double dot_p = delta.x * dir.x + delta.y * dir.y;
  const double along = sign(dot_p) * std::min(std::abs(dot_p), length / 2);
  return {line_pos.x - along * dir.x, line_pos.y - along * dir.y};
}

}  // namespace

const char* diff_drive_name(DiffDriveModel m) {
  return m == DiffDriveModel::kVmas141 ? "vmas<=1.4.1" : "vmas>=1.4.2";
}

std::string vmas_physics_note(const PhysicsSettings& s) {
  return s.diff_drive == DiffDriveModel::kVmas141
             ? "VMAS <= 1.4.1 (DiffDrive F = m*delta/dt, no velocity feedback)"
             : "VMAS >= 1.4.2 (1.4.2, 1.4.3, 1.5.2: DiffDrive F = m*(delta - v*dt)/dt^2)";
}

nlohmann::json physics_to_json(const PhysicsSettings& s) {
  return {{"dt", s.dt},
          {"substeps", s.substeps},
          {"drag", s.drag},
          {"collision_force", s.collision_force},
          {"contact_margin", s.contact_margin},
          {"line_min_dist", s.line_min_dist},
          {"min_dist", s.min_dist},
          {"agent_mass", s.agent_mass},
          {"u_range", s.u_range},
          {"arena_half_size", s.arena_half_size},
          {"rk4", s.rk4},
          {"diff_drive", diff_drive_name(s.diff_drive)},
          {"broad_phase_skip", s.broad_phase_skip}};
}

PhysicsSettings physics_from_json(const nlohmann::json& j, const std::string& source) {
  require(j.is_object(), source + ": physics settings must be a JSON object");
  PhysicsSettings s;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const nlohmann::json& v = it.value();
    // Upper bounds keep a rollout finite and bounded in time: a huge dt or u_range overflows
    // the integration to NaN, and a huge substep count never finishes.
    const auto num = [&](double lo, double hi = std::numeric_limits<double>::max()) {
      require(v.is_number(), source + ": physics." + k + " must be a number");
      const double x = v.get<double>();
      require(std::isfinite(x) && x >= lo && x <= hi,
              source + ": physics." + k + " is out of range (" + v.dump() + ")");
      return x;
    };
    if (k == "dt")
      s.dt = num(1e-9, 10);
    else if (k == "substeps") {
      require(v.is_number_integer(), source + ": physics.substeps must be an integer");
      s.substeps = static_cast<int>(num(1, 1000));
    } else if (k == "drag")
      s.drag = num(0);
    else if (k == "collision_force")
      s.collision_force = num(0);
    else if (k == "contact_margin")
      s.contact_margin = num(1e-12);
    else if (k == "line_min_dist")
      s.line_min_dist = num(0, 1);
    else if (k == "min_dist")
      s.min_dist = num(0);
    else if (k == "agent_mass")
      s.agent_mass = num(1e-12);
    else if (k == "u_range")
      s.u_range = num(1e-12, kMaxActionRange);
    else if (k == "arena_half_size")
      s.arena_half_size = num(1e-12);
    else if (k == "rk4") {
      require(v.is_boolean(), source + ": physics.rk4 must be a boolean");
      s.rk4 = v.get<bool>();
    } else if (k == "diff_drive") {
      const std::string name = v.is_string() ? v.get<std::string>() : "";
      require(name == diff_drive_name(DiffDriveModel::kVmas142) ||
                  name == diff_drive_name(DiffDriveModel::kVmas141),
              source + ": physics.diff_drive must be \"vmas>=1.4.2\" or \"vmas<=1.4.1\" (" +
                  v.dump() + ")");
      s.diff_drive = name == diff_drive_name(DiffDriveModel::kVmas141) ? DiffDriveModel::kVmas141
                                                                       : DiffDriveModel::kVmas142;
    } else if (k == "broad_phase_skip") {
      require(v.is_boolean(), source + ": physics.broad_phase_skip must be a boolean");
      s.broad_phase_skip = v.get<bool>();
    } else {
      throw InputError(source + ": unknown physics setting '" + k + "'");
    }
  }
  require(s.drag <= 1, source + ": physics.drag must lie in [0, 1]");
  return s;
}

Displacement diff_drive_displacement(double theta, double v, double omega, double dt, bool rk4) {
  // The state derivative depends only on theta; x and y do not feed back.
  const auto f = [&](double th) { return Displacement{v * std::cos(th), v * std::sin(th), omega}; };
  if (!rk4) {
    const Displacement k1 = f(theta);
    return {dt * k1.dx, dt * k1.dy, dt * k1.dtheta};
  }
  const Displacement k1 = f(theta);
  const Displacement k2 = f(theta + dt * k1.dtheta / 2);
  const Displacement k3 = f(theta + dt * k2.dtheta / 2);
  const Displacement k4 = f(theta + dt * k3.dtheta);
  return {dt / 6 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx),
          dt / 6 * (k1.dy + 2 * k2.dy + 2 * k3.dy + k4.dy),
          dt / 6 * (k1.dtheta + 2 * k2.dtheta + 2 * k3.dtheta + k4.dtheta)};
}

Vec2 penalty_force(Vec2 pos_a, Vec2 pos_b, double dist_min, const PhysicsSettings& s) {
  const Vec2 delta = pos_a - pos_b;
  const double d = vnorm(delta);
  if (d > dist_min || d < s.min_dist) return {};
  const double k = s.contact_margin;
  const double x = (dist_min - d) / k;
  // torch.logaddexp(0, x) = max(x, 0) + log1p(exp(-|x|)).
  const double penetration = (std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x)))) * k;
  // VMAS's order of operations: force_multiplier * delta / dist * penetration.
  const double c = s.collision_force;
  return {c * delta.x / d * penetration, c * delta.y / d * penetration};
}

Vec2 box_boundary_closest_point(const OrientedBox& box, Vec2 p) {
  // VMAS's _get_all_lines_box: the four sides as segments centred at their midpoints, in the
  // order +x, -x (along the local y axis, length = height), +y, -y (along x, length = width).
  const double a = box.angle, a2 = box.angle + M_PI / 2;
  const Vec2 u{std::cos(a), std::sin(a)}, w{std::cos(a2), std::sin(a2)};
  const double hl = box.width / 2, hw = box.height / 2;
  const Vec2 mids[4] = {{box.center.x + u.x * hl, box.center.y + u.y * hl},
                        {box.center.x - u.x * hl, box.center.y - u.y * hl},
                        {box.center.x + w.x * hw, box.center.y + w.y * hw},
                        {box.center.x - w.x * hw, box.center.y - w.y * hw}};
  Vec2 best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double best_d = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 4; ++e) {
    const Vec2 q = e <= 1 ? closest_point_line(mids[e], a2, box.height, p)
                          : closest_point_line(mids[e], a, box.width, p);
    const double d = vnorm(p - q);
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

double box_circumscribed_radius(const OrientedBox& box) {
  return std::sqrt((box.width / 2) * (box.width / 2) + (box.height / 2) * (box.height / 2));
}

Vec2 sphere_box_force(Vec2 sphere, double radius, const OrientedBox& box,
                      const PhysicsSettings& s) {
  if (s.broad_phase_skip && vnorm(sphere - box.center) > radius + box_circumscribed_radius(box))
    return {};
  const Vec2 surface = box_boundary_closest_point(box, sphere);
  // VMAS's _get_inner_point_box: move from the surface point towards the box's inside by the
  // projection of (centre - surface) onto the sphere-to-surface direction.
  const Vec2 v = surface - sphere;
  const Vec2 u = box.center - surface;
  const double v_norm = vnorm(v);
  Vec2 x = surface;  // VMAS's offset for a centre exactly on the boundary (v = 0), depth 0
  double depth = 0;
  if (v_norm != 0) {
    const double x_mag = (v.x * u.x + v.y * u.y) / v_norm;
    x = {v.x / v_norm * x_mag, v.y / v_norm * x_mag};
    depth = std::abs(x_mag);
  }
  return penalty_force(sphere, surface + x, radius + s.line_min_dist + depth, s);
}

World::World(const Scene& scene, const PhysicsSettings& s) : scene_(&scene), settings_(s) {
  require(scene.starts.size() == static_cast<size_t>(scene.n) &&
              scene.headings.size() == scene.starts.size(),
          "scene has inconsistent start positions and headings");
  for (int i = 0; i < scene.n; ++i) {
    AgentState a;
    a.pos = scene.starts[static_cast<size_t>(i)];
    a.rot = scene.headings[static_cast<size_t>(i)];
    agents_.push_back(a);
  }
}

std::vector<Vec2> World::positions() const {
  std::vector<Vec2> p;
  p.reserve(agents_.size());
  for (const AgentState& a : agents_) p.push_back(a.pos);
  return p;
}

std::vector<Vec2> World::contact_forces() const {
  std::vector<Vec2> f(agents_.size());
  add_contact_forces(f);
  return f;
}

void World::add_contact_forces(std::vector<Vec2>& f) const {
  // VMAS lists landmarks (circles, then boxes) before the agents and adds the sphere-sphere
  // forces of every pair before the box-sphere forces; each agent's sum runs in that order.
  // The sphere pairs need no broad phase: its bound is the penalty's own cut-off.
  const size_t n = agents_.size();
  const double r = agent_radius();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = agents_[i].pos;
    for (const Obstacle& o : scene_->obstacles)
      if (o.kind == Obstacle::Kind::kCircle)
        f[i] += penalty_force(p, o.circle.center, r + o.circle.radius, settings_);
    for (size_t j = 0; j < n; ++j)
      if (j != i) f[i] += penalty_force(p, agents_[j].pos, 2 * r, settings_);
    for (const Obstacle& o : scene_->obstacles)
      if (o.kind == Obstacle::Kind::kBox) f[i] += sphere_box_force(p, r, o.box, settings_);
  }
}

std::vector<bool> World::colliding() const {
  const size_t n = agents_.size();
  const double r = agent_radius();
  std::vector<bool> c(n, false);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (distance(agents_[i].pos, agents_[j].pos) < 2 * r) c[i] = c[j] = true;
    }
    for (const Obstacle& o : scene_->obstacles) {
      if (o.distance(agents_[i].pos) < r) c[i] = true;
    }
  }
  return c;
}

void World::step(const std::vector<Vec2>& actions) {
  require(actions.size() == agents_.size(), "step needs one action per agent");
  const PhysicsSettings& s = settings_;
  const double dt = s.dt, m = s.agent_mass;
  const double inertia = 0.5 * m * agent_radius() * agent_radius();
  const size_t n = agents_.size();
  std::vector<Vec2> action_force(n);
  std::vector<double> action_torque(n);
  for (size_t i = 0; i < n; ++i) {
    const AgentState& a = agents_[i];
    // VMAS clamps non-finite-free actions to u_range; a NaN action becomes 0.
    const auto clamp = [&](double u) {
      return std::isfinite(u) ? std::clamp(u, -s.u_range, s.u_range) : 0.0;
    };
    const double v = clamp(actions[i].x), omega = clamp(actions[i].y);
    const Displacement d = diff_drive_displacement(a.rot, v, omega, dt, s.rk4);
    if (s.diff_drive == DiffDriveModel::kVmas142) {
      // (delta - v dt) / dt^2, times m or I.
      action_force[i] = {m * ((d.dx - a.vel.x * dt) / (dt * dt)),
                         m * ((d.dy - a.vel.y * dt) / (dt * dt))};
      action_torque[i] = inertia * ((d.dtheta - a.ang_vel * dt) / (dt * dt));
    } else {
      // VMAS <= 1.4.1: delta = (state + displacement) - state, over dt.
      action_force[i] = {m * (((a.pos.x + d.dx) - a.pos.x) / dt),
                         m * (((a.pos.y + d.dy) - a.pos.y) / dt)};
      action_torque[i] = inertia * (((a.rot + d.dtheta) - a.rot) / dt);
    }
  }
  const double sub_dt = dt / s.substeps;
  const double h = s.arena_half_size;
  for (int sub = 0; sub < s.substeps; ++sub) {
    std::vector<Vec2> force = action_force;  // VMAS: the action force first, then contacts
    add_contact_forces(force);
    for (size_t i = 0; i < n; ++i) {
      AgentState& a = agents_[i];
      if (sub == 0) {
        a.vel *= (1 - s.drag);
        a.ang_vel *= (1 - s.drag);
      }
      a.vel += (force[i] / m) * sub_dt;
      a.pos += a.vel * sub_dt;
      a.pos = {std::clamp(a.pos.x, -h, h), std::clamp(a.pos.y, -h, h)};
      a.ang_vel += action_torque[i] / inertia * sub_dt;
      a.rot += a.ang_vel * sub_dt;
    }
  }
}

}  // namespace formbench::policy
