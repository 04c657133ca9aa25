// The VMAS replica's physics against closed forms, and its sensors against brute force.
#include "formbench/policy/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "formbench/lib/error.h"
#include "formbench/lib/scene.h"
#include "formbench/policy/observation.h"

namespace formbench::policy {
namespace {

// A scene with the given agents and obstacles around a small square footprint.
Scene make_scene(std::vector<Vec2> starts, std::vector<double> headings, double radius,
                 std::vector<Obstacle> obstacles = {}) {
  Scene s;
  s.n = static_cast<int>(starts.size());
  s.agent_radius = radius;
  s.footprint = Footprint(Ring{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}});
  s.com = {0, 0};
  s.starts = std::move(starts);
  s.headings = std::move(headings);
  s.obstacles = std::move(obstacles);
  return s;
}

// RK4 of the unicycle written out by hand: with omega constant, k_i only differ in the heading
// at which cos/sin are evaluated.
Vec2 rk4_by_hand(double th, double v, double w, double dt) {
  const double t1 = th, t2 = th + dt * w / 2, t3 = th + dt * w / 2, t4 = th + dt * w;
  return Vec2{std::cos(t1) + 2 * std::cos(t2) + 2 * std::cos(t3) + std::cos(t4),
              std::sin(t1) + 2 * std::sin(t2) + 2 * std::sin(t3) + std::sin(t4)} *
         (v * dt / 6);
}

// Physics settings come from weights files: values whose rollout would overflow to NaN, never
// finish, or be silently truncated (substeps 2.5, or 1e300 cast to int) are bad input.
TEST(PhysicsSettings, OutOfRangeValuesAreRejected) {
  const auto parse = [](const char* text) {
    return physics_from_json(nlohmann::json::parse(text), "w.safetensors: __metadata__");
  };
  for (const char* bad :
       {R"({"substeps": 1e300})", R"({"substeps": 2.5})", R"({"substeps": 1000000000})",
        R"({"substeps": 0})", R"({"dt": 1e300})", R"({"dt": 0})", R"({"u_range": 1e300})",
        R"({"line_min_dist": 2})", R"({"line_min_dist": -1e-3})", R"({"diff_drive": "vmas-1.4"})",
        R"({"diff_drive": 141})", R"({"broad_phase_skip": 1})", R"({"broad_phase_skip": "yes"})"}) {
    try {
      parse(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("w.safetensors: __metadata__: physics."),
                std::string::npos)
          << e.what();
    }
  }
  const PhysicsSettings s = parse(R"({"substeps": 4, "dt": 0.05, "u_range": 2})");
  EXPECT_EQ(s.substeps, 4);
  EXPECT_DOUBLE_EQ(s.dt, 0.05);
  EXPECT_DOUBLE_EQ(s.u_range, 2);
  // The defaults are VMAS >= 1.4.2 as batched training sees it; every field round-trips.
  EXPECT_EQ(s.line_min_dist, 4 / 6e2);
  EXPECT_EQ(s.diff_drive, DiffDriveModel::kVmas142);
  EXPECT_FALSE(s.broad_phase_skip);
  PhysicsSettings v;
  v.diff_drive = DiffDriveModel::kVmas141;
  v.broad_phase_skip = true;
  v.line_min_dist = 4e-4;
  const nlohmann::json j = physics_to_json(v);
  EXPECT_EQ(j["diff_drive"], "vmas<=1.4.1");
  const PhysicsSettings back = physics_from_json(j, "x");
  EXPECT_EQ(back.diff_drive, DiffDriveModel::kVmas141);
  EXPECT_TRUE(back.broad_phase_skip);
  EXPECT_EQ(back.line_min_dist, 4e-4);
  EXPECT_EQ(physics_to_json(back), j);
}

// VMAS <= 1.4.1's DiffDrive: F = m dxy / dt with no velocity feedback, so each step adds
// F/m dt = dxy = v dt to the velocity and a straight drive settles where
// v_ss = (1 - drag) v_ss + v dt, v_ss = v dt / drag (drag 0.25, dt 0.1: 0.4 v).
TEST(WorldPhysics, LegacyDiffDriveSettlesAtAFractionOfTheCommandedSpeed) {
  PhysicsSettings legacy;
  legacy.diff_drive = DiffDriveModel::kVmas141;
  legacy.arena_half_size = 100;
  const Scene sc = make_scene({{0.0, 0.0}}, {0.0}, 0.05);
  PhysicsSettings current;
  current.arena_half_size = 100;
  World w(sc, legacy), w_new(sc, current);
  w.step({{0.8, 0.0}});
  EXPECT_NEAR(w.agents()[0].vel.x, 0.8 * 0.1, 1e-12);  // one step: v = dxy = v_cmd dt
  for (int t = 0; t < 200; ++t) w.step({{0.8, 0.0}});
  // v_ss = 0.75 v_ss + 0.08: 0.32 = 0.4 of the command. VMAS >= 1.4.2 gives
  // v' = (1 - drag) v + (v dt - v_prev dt) / dt = v_cmd - drag v: v_ss = v_cmd / 1.25 = 0.64.
  EXPECT_NEAR(w.agents()[0].vel.x, 0.32, 1e-9);
  for (int t = 0; t < 200; ++t) w_new.step({{0.8, 0.0}});
  EXPECT_NEAR(w_new.agents()[0].vel.x, 0.64, 1e-9);
  // Torque likewise: omega_ss = 0.4 of the command.
  World r(sc, legacy);
  for (int t = 0; t < 200; ++t) r.step({{0.0, 0.5}});
  EXPECT_NEAR(r.agents()[0].ang_vel, 0.2, 1e-9);
}

// VMAS's broad phase drops an agent-box force only where the centre lies farther from the box's
// centre than r + the circumscribed radius: near a corner, on its diagonal, in the contact band.
TEST(WorldPhysics, BroadPhaseSkipDropsOnlyTheCornerBandForce) {
  const Obstacle box = Obstacle::make_box({0.0, 0.0}, 0.4, 0.2, 0.0);  // corner (0.2, 0.1)
  const double r = 0.05, rc = std::sqrt(0.2 * 0.2 + 0.1 * 0.1);
  const Vec2 diag = Vec2{0.2, 0.1} / rc;
  PhysicsSettings cull;
  cull.broad_phase_skip = true;
  // On the extended diagonal, at surface distance r + 3e-3 (inside the band r + 4/600): the
  // centre distance is rc + r + 3e-3 > rc + r, so the skip fires.
  const Vec2 p = diag * (rc + r + 3e-3);
  EXPECT_GT(norm(sphere_box_force(p, r, box.box, PhysicsSettings{})), 0.01);
  EXPECT_EQ(norm(sphere_box_force(p, r, box.box, cull)), 0.0);
  // Facing the +x side at the same surface distance: within the circumscribed bound, kept.
  const Vec2 q{0.2 + r + 3e-3, 0.0};
  EXPECT_EQ(sphere_box_force(q, r, box.box, cull).x, sphere_box_force(q, r, box.box, {}).x);
  EXPECT_GT(sphere_box_force(q, r, box.box, cull).x, 0.01);
}

TEST(WorldPhysics, WithoutDragOneStepIsTheRk4Unicycle) {
  PhysicsSettings ps;
  ps.drag = 0;
  Scene sc = make_scene({{0.1, -0.2}}, {0.7}, 0.05);
  World w(sc, ps);
  w.mutable_agents()[0].vel = {0.3, -0.4};  // any current velocity is cancelled by the force
  w.mutable_agents()[0].ang_vel = 0.9;
  w.step({{0.8, -0.6}});
  const Vec2 expected = Vec2{0.1, -0.2} + rk4_by_hand(0.7, 0.8, -0.6, 0.1);
  EXPECT_NEAR(w.agents()[0].pos.x, expected.x, 1e-12);
  EXPECT_NEAR(w.agents()[0].pos.y, expected.y, 1e-12);
  EXPECT_NEAR(w.agents()[0].rot, 0.7 - 0.06, 1e-12);
  // And RK4 agrees with the exact circular arc to O(dt^5).
  const double r = 0.8 / -0.6;
  const Vec2 arc{r * (std::sin(0.7 - 0.06) - std::sin(0.7)),
                 -r * (std::cos(0.7 - 0.06) - std::cos(0.7))};
  EXPECT_NEAR(w.agents()[0].pos.x, 0.1 + arc.x, 1e-7);
  EXPECT_NEAR(w.agents()[0].pos.y, -0.2 + arc.y, 1e-7);
}

TEST(WorldPhysics, DragGivesVelocityDisplacementOverDtMinusDragTimesVelocity) {
  PhysicsSettings ps;  // drag 0.25
  Scene sc = make_scene({{0.0, 0.0}}, {-1.2}, 0.05);
  World w(sc, ps);
  const Vec2 v0{0.5, 0.2};
  w.mutable_agents()[0].vel = v0;
  w.mutable_agents()[0].ang_vel = 0.4;
  w.step({{1.5, 0.3}});  // v clamped to u_range = 1
  const Vec2 dxy = rk4_by_hand(-1.2, 1.0, 0.3, 0.1);
  const Vec2 v_expected = dxy / 0.1 - v0 * 0.25;
  EXPECT_NEAR(w.agents()[0].vel.x, v_expected.x, 1e-12);
  EXPECT_NEAR(w.agents()[0].vel.y, v_expected.y, 1e-12);
  EXPECT_NEAR(w.agents()[0].pos.x, v_expected.x * 0.1, 1e-12);
  EXPECT_NEAR(w.agents()[0].ang_vel, 0.3 - 0.25 * 0.4, 1e-12);
}

TEST(WorldPhysics, SphereSphereContactForceMatchesThePenaltyFormula) {
  PhysicsSettings ps;
  // Centres 0.09 apart (direction (0.6, 0.8)), contact distance 0.1: penetration 0.01.
  const Scene sc = make_scene({{0.0, 0.0}, {0.054, 0.072}}, {0, 0}, 0.05);
  World w(sc, ps);
  const std::vector<Vec2> f = w.contact_forces();
  const double magnitude = 100 * std::log(1 + std::exp(0.01 / 1e-3)) * 1e-3;
  EXPECT_NEAR(f[0].x, -magnitude * 0.6, 1e-9);
  EXPECT_NEAR(f[0].y, -magnitude * 0.8, 1e-9);
  EXPECT_NEAR(f[1].x, magnitude * 0.6, 1e-9);
  EXPECT_NEAR(f[1].y, magnitude * 0.8, 1e-9);
  EXPECT_TRUE(w.colliding()[0]);
  // At rest with zero action, one step changes the velocity by F dt / m.
  w.step({{0, 0}, {0, 0}});
  EXPECT_NEAR(w.agents()[0].vel.x, -magnitude * 0.6 * 0.1, 1e-9);
  // Apart: no force, no collision.
  Scene apart = make_scene({{0.0, 0.0}, {0.2, 0.0}}, {0, 0}, 0.05);
  World w2(apart, ps);
  EXPECT_EQ(w2.contact_forces()[0].x, 0.0);
  EXPECT_FALSE(w2.colliding()[0]);
}

TEST(WorldPhysics, SphereBoxContactForceMatchesThePenaltyFormula) {
  PhysicsSettings ps;
  // Box 0.4 x 0.2 centred at (0.5, 0), rotated by 90 degrees: it spans x in [0.4, 0.6].
  const Obstacle box = Obstacle::make_box({0.5, 0.0}, 0.4, 0.2, M_PI / 2);
  Scene sc = make_scene({{0.36, 0.05}}, {0}, 0.05, {box});  // 0.04 from the face x = 0.4
  World w(sc, ps);
  const Vec2 f = w.contact_forces()[0];
  // Penetration (r + LINE_MIN_DIST) - gap = 0.05 + 4/600 - 0.04, pushed along -x.
  const double magnitude = 100 * std::log(1 + std::exp((0.05 + 4.0 / 600 - 0.04) / 1e-3)) * 1e-3;
  EXPECT_NEAR(f.x, -magnitude, 1e-9);
  EXPECT_NEAR(f.y, 0.0, 1e-9);
  EXPECT_TRUE(w.colliding()[0]);
}

TEST(WorldPhysics, RobotsNeverLeaveTheArena) {
  const Scene sc = make_scene({{0.9, 0.9}, {-0.9, -0.95}, {0.0, 0.97}}, {0.3, -2.5, 1.6}, 0.05);
  World w(sc, PhysicsSettings{});
  for (int t = 0; t < 200; ++t) {
    w.step({{1, 0.05}, {1, 0}, {1, -0.02}});
    for (const AgentState& a : w.agents()) {
      ASSERT_LE(std::abs(a.pos.x), 1.0);
      ASSERT_LE(std::abs(a.pos.y), 1.0);
    }
  }
  EXPECT_DOUBLE_EQ(w.agents()[0].pos.x, 1.0);  // pressed into the wall
}

// VMAS's lidar from inside a body: a disc reads negative values on the rays with a component
// towards its centre (minus the distance to its boundary behind the origin) and nothing on the
// others; a box is invisible from inside.
TEST(WorldSensors, LidarFromInsideBodiesReadsAsVmas) {
  // Agent 0 at the origin, heading 0; agent 1 (r = 0.05) 0.03 away along +x.
  const Scene sc = make_scene({{0.0, 0.0}, {0.03, 0.0}}, {0.0, 0.0}, 0.05);
  const World w(sc, PhysicsSettings{});
  const std::vector<double> l = lidar_scan(w, 0, 12, 0.35);
  for (int k = 0; k < 12; ++k) {
    const double ang = 2 * M_PI * k / 12;
    const double t = 0.03 * std::cos(ang);  // projection of the centre on the ray
    const double d = 0.03 * std::abs(std::sin(ang));
    if (t > 0)  // ahead: |u1| - m = t - sqrt(r^2 - d^2) < 0
      EXPECT_NEAR(l[static_cast<size_t>(k)], t - std::sqrt(0.05 * 0.05 - d * d), 1e-15) << k;
    else
      EXPECT_EQ(l[static_cast<size_t>(k)], 0.35) << k;
  }
  EXPECT_LT(l[0], 0);
  EXPECT_NEAR(l[0], 0.03 - 0.05, 1e-15);
  // Inside a box: invisible, even with the box's far side within range.
  const Scene inbox =
      make_scene({{0.0, 0.0}}, {0.3}, 0.05, {Obstacle::make_box({0.0, 0.0}, 0.2, 0.1, 0.2)});
  const World wb(inbox, PhysicsSettings{});
  for (double v : lidar_scan(wb, 0, 12, 0.35)) EXPECT_EQ(v, 0.35);
  // From outside the same box is seen at its entry distance: 0.2 ahead of the -x face.
  const Scene outside =
      make_scene({{-0.3, 0.0}}, {0.0}, 0.05, {Obstacle::make_box({0.0, 0.0}, 0.2, 0.1, 0.0)});
  const World wo(outside, PhysicsSettings{});
  EXPECT_NEAR(lidar_scan(wo, 0, 12, 0.35)[0], 0.2, 1e-15);
}

// Brute force: march along the ray in tiny steps until the point enters a body / crosses the
// footprint boundary.
double march(const std::function<bool(Vec2)>& hit, Vec2 o, Vec2 d, double range, double step) {
  for (double t = 0; t <= range; t += step)
    if (hit(o + d * t)) return t;
  return range;
}

TEST(WorldSensors, LidarAndFootprintRaysMatchBruteForceOnRandomScenes) {
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const Env env = seed % 2 ? Env::kE5 : Env::kE3;
    const Scene sc = generate_scene(env, 5, seed);
    const World w(sc, PhysicsSettings{});
    for (int i = 0; i < sc.n; ++i) {
      const AgentState& a = w.agents()[static_cast<size_t>(i)];
      const std::vector<double> lidar = lidar_scan(w, i, 12, 0.35);
      const std::vector<double> rays = footprint_scan(w, i, 12, 1.4);
      const bool start_inside = sc.footprint.contains(a.pos);
      for (int k = 0; k < 12; ++k) {
        const double ang = a.rot + 2 * M_PI * k / 12;
        const Vec2 d{std::cos(ang), std::sin(ang)};
        const double step = 2e-4;
        const double bl = march(
            [&](Vec2 p) {
              for (const Obstacle& o : sc.obstacles)
                if (o.distance(p) == 0) return true;
              for (int j = 0; j < sc.n; ++j)
                if (j != i &&
                    distance(p, w.agents()[static_cast<size_t>(j)].pos) <= sc.agent_radius)
                  return true;
              return false;
            },
            a.pos, d, 0.35, step);
        EXPECT_NEAR(lidar[static_cast<size_t>(k)], bl, 2 * step)
            << "seed " << seed << " agent " << i << " ray " << k;
        const double bf = march([&](Vec2 p) { return sc.footprint.contains(p) != start_inside; },
                                a.pos, d, 1.4, step);
        EXPECT_NEAR(rays[static_cast<size_t>(k)], bf, 2 * step)
            << "seed " << seed << " agent " << i << " ray " << k;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 6 * 5 * 12);
}

}  // namespace
}  // namespace formbench::policy
