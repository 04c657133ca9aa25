#include "formbench/baselines/figure.h"

#include <algorithm>

#include "formbench/lib/svg.h"

namespace formbench::baselines {

std::string render_formations_svg(const Footprint& footprint, Vec2 com,
                                  const std::vector<FormationPanel>& panels, double robot_radius) {
  // Each panel shows the footprint's box plus the robots, with a margin; panels sit side by
  // side, shifted by the panel width, in one world-coordinate view.
  Box b = footprint.bounding_box();
  for (const FormationPanel& p : panels)
    for (const Vec2& q : p.positions) {
      b.min = {std::min(b.min.x, q.x), std::min(b.min.y, q.y)};
      b.max = {std::max(b.max.x, q.x), std::max(b.max.y, q.y)};
    }
  const double margin = 0.15 * std::max(b.width(), b.height()) + robot_radius;
  b.min -= Vec2{margin, margin};
  b.max += Vec2{margin, 1.6 * margin};  // room for the title
  const int count = std::max<int>(1, static_cast<int>(panels.size()));
  const double w = b.width();
  Box view{b.min, {b.min.x + count * w, b.max.y}};
  SvgWriter svg(view, 360.0 * count);
  const double mark = 0.04 * std::max(b.width(), b.height());
  for (int k = 0; k < static_cast<int>(panels.size()); ++k) {
    const Vec2 off{k * w, 0};
    const FormationPanel& p = panels[k];
    svg.footprint(footprint.translated(off), "#f28e2b", "#f28e2b");
    Vec2 mean{};
    for (const Vec2& q : p.positions) {
      svg.circle(q + off, robot_radius, "#5b2a86", "#9c6ade", 1.0);
      mean += q;
    }
    svg.cross(com + off, mark, "#d62728", 2.5);
    if (!p.positions.empty()) svg.cross(mean / p.positions.size() + off, mark, "#1f77b4", 2.0);
    svg.text(Vec2{b.min.x + 0.05 * w, b.max.y - 0.6 * margin} + off, p.title, 14);
  }
  svg.text(Vec2{b.min.x + 0.05 * w, b.min.y + 0.3 * margin}, "red: CoM   blue: robots' centroid",
           11, "#444");
  return svg.str();
}

}  // namespace formbench::baselines
