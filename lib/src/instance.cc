#include "formbench/lib/instance.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formbench/lib/error.h"
#include "formbench/lib/io.h"

namespace formbench {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

double number(const json& j, const std::string& source, const std::string& where) {
  if (!j.is_number()) fail(source, where + " must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(source, where + " is not finite");
  return v;
}

// Coordinates are metres; beyond this magnitude sums of squares over a team overflow or lose
// every significant digit (the load model and the MILP's exact bounds), so they are refused.
constexpr double kMaxCoordinate = 1e9;

double coordinate(const json& j, const std::string& source, const std::string& where) {
  const double v = number(j, source, where);
  if (std::abs(v) > kMaxCoordinate) fail(source, where + " is out of range (|value| > 1e9)");
  return v;
}

Vec2 point(const json& j, const std::string& source, const std::string& where) {
  if (!j.is_array() || j.size() != 2) fail(source, where + " must be an [x, y] pair");
  return {coordinate(j[0], source, where + "[0]"), coordinate(j[1], source, where + "[1]")};
}

Ring ring(const json& j, const std::string& source, const std::string& where) {
  if (!j.is_array()) fail(source, where + " must be a list of [x, y] points");
  Ring r;
  for (size_t i = 0; i < j.size(); ++i)
    r.push_back(point(j[i], source, where + "[" + std::to_string(i) + "]"));
  // Accept a closed ring (first point repeated at the end) as well.
  if (r.size() > 1 && r.front() == r.back()) r.pop_back();
  return r;
}

Footprint parse_footprint(const json& j, const std::string& source) {
  if (!j.is_object()) fail(source, "\"footprint\" must be an object");
  const bool has_rects = j.contains("rectangles"), has_poly = j.contains("polygon");
  if (has_rects == has_poly)
    fail(source, "\"footprint\" needs exactly one of \"rectangles\" or \"polygon\"");
  try {
    if (has_rects) {
      const json& rs = j["rectangles"];
      if (!rs.is_array() || rs.empty())
        fail(source, "footprint.rectangles must be a non-empty list of [xmin, ymin, xmax, ymax]");
      std::vector<Rect> rects;
      for (size_t i = 0; i < rs.size(); ++i) {
        const std::string w = "footprint.rectangles[" + std::to_string(i) + "]";
        if (!rs[i].is_array() || rs[i].size() != 4)
          fail(source, w + " must be [xmin, ymin, xmax, ymax]");
        rects.push_back({coordinate(rs[i][0], source, w), coordinate(rs[i][1], source, w),
                         coordinate(rs[i][2], source, w), coordinate(rs[i][3], source, w)});
      }
      return Footprint::from_rectangles(rects);
    }
    const json& p = j["polygon"];
    if (!p.is_object() || !p.contains("outer"))
      fail(source, "footprint.polygon must be an object with \"outer\" (and optional \"holes\")");
    Ring outer = ring(p["outer"], source, "footprint.polygon.outer");
    std::vector<Ring> holes;
    if (p.contains("holes")) {
      if (!p["holes"].is_array()) fail(source, "footprint.polygon.holes must be a list of rings");
      for (size_t k = 0; k < p["holes"].size(); ++k)
        holes.push_back(
            ring(p["holes"][k], source, "footprint.polygon.holes[" + std::to_string(k) + "]"));
    }
    return Footprint(std::move(outer), std::move(holes));
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(source + ":", 0) == 0) throw;
    fail(source, "footprint: " + msg);
  }
}

json ring_json(const Ring& r) {
  json a = json::array();
  for (const Vec2& v : r) a.push_back({v.x, v.y});
  return a;
}

json obstacle_json(const Obstacle& o) {
  if (o.kind == Obstacle::Kind::kCircle)
    return {{"circle",
             {{"center", {o.circle.center.x, o.circle.center.y}}, {"radius", o.circle.radius}}}};
  return {{"box",
           {{"center", {o.box.center.x, o.box.center.y}},
            {"width", o.box.width},
            {"height", o.box.height},
            {"angle", o.box.angle}}}};
}

Obstacle parse_obstacle(const json& j, const std::string& source, const std::string& where) {
  if (j.is_object() && j.contains("circle")) {
    const json& c = j["circle"];
    if (!c.is_object() || !c.contains("center") || !c.contains("radius"))
      fail(source, where + ".circle needs \"center\" and \"radius\"");
    const double r = number(c["radius"], source, where + ".circle.radius");
    if (r <= 0) fail(source, where + ".circle.radius must be positive");
    return Obstacle::make_circle(point(c["center"], source, where + ".circle.center"), r);
  }
  if (j.is_object() && j.contains("box")) {
    const json& b = j["box"];
    for (const char* k : {"center", "width", "height"})
      if (!b.is_object() || !b.contains(k)) fail(source, where + ".box needs \"" + k + "\"");
    const double w = number(b["width"], source, where + ".box.width");
    const double h = number(b["height"], source, where + ".box.height");
    if (w <= 0 || h <= 0) fail(source, where + ".box width and height must be positive");
    const double a = b.contains("angle") ? number(b["angle"], source, where + ".box.angle") : 0.0;
    return Obstacle::make_box(point(b["center"], source, where + ".box.center"), w, h, a);
  }
  fail(source, where + " must be {\"circle\": ...} or {\"box\": ...}");
}

}  // namespace

