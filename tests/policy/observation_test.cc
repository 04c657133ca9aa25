// Observations of a hand-built 3-robot scene, every entry computed here by hand.
#include "formbench/policy/observation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formbench/lib/error.h"
#include "formbench/lib/load_model.h"
#include "test_helpers.h"

namespace formbench::policy {
namespace {

Vec2 to_local(Vec2 v, double rot) {
  return {std::cos(rot) * v.x + std::sin(rot) * v.y, -std::sin(rot) * v.x + std::cos(rot) * v.y};
}

// Distance from p along d to the boundary of the square [-0.5, 0.5]^2 when p is inside it.
double square_exit(Vec2 p, Vec2 d) {
  double t = 1e9;
  if (d.x > 1e-12) t = std::min(t, (0.5 - p.x) / d.x);
  if (d.x < -1e-12) t = std::min(t, (-0.5 - p.x) / d.x);
  if (d.y > 1e-12) t = std::min(t, (0.5 - p.y) / d.y);
  if (d.y < -1e-12) t = std::min(t, (-0.5 - p.y) / d.y);
  return t;
}

TEST(Observation, PaperLayoutHasDimension3NPlus27) {
  for (int n : {3, 5, 10, 15, 20}) EXPECT_EQ(ObservationLayout::paper().dimension(n), 3 * n + 27);
  const ObservationLayout round =
      ObservationLayout::from_json(ObservationLayout::paper().to_json(), "x");
  EXPECT_EQ(round.to_json(), ObservationLayout::paper().to_json());
}

TEST(Observation, HandBuiltThreeRobotScene) {
  // Square footprint, CoM at the origin; robots relative to the CoM at (0.2, 0), (-0.1, 0.1),
  // (-0.1, -0.25): equilibrium gives l0 = 1/3 (x row), l1 = 2.5 l2 (y row), so loads 7/21,
  // 10/21, 4/21, and S_load = 2 cos^10 with cos = (1/3) / (||L|| / sqrt(3)).
  Scene s;
  s.n = 3;
  s.agent_radius = 0.05;
  s.footprint = Footprint(Ring{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}});
  s.com = {0, 0};
  const Vec2 p0{0.2, 0}, p1{-0.1, 0.1}, p2{-0.1, -0.25};
  const double th0 = std::atan2(p1.y - p0.y, p1.x - p0.x);  // ray 0 of agent 0 points at agent 1
  s.starts = {p0, p1, p2};
  s.headings = {th0, 0.4, -2.0};
  World w(s, PhysicsSettings{});
  w.mutable_agents()[0].vel = {0.3, -0.1};
  w.mutable_agents()[1].vel = {-0.2, 0.05};
  const LoadResult loads = evaluate_loads(s.footprint, s.com, w.positions());
  const double l[3] = {7.0 / 21, 10.0 / 21, 4.0 / 21};
  for (int i = 0; i < 3; ++i) ASSERT_NEAR(loads.loads[static_cast<size_t>(i)], l[i], 1e-8);
  const double norm_l = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
  const double s_load = 2 * std::pow((1.0 / 3) / (norm_l / std::sqrt(3.0)), 10);

  const ObservationLayout layout = ObservationLayout::paper();
  std::vector<float> obs(3 * 36);
  build_observations(w, loads, layout, obs.data());

  // Agent 0, entry by entry.
  std::vector<double> e;
  e.push_back(p0.x);
  e.push_back(p0.y);
  const Vec2 v0 = to_local({0.3, -0.1}, th0);
  e.push_back(v0.x);
  e.push_back(v0.y);
  e.push_back(l[0]);
  const Vec2 d01 = to_local(p1 - p0, th0), d02 = to_local(p2 - p0, th0);
  e.push_back(d01.x);
  e.push_back(d01.y);
  e.push_back(l[1]);
  e.push_back(d02.x);
  e.push_back(d02.y);
  e.push_back(l[2]);
  // Lidar: ray 0 hits agent 1 head-on; ray 2 (60 degrees CCW) grazes agent 2; others miss.
  const double dist01 = norm(p1 - p0);
  std::vector<double> lidar(12, 0.35);
  lidar[0] = dist01 - 0.05;
  {
    const double a = th0 + 2 * M_PI * 2 / 12;
    const Vec2 d{std::cos(a), std::sin(a)};
    const Vec2 b = p2 - p0;
    const double along = dot(b, d), off = std::abs(cross(d, b));
    ASSERT_LT(off, 0.05);
    lidar[2] = along - std::sqrt(0.05 * 0.05 - off * off);
    ASSERT_LT(lidar[2], 0.35);
  }
  for (double v : lidar) e.push_back(v);
  for (int k = 0; k < 12; ++k) {
    const double a = th0 + 2 * M_PI * k / 12;
    e.push_back(std::min(1.4, square_exit(p0, {std::cos(a), std::sin(a)})));
  }
  e.push_back(s_load);
  ASSERT_EQ(e.size(), 36u);
  for (size_t k = 0; k < 36; ++k) EXPECT_NEAR(obs[k], e[k], 2e-6) << "agent 0 entry " << k;

