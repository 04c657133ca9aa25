#include "formbench/lib/svg.h"

#include <cstdio>
#include <sstream>

namespace formbench {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

SvgWriter::SvgWriter(Box view, double pixels) : view_(view) {
  scale_ = pixels / view.width();
  width_px_ = pixels;
  height_px_ = view.height() * scale_;
}

double SvgWriter::px(double x) const { return (x - view_.min.x) * scale_; }
double SvgWriter::py(double y) const { return (view_.max.y - y) * scale_; }
double SvgWriter::len(double d) const { return d * scale_; }

void SvgWriter::polygon(const Ring& ring, const std::string& stroke, const std::string& fill,
                        double stroke_width, double opacity) {
  std::string pts;
  for (const Vec2& v : ring) pts += num(px(v.x)) + "," + num(py(v.y)) + " ";
  body_ += "<polygon points=\"" + pts + "\" stroke=\"" + stroke + "\" fill=\"" + fill +
           "\" stroke-width=\"" + num(stroke_width) + "\" fill-opacity=\"" + num(opacity) +
           "\"/>\n";
}

void SvgWriter::footprint(const Footprint& f, const std::string& stroke, const std::string& fill) {
  std::string d;
  auto add = [&](const Ring& r) {
    for (size_t i = 0; i < r.size(); ++i)
      d += (i == 0 ? "M" : "L") + num(px(r[i].x)) + "," + num(py(r[i].y)) + " ";
    d += "Z ";
  };
  add(f.outer());
  for (const Ring& h : f.holes()) add(h);
  body_ += "<path d=\"" + d + "\" stroke=\"" + stroke + "\" fill=\"" + fill +
           "\" fill-rule=\"evenodd\" fill-opacity=\"0.25\" stroke-width=\"2\"/>\n";
}

void SvgWriter::circle(Vec2 c, double r, const std::string& stroke, const std::string& fill,
                       double stroke_width) {
  body_ += "<circle cx=\"" + num(px(c.x)) + "\" cy=\"" + num(py(c.y)) + "\" r=\"" + num(len(r)) +
           "\" stroke=\"" + stroke + "\" fill=\"" + fill + "\" stroke-width=\"" +
           num(stroke_width) + "\"/>\n";
}

void SvgWriter::line(Vec2 a, Vec2 b, const std::string& stroke, double stroke_width,
                     const std::string& dash) {
  body_ += "<line x1=\"" + num(px(a.x)) + "\" y1=\"" + num(py(a.y)) + "\" x2=\"" + num(px(b.x)) +
           "\" y2=\"" + num(py(b.y)) + "\" stroke=\"" + stroke + "\" stroke-width=\"" +
           num(stroke_width) + "\"" + (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") +
           "/>\n";
}

void SvgWriter::polyline(const std::vector<Vec2>& pts, const std::string& stroke,
                         double stroke_width) {
  std::string s;
  for (const Vec2& v : pts) s += num(px(v.x)) + "," + num(py(v.y)) + " ";
  body_ += "<polyline points=\"" + s + "\" stroke=\"" + stroke +
           "\" fill=\"none\" stroke-width=\"" + num(stroke_width) + "\"/>\n";
}

void SvgWriter::cross(Vec2 c, double half, const std::string& stroke, double stroke_width) {
  line(c + Vec2{-half, -half}, c + Vec2{half, half}, stroke, stroke_width);
  line(c + Vec2{-half, half}, c + Vec2{half, -half}, stroke, stroke_width);
}

void SvgWriter::obstacle(const Obstacle& o, const std::string& stroke, const std::string& fill) {
  if (o.kind == Obstacle::Kind::kCircle)
    circle(o.circle.center, o.circle.radius, stroke, fill, 1.5);
  else
    polygon(o.box.corners(), stroke, fill, 1.5);
}

void SvgWriter::text(Vec2 at, const std::string& s, double size_px, const std::string& fill) {
  text_px(px(at.x), py(at.y), s, size_px, fill);
}

void SvgWriter::text_px(double x, double y, const std::string& s, double size_px,
                        const std::string& fill) {
  body_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) +
           "\" font-family=\"sans-serif\" font-size=\"" + num(size_px) + "\" fill=\"" + fill +
           "\">" + escape(s) + "</text>\n";
}

std::string SvgWriter::str() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width_px_) + "\" height=\"" +
         num(height_px_) + "\" viewBox=\"0 0 " + num(width_px_) + " " + num(height_px_) +
         "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" + body_ + "</svg>\n";
}

std::string render_scene_svg(const Scene& scene, const std::vector<Vec2>& positions,
                             const std::string& title) {
  SvgWriter svg({{-1.0, -1.0}, {1.0, 1.0}}, 480);
  svg.polygon({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}, "#888", "none", 1.0);
  for (const Obstacle& o : scene.obstacles) svg.obstacle(o, "#000", "#444");
  svg.footprint(scene.footprint, "#f28e2b", "#f28e2b");
  const std::vector<Vec2>& robots = positions.empty() ? scene.starts : positions;
  for (const Vec2& p : robots) svg.circle(p, scene.agent_radius, "#5b2a86", "#9c6ade", 1.0);
  svg.cross(scene.com, 0.025, "#d62728", 2.5);
  svg.text_px(8, 18,
              title.empty() ? env_name(scene.env) + "  N=" + std::to_string(scene.n) +
                                  "  seed=" + std::to_string(scene.seed)
                            : title,
              14);
  return svg.str();
}

}  // namespace formbench