Instance parse_instance(const json& j, const std::string& source) {
  if (!j.is_object()) fail(source, "an instance must be a JSON object");
  if (!j.contains("footprint")) fail(source, "missing key \"footprint\"");
  if (!j.contains("robots")) fail(source, "missing key \"robots\"");
  Instance inst;
  inst.footprint = parse_footprint(j["footprint"], source);
  const json& rs = j["robots"];
  if (!rs.is_array()) fail(source, "\"robots\" must be a list of [x, y] positions");
  if (rs.empty()) fail(source, "\"robots\" is empty (need at least one robot)");
  for (size_t i = 0; i < rs.size(); ++i)
    inst.robots.push_back(point(rs[i], source, "robots[" + std::to_string(i) + "]"));
  inst.com = j.contains("com") ? point(j["com"], source, "com") : inst.footprint.centroid();
  const int n = static_cast<int>(inst.robots.size());
  if (j.contains("spacing")) {
    inst.spacing = number(j["spacing"], source, "spacing");
    if (inst.spacing < 0) fail(source, "spacing must be non-negative");
  } else {
    inst.spacing = 2.0 * default_agent_radius(n);
  }
  if (j.contains("obstacles")) {
    if (!j["obstacles"].is_array()) fail(source, "\"obstacles\" must be a list");
    for (size_t k = 0; k < j["obstacles"].size(); ++k)
      inst.obstacles.push_back(
          parse_obstacle(j["obstacles"][k], source, "obstacles[" + std::to_string(k) + "]"));
  }
  return inst;
}

json read_json_file(const std::string& path) {
  const std::string text = read_input_file(path);
  try {
    return json::parse(text);
  } catch (const json::out_of_range&) {
    // nlohmann rejects numbers beyond double range (e.g. 1e999): they would be infinite.
    throw InputError(path + ": a number is not finite (out of double range)");
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's message: "[json.exception.parse_error.101] parse error at line 1, column 2: ..."
    const auto pos = what.find("parse error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw InputError(path + ": malformed JSON: " + what);
  }
}

Instance read_instance(const std::string& path) {
  return parse_instance(read_json_file(path), path);
}

json footprint_to_json(const Footprint& f) {
  if (f.is_rectangle_union()) {
    json rs = json::array();
    for (const Rect& r : f.rectangles()) rs.push_back({r.xmin, r.ymin, r.xmax, r.ymax});
    return {{"rectangles", rs}};
  }
  json holes = json::array();
  for (const Ring& h : f.holes()) holes.push_back(ring_json(h));
  return {{"polygon", {{"outer", ring_json(f.outer())}, {"holes", holes}}}};
}

json instance_to_json(const Instance& inst) {
  json j;
  j["footprint"] = footprint_to_json(inst.footprint);
  j["com"] = {inst.com.x, inst.com.y};
  j["robots"] = ring_json(inst.robots);
  j["spacing"] = inst.spacing;
  if (!inst.obstacles.empty()) {
    j["obstacles"] = json::array();
    for (const Obstacle& o : inst.obstacles) j["obstacles"].push_back(obstacle_json(o));
  }
  return j;
}

Instance scene_instance(const Scene& scene) {
  Instance inst;
  inst.footprint = scene.footprint;
  inst.com = scene.com;
  inst.robots = scene.starts;
  inst.spacing = 2.0 * scene.agent_radius;
  inst.obstacles = scene.obstacles;
  return inst;
}

json scene_to_json(const Scene& scene) {
  json j = instance_to_json(scene_instance(scene));
  j["env"] = env_name(scene.env);
  j["seed"] = scene.seed;
  j["n"] = scene.n;
  j["agent_radius"] = scene.agent_radius;
  j["object_size"] = scene.object_size;
  j["headings"] = scene.headings;
  if (!j.contains("obstacles")) j["obstacles"] = json::array();
  return j;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  write_file_atomic(path, text);
}

}  // namespace formbench
