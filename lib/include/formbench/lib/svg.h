// A tiny SVG writer for formbench's figures (scenes, formations, trajectories). World
// coordinates go in; y is flipped so that figures look like the paper's plots.
#pragma once

#include <string>
#include <vector>

#include "formbench/lib/geometry.h"
#include "formbench/lib/scene.h"

namespace formbench {

class SvgWriter {
 public:
  // view: the world box shown; pixels: width of the image (height follows the aspect).
  SvgWriter(Box view, double pixels = 480);

  void polygon(const Ring& ring, const std::string& stroke, const std::string& fill,
               double stroke_width = 1.5, double opacity = 1.0);
  // Outer ring and holes as one path with even-odd fill, so cavities show as holes.
  void footprint(const Footprint& f, const std::string& stroke, const std::string& fill);
  void circle(Vec2 c, double r, const std::string& stroke, const std::string& fill,
              double stroke_width = 1.0);
  void line(Vec2 a, Vec2 b, const std::string& stroke, double stroke_width = 1.0,
            const std::string& dash = "");
  void polyline(const std::vector<Vec2>& pts, const std::string& stroke, double stroke_width = 1.0);
  void cross(Vec2 c, double half, const std::string& stroke, double stroke_width = 2.0);
  void obstacle(const Obstacle& o, const std::string& stroke, const std::string& fill);
  void text(Vec2 at, const std::string& s, double size_px = 12, const std::string& fill = "#000");
  // Text placed in pixel coordinates (for titles and legends).
  void text_px(double x, double y, const std::string& s, double size_px = 12,
               const std::string& fill = "#000");

  std::string str() const;

 private:
  double px(double x) const;
  double py(double y) const;
  double len(double d) const;
  Box view_;
  double scale_;
  double width_px_, height_px_;
  std::string body_;
};

// The paper's Fig. 4 style: footprint (orange), CoM (red cross), obstacles (black), robots
// (purple circles) at the given positions (the scene's starts when positions is empty).
std::string render_scene_svg(const Scene& scene, const std::vector<Vec2>& positions = {},
                             const std::string& title = "");

}  // namespace formbench
