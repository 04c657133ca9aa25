#include "formbench/policy/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formbench/lib/error.h"

namespace formbench::policy {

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
          {"rk4", s.rk4}};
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
      s.line_min_dist = num(0);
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
  const double d = norm(delta);
  if (d > dist_min || d < s.min_dist) return {};
  const double k = s.contact_margin;
  const double x = (dist_min - d) / k;
  // logaddexp(0, x), stable for large x.
  const double penetration = (x > 30 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x))) * k;
  return delta * (s.collision_force * penetration / d);
}

Vec2 box_boundary_closest_point(const OrientedBox& box, Vec2 p) {
  const Ring c = box.corners();
  Vec2 best = c[0];
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t e = 0; e < c.size(); ++e) {
    const Vec2 q = segment_closest_point(p, c[e], c[(e + 1) % c.size()]);
    const double d = distance(p, q);
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

Vec2 sphere_box_force(Vec2 sphere, double radius, const OrientedBox& box,
                      const PhysicsSettings& s) {
  const Vec2 surface = box_boundary_closest_point(box, sphere);
  // VMAS's _get_inner_point_box: move from the surface point towards the box's inside by the
  // projection of (centre - surface) onto the sphere-to-surface direction.
  const Vec2 v = surface - sphere;
  const Vec2 u = box.center - surface;
  const double v_norm = norm(v);
  Vec2 inner = surface;
  double depth = 0;
  if (v_norm > 0) {
    const double x_mag = dot(v, u) / v_norm;
    inner = surface + v * (x_mag / v_norm);
    depth = std::abs(x_mag);
  }
  // A centre exactly on the boundary (v = 0) gets no force here: the centre distance is then
  // below min_dist. (VMAS substitutes the surface point itself for the offset in that case.)
  return penalty_force(sphere, inner, radius + s.line_min_dist + depth, s);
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
  const size_t n = agents_.size();
  const double r = agent_radius();
  std::vector<Vec2> f(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 fij = penalty_force(agents_[i].pos, agents_[j].pos, 2 * r, settings_);
      f[i] += fij;
      f[j] -= fij;
    }
    for (const Obstacle& o : scene_->obstacles) {
      if (o.kind == Obstacle::Kind::kCircle) {
        f[i] += penalty_force(agents_[i].pos, o.circle.center, r + o.circle.radius, settings_);
      } else {
        f[i] += sphere_box_force(agents_[i].pos, r, o.box, settings_);
      }
    }
  }
  return f;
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
    action_force[i] = Vec2{d.dx - a.vel.x * dt, d.dy - a.vel.y * dt} * (m / (dt * dt));
    action_torque[i] = inertia * (d.dtheta - a.ang_vel * dt) / (dt * dt);
  }
  const double sub_dt = dt / s.substeps;
  const double h = s.arena_half_size;
  for (int sub = 0; sub < s.substeps; ++sub) {
    const std::vector<Vec2> contact = contact_forces();
    for (size_t i = 0; i < n; ++i) {
      AgentState& a = agents_[i];
      if (sub == 0) {
        a.vel *= (1 - s.drag);
        a.ang_vel *= (1 - s.drag);
      }
      a.vel += (action_force[i] + contact[i]) * (sub_dt / m);
      a.pos += a.vel * sub_dt;
      a.pos = {std::clamp(a.pos.x, -h, h), std::clamp(a.pos.y, -h, h)};
      a.ang_vel += action_torque[i] / inertia * sub_dt;
      a.rot += a.ang_vel * sub_dt;
    }
  }
}

}  // namespace formbench::policy