  // Agent 1: others in index order (0, then 2), in its frame rotated by 0.4.
  const float* o1 = obs.data() + 36;
  const Vec2 v1 = to_local({-0.2, 0.05}, 0.4);
  EXPECT_NEAR(o1[2], v1.x, 1e-7);
  EXPECT_NEAR(o1[3], v1.y, 1e-7);
  EXPECT_NEAR(o1[4], l[1], 1e-7);
  const Vec2 d10 = to_local(p0 - p1, 0.4), d12 = to_local(p2 - p1, 0.4);
  EXPECT_NEAR(o1[5], d10.x, 1e-7);
  EXPECT_NEAR(o1[6], d10.y, 1e-7);
  EXPECT_NEAR(o1[7], l[0], 1e-7);
  EXPECT_NEAR(o1[8], d12.x, 1e-7);
  EXPECT_NEAR(o1[9], d12.y, 1e-7);
  EXPECT_NEAR(o1[10], l[2], 1e-7);
  EXPECT_NEAR(o1[35], s_load, 1e-6);
}

TEST(Observation, LayoutFromMetadataReordersAndExtends) {
  const nlohmann::json j = nlohmann::json::parse(R"({"fields": [
      {"field": "s_load"}, {"field": "self_heading_vec"}, {"field": "com_rel", "frame": "world"},
      {"field": "others", "items": ["dist", "load"]}]})");
  const ObservationLayout l = ObservationLayout::from_json(j, "meta");
  EXPECT_EQ(l.dimension(4), 1 + 2 + 2 + 2 * 3);
  EXPECT_THROW(ObservationLayout::from_json(
                   nlohmann::json::parse(R"({"fields": [{"field": "nope"}]})"), "m"),
               InputError);
  EXPECT_THROW(ObservationLayout::from_json(
                   nlohmann::json::parse(R"({"fields": [{"field": "lidar", "rays": 0}]})"), "m"),
               InputError);
  // 2^32 + 12 rays was read as 12 (get<int> wraps) and accepted.
  EXPECT_THROW(
      ObservationLayout::from_json(
          nlohmann::json::parse(R"({"fields": [{"field": "lidar", "rays": 4294967308}]})"), "m"),
      InputError);
  Scene s;
  s.n = 2;
  s.agent_radius = 0.05;
  s.footprint = Footprint(Ring{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}});
  s.com = {0.1, 0.0};
  s.starts = {{0.3, 0.2}, {-0.3, 0.2}};
  s.headings = {1.0, 0.0};
  const World w(s, PhysicsSettings{});
  const ObservationLayout l2 = ObservationLayout::from_json(j, "meta");
  const LoadResult loads = evaluate_loads(s.footprint, s.com, w.positions());
  std::vector<float> obs(static_cast<size_t>(2 * l2.dimension(2)));
  build_observations(w, loads, l2, obs.data());
  EXPECT_NEAR(obs[0], loads.s_load, 1e-6);
  EXPECT_NEAR(obs[1], std::cos(1.0), 1e-7);
  EXPECT_NEAR(obs[2], std::sin(1.0), 1e-7);
  EXPECT_NEAR(obs[3], 0.1 - 0.3, 1e-7);
  EXPECT_NEAR(obs[4], -0.2, 1e-7);
  EXPECT_NEAR(obs[5], 0.6, 1e-7);
  EXPECT_NEAR(obs[6], loads.loads[1], 1e-7);
}

}  // namespace
}  // namespace formbench::policy
