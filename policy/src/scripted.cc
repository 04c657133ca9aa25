#include "formbench/policy/scripted.h"

#include <algorithm>
#include <cmath>

#include "formbench/lib/error.h"
#include "formbench/lib/scene.h"

namespace formbench::policy {

std::array<double, LoadFeedbackGains::kCount> LoadFeedbackGains::to_array() const {
  return {k_com,      k_enter, k_gather,   boundary_margin, k_boundary,
          sep_factor, k_sep,   k_obstacle, k_slide,         k_turn};
}

LoadFeedbackGains LoadFeedbackGains::from_array(const std::array<double, kCount>& a) {
  LoadFeedbackGains g;
  g.k_com = a[0];
  g.k_enter = a[1];
  g.k_gather = a[2];
  g.boundary_margin = a[3];
  g.k_boundary = a[4];
  g.sep_factor = a[5];
  g.k_sep = a[6];
  g.k_obstacle = a[7];
  g.k_slide = a[8];
  g.k_turn = a[9];
  return g;
}

const std::array<const char*, LoadFeedbackGains::kCount>& LoadFeedbackGains::names() {
  static const std::array<const char*, kCount> n = {
      "k_com",      "k_enter", "k_gather",   "boundary_margin", "k_boundary",
      "sep_factor", "k_sep",   "k_obstacle", "k_slide",         "k_turn"};
  return n;
}
const std::array<double, LoadFeedbackGains::kCount>& LoadFeedbackGains::lower_bounds() {
  static const std::array<double, kCount> b = {0.2, 0.2, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.5};
  return b;
}
const std::array<double, LoadFeedbackGains::kCount>& LoadFeedbackGains::upper_bounds() {
  static const std::array<double, kCount> b = {20.0, 1.0,   10.0, 0.15, 100.0,
                                               8.0,  100.0, 10.0, 10.0, 20.0};
  return b;
}

LoadFeedbackController::LoadFeedbackController(LoadFeedbackGains gains) : gains_(gains) {}

std::unique_ptr<Controller> LoadFeedbackController::clone() const {
  return std::make_unique<LoadFeedbackController>(gains_);
}

void LoadFeedbackController::reset(const std::vector<std::uint64_t>& episode_seeds, int n) {
  memory_.assign(episode_seeds.size() * static_cast<size_t>(n), Memory{});
}

namespace {
// The robot's motor model: VMAS's step and drag (PhysicsSettings defaults).
constexpr double kDt = 0.1;
constexpr double kDrag = 0.25;
// Per-step decay of the held obstacle push.
constexpr double kPushHold = 0.8;
// Weight of the previous goal direction in the outside robots' smoothing.
constexpr double kGoalSmoothing = 0.6;

// The direction (local frame) of the closest footprint boundary point, refined between the rays
// by fitting a parabola to the readings of the nearest ray and its two neighbours, so that it
// turns smoothly with the robot instead of jumping by 30 degrees.
Vec2 nearest_boundary_direction(const float* rays, int best) {
  const int prev = (best + 11) % 12, next = (best + 1) % 12;
  double offset = 0;
  const double a = rays[prev], b = rays[best], c = rays[next];
  const double curvature = a - 2 * b + c;
  if (a < 1.4 - 1e-5 && c < 1.4 - 1e-5 && curvature > 1e-9)
    offset = std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
  const double ang = 2 * M_PI * (best + offset) / 12;
  return {std::cos(ang), std::sin(ang)};
}

}  // namespace

void LoadFeedbackController::act(const float* obs, const std::vector<int>& slots, int n, int,
                                 float* actions) {
  const size_t dim = static_cast<size_t>(layout_.dimension(n));
  for (size_t s = 0; s < slots.size(); ++s) {
    for (int i = 0; i < n; ++i) {
      const size_t r = s * static_cast<size_t>(n) + static_cast<size_t>(i);
      const float* o = obs + r * dim;
      const size_t m =
          static_cast<size_t>(slots[s]) * static_cast<size_t>(n) + static_cast<size_t>(i);
      Memory* mem = m < memory_.size() ? &memory_[m] : nullptr;
      // Heading from two consecutive observations: VMAS moves p by v dt with the new velocity,
      // so the world displacement and the observed local velocity differ by the rotation.
      const Vec2 p{o[0], o[1]}, v_local{o[2], o[3]};
      double heading = 0;
      const double* known = nullptr;
      if (mem && mem->has_prev) {
        const Vec2 dp = p - mem->prev_pos;
        if (norm(dp) > 1e-4 && norm(v_local) > 1e-3 && std::abs(p.x) < 0.999 &&
            std::abs(p.y) < 0.999) {
          heading = std::atan2(dp.y, dp.x) - std::atan2(v_local.y, v_local.x);
          mem->heading = heading;
          mem->has_heading = true;
        } else if (mem->has_heading) {
          // Odometry from the robot's own turn commands and its motor model (VMAS's DiffDrive
          // sets omega_new = omega_cmd - drag * omega_old, and spheres feel no contact torque).
          mem->heading += mem->ang_vel * kDt;
        }
        if (mem->has_heading) {
          heading = mem->heading;
          known = &heading;
        }
      }
      // Remember where the footprint was last seen (world frame): far away, the object can fall
      // between two rays, and the robot should keep heading for it rather than for the centre.
      const Vec2* target = nullptr;
      if (mem && known) {
        const int rays = 5 + 3 * (n - 1) + 12;
        int best = -1;
        for (int k = 0; k < 12; ++k)
          if (o[rays + k] < 1.4 - 1e-5 && (best < 0 || o[rays + k] < o[rays + best])) best = k;
        if (best >= 0) {
          const Vec2 dir = rotate(nearest_boundary_direction(o + rays, best), heading);
          // Aim a little past the boundary, so the robot ends up inside.
          mem->target = p + dir * (o[rays + best] + 0.05);
          mem->has_target = true;
        }
        if (mem->has_target) target = &mem->target;
      }
      const Vec2 a = act_one(o, n, known, target, mem ? mem->held : nullptr);
      if (mem) {
        mem->prev_pos = p;
        mem->has_prev = true;
        mem->ang_vel = std::clamp(a.y, -1.0, 1.0) - kDrag * mem->ang_vel;
      }
      actions[2 * r] = static_cast<float>(a.x);
      actions[2 * r + 1] = static_cast<float>(a.y);
    }
  }
}

namespace {

// True when a lidar reading along ray k is explained by a teammate (a disc of radius ra at a
// known relative position), so that only obstacles repel an entering robot.
bool is_teammate_hit(const std::vector<Vec2>& dp, double ra, int k, double reading) {
  const double a = 2 * M_PI * k / 12;
  const Vec2 dir{std::cos(a), std::sin(a)};
  for (size_t j = 1; j < dp.size(); ++j) {
    const double along = dot(dp[j], dir);
    const double off = std::abs(cross(dir, dp[j]));
    if (along <= 0 || off > ra + 1e-3) continue;
    const double half_chord = std::sqrt(std::max(0.0, ra * ra - off * off));
    const double hit = along - half_chord;
    if (std::abs(hit - reading) < 2e-3) return true;
    // From inside an overlapping teammate the ray reads 0 or the far side of its disc.
    if (hit < 0 && reading <= along + half_chord + 2e-3) return true;
  }
  return false;
}

}  // namespace

Vec2 LoadFeedbackController::act_one(const float* o, int n, const double* heading,
                                     const Vec2* last_seen, Vec2* held_push) const {
  const LoadFeedbackGains& g = gains_;
  constexpr int kRays = 12;
  constexpr double kLidarRange = 0.35, kFootprintRange = 1.4;
  // Paper layout: p (2), v (2), l (1), (dp, l) per other, 12 lidar, 12 footprint rays, S_load.
  const int others = 5;
  const int lidar = others + 3 * (n - 1);
  const int rays = lidar + kRays;
  const double ra = default_agent_radius(n);
  const double l_self = o[4];
  const Vec2 self_pos{o[0], o[1]};
  const auto ray_dir = [](int k) {
    const double a = 2 * M_PI * k / kRays;
    return Vec2{std::cos(a), std::sin(a)};
  };

  // Relative positions (local frame, i's own at the origin) and loads of the whole team.
  std::vector<Vec2> dp(static_cast<size_t>(n));
  std::vector<double> load(static_cast<size_t>(n));
  load[0] = l_self;
  for (int j = 1; j < n; ++j) {
    const int c = others + 3 * (j - 1);
    dp[static_cast<size_t>(j)] = {o[c], o[c + 1]};
    load[static_cast<size_t>(j)] = o[c + 2];
  }
  int inside = 0;
  double load_sum = 0;
  Vec2 weighted, centroid, inside_centroid;
  for (int j = 0; j < n; ++j) {
    const double l = load[static_cast<size_t>(j)];
    centroid += dp[static_cast<size_t>(j)] / n;
    if (l != 0.0) {
      ++inside;
      load_sum += l;
      weighted += dp[static_cast<size_t>(j)] * l;
      inside_centroid += dp[static_cast<size_t>(j)];
    }
  }
  const bool com_known = inside >= 3 && std::abs(load_sum) > 1e-6;
  const Vec2 com = com_known ? weighted / load_sum : Vec2{};

  Vec2 d;
  if (l_self != 0.0) {
    if (inside == n && com_known) {
      d = (com - centroid) * g.k_com;  // drive the team centroid onto the CoM
    } else if (com_known) {
      d = com * g.k_gather;  // make room: gather around the CoM while others enter
    }
    // Keep off the footprint's edge (rays read the boundary distance in every direction).
    const double margin = ra + g.boundary_margin;
    for (int k = 0; k < kRays; ++k) {
      const double f = o[rays + k];
      if (f < margin) d -= ray_dir(k) * (g.k_boundary * (margin - f));
    }
  } else {
    int best = -1;
    for (int k = 0; k < kRays; ++k)
      if (o[rays + k] < kFootprintRange - 1e-5 && (best < 0 || o[rays + k] < o[rays + best]))
        best = k;
    if (heading && last_seen) {
      // A world point (the nearest boundary hit, or where it was last seen) gives a direction
      // that turns smoothly as the robot turns; a ray's own direction would jump by 30 degrees.
      d = rotate(*last_seen - self_pos, -*heading);
      d = d * (g.k_enter / std::max(norm(d), 1e-9));
    } else if (best >= 0) {
      d = nearest_boundary_direction(o + rays, best) * g.k_enter;
    } else if (inside > 0) {
      const Vec2 c = inside_centroid / inside;
      d = c * (g.k_enter / std::max(norm(c), 1e-9));
    } else if (heading) {
      // Nothing in sight: head for where the footprint was last seen, else for the arena's
      // centre, around which objects are placed.
      d = rotate((last_seen ? *last_seen : Vec2{}) - self_pos, -*heading);
      d = d * (g.k_enter / std::max(norm(d), 1e-9));
    } else {
      // Heading unknown (first step, or pressed into the arena's edge): drive on a curve,
      // which frees the robot and reveals its heading at the next step.
      d = {g.k_enter, 0.0};
    }
    // Obstacles push back and, so that a robot does not stall in front of one, deflect it
    // sideways along the obstacle (to the side its goal lies on, left when straight ahead).
    const Vec2 goal = d;
    Vec2 push;
    for (int k = 0; k < kRays; ++k) {
      const double l = o[lidar + k];
      if (l >= kLidarRange - 1e-5 || is_teammate_hit(dp, ra, k, l)) continue;
      push += ray_dir(k) * ((kLidarRange - l) / kLidarRange);
    }
    // Small obstacles fall between rays as the robot turns; holding the strongest recent push
    // (in the world frame, decaying) keeps the avoidance from switching on and off every step.
    if (heading && held_push) {
      const Vec2 world = rotate(push, *heading);
      *held_push = norm(world) >= kPushHold * norm(*held_push) ? world : *held_push * kPushHold;
      push = rotate(*held_push, -*heading);
    }
    const double p_norm = norm(push);
    if (p_norm > 1e-9) {
      Vec2 side{-push.y / p_norm, push.x / p_norm};
      if (dot(side, goal) < -1e-9) side = -side;
      d += side * (g.k_slide * p_norm) - push * g.k_obstacle;
    }
  }
  // Outside, smooth the goal direction over steps (world frame): the nearest footprint hit and
  // the obstacle readings jump as rays sweep, and an unfiltered goal makes the robot rock back
  // and forth in place.
  if (l_self == 0.0 && heading && held_push) {
    Vec2* filtered = held_push + 1;
    const Vec2 world = rotate(d, *heading);
    *filtered = *filtered * kGoalSmoothing + world * (1 - kGoalSmoothing);
    d = rotate(*filtered, -*heading);
  }
  // Keep clear of teammates.
  const double sep = g.sep_factor * ra;
  for (int j = 1; j < n; ++j) {
    const Vec2 q = dp[static_cast<size_t>(j)];
    const double dist = norm(q);
    if (dist < sep && dist > 1e-9) d -= q * (g.k_sep * (sep - dist) / dist);
  }

  // Unicycle command: turn toward d (or away from it, driving backward, whichever is closer).
  const double speed = norm(d);
  if (speed < 1e-9) return {0.0, 0.0};
  const double phi = std::atan2(d.y, d.x);
  const double c = std::cos(phi);
  double turn = phi;
  // Drive backward only for goals clearly behind: the margin keeps goals abeam (ties at exactly
  // +-90 degrees) from flipping between forward and backward from one step to the next.
  const bool backward = c < -0.25;
  if (backward) turn = std::remainder(phi - M_PI, 2 * M_PI);
  const double v = std::clamp(std::min(speed, 1.0) * (backward ? c : std::max(c, 0.0)), -1.0, 1.0);
  const double w = std::clamp(g.k_turn * turn, -1.0, 1.0);
  return {v, w};
}

nlohmann::json gains_to_json(const LoadFeedbackGains& g) {
  nlohmann::json j = nlohmann::json::object();
  const auto a = g.to_array();
  for (int i = 0; i < LoadFeedbackGains::kCount; ++i)
    j[LoadFeedbackGains::names()[static_cast<size_t>(i)]] = a[static_cast<size_t>(i)];
  return j;
}

LoadFeedbackGains gains_from_json(const nlohmann::json& j, const std::string& source) {
  require(j.is_object(), source + ": gains must be a JSON object");
  const nlohmann::json& g = j.contains("gains") ? j["gains"] : j;
  require(g.is_object(), source + ": gains must be a JSON object");
  auto a = LoadFeedbackGains{}.to_array();
  for (auto it = g.begin(); it != g.end(); ++it) {
    int idx = -1;
    for (int i = 0; i < LoadFeedbackGains::kCount; ++i)
      if (it.key() == LoadFeedbackGains::names()[static_cast<size_t>(i)]) idx = i;
    require(idx >= 0, source + ": unknown gain '" + it.key() + "'");
    require(it.value().is_number() && std::isfinite(it.value().get<double>()),
            source + ": gain '" + it.key() + "' must be a finite number");
    a[static_cast<size_t>(idx)] = it.value().get<double>();
  }
  return LoadFeedbackGains::from_array(a);
}

std::vector<std::string> scripted_controller_names() { return {"load-feedback"}; }

}  // namespace formbench::policy
