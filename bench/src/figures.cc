#include "formbench/bench/figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/limits.h"
#include "formbench/lib/svg.h"

namespace formbench::bench {
namespace {

// The smallest square box holding every point, with a margin, so figures keep the aspect.
Box view_of(const std::vector<Vec2>& pts, double margin) {
  Box b{pts.front(), pts.front()};
  for (const Vec2& p : pts) {
    b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y)};
    b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y)};
  }
  const double half = 0.5 * std::max(b.width(), b.height()) + margin;
  const Vec2 c = b.center();
  return {{c.x - half, c.y - half}, {c.x + half, c.y + half}};
}

void add_footprint_points(const Footprint& f, std::vector<Vec2>* pts) {
  const Box b = f.bounding_box();
  pts->push_back(b.min);
  pts->push_back(b.max);
}

}  // namespace

double l1_transport_cost(const std::vector<Vec2>& from, const std::vector<Vec2>& to) {
  if (from.size() != to.size())
    throw std::invalid_argument("l1_transport_cost: formations of different sizes");
  double sum = 0;
  for (std::size_t i = 0; i < from.size(); ++i)
    sum += std::abs(from[i].x - to[i].x) + std::abs(from[i].y - to[i].y);
  return sum;
}

std::string render_formation_svg(const Footprint& footprint, Vec2 com,
                                 const std::vector<Vec2>& formation,
                                 const std::vector<Vec2>& optimal, double agent_radius,
                                 const std::string& title) {
  if (!optimal.empty() && optimal.size() != formation.size())
    throw std::invalid_argument("render_formation_svg: formations of different sizes");
  std::vector<Vec2> pts = formation;
  pts.insert(pts.end(), optimal.begin(), optimal.end());
  add_footprint_points(footprint, &pts);
  SvgWriter svg(view_of(pts, 2.0 * agent_radius + 0.05), 480);
  svg.footprint(footprint, "#f28e2b", "#f28e2b");
  // L1 transport paths first, so robots are drawn on top: horizontal leg, then vertical leg.
  for (std::size_t i = 0; i < optimal.size(); ++i) {
    const Vec2 corner{optimal[i].x, formation[i].y};
    svg.line(formation[i], corner, "#1f77b4", 1.5, "5,3");
    svg.line(corner, optimal[i], "#1f77b4", 1.5, "5,3");
  }
  for (const Vec2& p : optimal) svg.circle(p, agent_radius, "#2ca02c", "none", 2.0);
  for (const Vec2& p : formation) svg.circle(p, agent_radius, "#5b2a86", "#9c6ade", 1.0);
  svg.cross(com, 0.025, "#d62728", 2.5);
  svg.text_px(8, 18, title, 13);
  std::string legend = "purple: formation";
  if (!optimal.empty())
    legend += fmt::format("   green: closest optimal   dashed: L1 paths, total {:.3f}",
                          l1_transport_cost(formation, optimal));
  svg.text_px(8, 472, legend, 11, "#333");
  return svg.str();
}

std::string render_trajectory_svg(const Scene& scene,
                                  const std::vector<std::vector<Vec2>>& trajectories,
                                  const std::string& title) {
  static const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                        "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  SvgWriter svg({{-1.0, -1.0}, {1.0, 1.0}}, 480);
  svg.polygon({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}, "#888", "none", 1.0);
  for (const Obstacle& o : scene.obstacles) svg.obstacle(o, "#000", "#444");
  svg.footprint(scene.footprint, "#f28e2b", "#f28e2b");
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    const auto& path = trajectories[i];
    if (path.empty()) continue;
    const std::string color = kColors[i % 10];
    svg.polyline(path, color, 1.5);
    svg.circle(path.front(), scene.agent_radius, color, "none", 1.0);
    svg.circle(path.back(), scene.agent_radius, color, color, 1.0);
  }
  svg.cross(scene.com, 0.025, "#d62728", 2.5);
  svg.text_px(8, 18, title, 13);
  return svg.str();
}

std::vector<Vec2> points_from_json(const nlohmann::json& a, const std::string& where) {
  require(a.is_array(), where + ": expected an array of [x, y] points");
  std::vector<Vec2> out;
  for (const nlohmann::json& p : a) {
    require(p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number(),
            where + ": expected [x, y] points");
    const Vec2 v{p[0].get<double>(), p[1].get<double>()};
    require(is_finite(v), where + ": non-finite coordinate");
    require(std::abs(v.x) <= kMaxCoordinate && std::abs(v.y) <= kMaxCoordinate,
            where + ": coordinate out of range (|value| > 1e9)");
    out.push_back(v);
  }
  return out;
}

std::vector<std::vector<Vec2>> read_trajectories(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  require(j.is_object() && j.contains("trajectories") && j["trajectories"].is_array(),
          path + ": no \"trajectories\" array");
  std::vector<std::vector<Vec2>> paths;
  for (const nlohmann::json& p : j["trajectories"]) paths.push_back(points_from_json(p, path));
  return paths;
}

}  // namespace formbench::bench
