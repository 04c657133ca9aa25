#include "formbench/policy/vmas_case.h"

#include <cmath>

#include "formbench/lib/error.h"
#include "formbench/policy/observation.h"

namespace formbench::policy {
namespace {

constexpr double kMaxCoordinate = 1e6;

class CaseReader {
 public:
  explicit CaseReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(source_ + ": " + where + " " + what);
  }

  double number(const nlohmann::json& v, const std::string& where, double lo, double hi) const {
    if (!v.is_number()) fail(where, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(where, "is out of range [" + fmt(lo) + ", " + fmt(hi) + "] (" + v.dump() + ")");
    return x;
  }

  int integer(const nlohmann::json& v, const std::string& where, int lo, int hi) const {
    if (!v.is_number_integer()) fail(where, "must be an integer");
    const long long x =
        v.is_number_unsigned()
            ? static_cast<long long>(std::min<std::uint64_t>(v.get<std::uint64_t>(), 1ULL << 62))
            : v.get<long long>();
    if (x < lo || x > hi)
      fail(where, "is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(x);
  }

  const nlohmann::json& array(const nlohmann::json& v, const std::string& where,
                              long expected = -1) const {
    if (!v.is_array()) fail(where, "must be an array");
    if (expected >= 0 && static_cast<long>(v.size()) != expected)
      fail(where, "must have " + std::to_string(expected) + " entries (it has " +
                      std::to_string(v.size()) + ")");
    return v;
  }

  // [x, y] within the coordinate bound.
  Vec2 point(const nlohmann::json& v, const std::string& where) const {
    array(v, where, 2);
    return {number(v[0], where + "[0]", -kMaxCoordinate, kMaxCoordinate),
            number(v[1], where + "[1]", -kMaxCoordinate, kMaxCoordinate)};
  }

 private:
  static std::string fmt(double x) { return nlohmann::json(x).dump(); }
  std::string source_;
};

}  // namespace

VmasCase parse_vmas_case(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source + ": not valid JSON");
  }
  const CaseReader rd(source);
  if (!j.is_object()) rd.fail("the case", "must be a JSON object");
  static const char* const kKeys[] = {"name",       "note",        "n",       "radius", "steps",
                                      "starts",     "headings",    "circles", "boxes",  "actions",
                                      "lidar_rays", "lidar_range", "physics"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : kKeys) known = known || it.key() == k;
    if (!known) rd.fail("key '" + it.key() + "'", "is unknown");
  }
  for (const char* k : {"n", "steps", "starts", "headings", "actions"})
    if (!j.contains(k)) rd.fail(std::string("key '") + k + "'", "is missing");

  VmasCase c;
  for (const char* k : {"name", "note"}) {
    if (!j.contains(k)) continue;
    if (!j[k].is_string()) rd.fail(k, "must be a string");
    (std::string(k) == "name" ? c.name : c.note) = j[k].get<std::string>();
  }
  c.n = rd.integer(j["n"], "n", 1, 200);
  if (j.contains("radius")) c.radius = rd.number(j["radius"], "radius", 1e-9, 10);
  c.steps = rd.integer(j["steps"], "steps", 0, 100000);
  const size_t n = static_cast<size_t>(c.n);
  rd.array(j["starts"], "starts", c.n);
  for (size_t i = 0; i < n; ++i)
    c.starts.push_back(rd.point(j["starts"][i], "starts[" + std::to_string(i) + "]"));
  rd.array(j["headings"], "headings", c.n);
  for (size_t i = 0; i < n; ++i)
    c.headings.push_back(rd.number(j["headings"][i], "headings[" + std::to_string(i) + "]",
                                   -kMaxCoordinate, kMaxCoordinate));
  if (j.contains("circles")) {
    rd.array(j["circles"], "circles");
    for (size_t k = 0; k < j["circles"].size(); ++k) {
      const std::string w = "circles[" + std::to_string(k) + "]";
      const nlohmann::json& e = rd.array(j["circles"][k], w, 3);
      c.circles.push_back(Circle{{rd.number(e[0], w + "[0]", -kMaxCoordinate, kMaxCoordinate),
                                  rd.number(e[1], w + "[1]", -kMaxCoordinate, kMaxCoordinate)},
                                 rd.number(e[2], w + " radius", 1e-9, kMaxCoordinate)});
    }
  }
  if (j.contains("boxes")) {
    rd.array(j["boxes"], "boxes");
    for (size_t k = 0; k < j["boxes"].size(); ++k) {
      const std::string w = "boxes[" + std::to_string(k) + "]";
      const nlohmann::json& e = rd.array(j["boxes"][k], w, 5);
      OrientedBox b;
      b.center = {rd.number(e[0], w + "[0]", -kMaxCoordinate, kMaxCoordinate),
                  rd.number(e[1], w + "[1]", -kMaxCoordinate, kMaxCoordinate)};
      b.width = rd.number(e[2], w + " length", 1e-9, kMaxCoordinate);
      b.height = rd.number(e[3], w + " width", 1e-9, kMaxCoordinate);
      b.angle = rd.number(e[4], w + " angle", -kMaxCoordinate, kMaxCoordinate);
      c.boxes.push_back(b);
    }
  }
  rd.array(j["actions"], "actions", c.steps);
  c.actions.resize(static_cast<size_t>(c.steps));
  for (size_t t = 0; t < c.actions.size(); ++t) {
    const std::string w = "actions[" + std::to_string(t) + "]";
    rd.array(j["actions"][t], w, c.n);
    for (size_t i = 0; i < n; ++i) {
      const std::string wi = w + "[" + std::to_string(i) + "]";
      const nlohmann::json& a = rd.array(j["actions"][t][i], wi, 2);
      c.actions[t].push_back({rd.number(a[0], wi + "[0]", -kMaxActionRange, kMaxActionRange),
                              rd.number(a[1], wi + "[1]", -kMaxActionRange, kMaxActionRange)});
    }
  }
  if (j.contains("lidar_rays")) c.lidar_rays = rd.integer(j["lidar_rays"], "lidar_rays", 1, 4096);
  if (j.contains("lidar_range"))
    c.lidar_range = rd.number(j["lidar_range"], "lidar_range", 1e-9, kMaxCoordinate);
  if (j.contains("physics")) c.physics = physics_from_json(j["physics"], source);
  return c;
}

Scene vmas_case_scene(const VmasCase& c) {
  Scene s;
  s.n = c.n;
  s.agent_radius = c.radius;
  s.starts = c.starts;
  s.headings = c.headings;
  for (const Circle& ci : c.circles)
    s.obstacles.push_back(Obstacle::make_circle(ci.center, ci.radius));
  for (const OrientedBox& b : c.boxes)
    s.obstacles.push_back(Obstacle::make_box(b.center, b.width, b.height, b.angle));
  return s;
}

nlohmann::json simulate_vmas_case(const VmasCase& c, const PhysicsSettings& physics) {
  const Scene scene = vmas_case_scene(c);
  World w(scene, physics);
  nlohmann::json pos = nlohmann::json::array(), vel = nlohmann::json::array(),
                 rot = nlohmann::json::array(), ang_vel = nlohmann::json::array(),
                 lidar = nlohmann::json::array();
  const auto snapshot = [&] {
    nlohmann::json p = nlohmann::json::array(), v = nlohmann::json::array(),
                   r = nlohmann::json::array(), av = nlohmann::json::array(),
                   l = nlohmann::json::array();
    for (int i = 0; i < c.n; ++i) {
      const AgentState& a = w.agents()[static_cast<size_t>(i)];
      p.push_back({a.pos.x, a.pos.y});
      v.push_back({a.vel.x, a.vel.y});
      r.push_back(a.rot);
      av.push_back(a.ang_vel);
      l.push_back(lidar_scan(w, i, c.lidar_rays, c.lidar_range));
    }
    pos.push_back(std::move(p));
    vel.push_back(std::move(v));
    rot.push_back(std::move(r));
    ang_vel.push_back(std::move(av));
    lidar.push_back(std::move(l));
  };
  snapshot();
  for (const std::vector<Vec2>& a : c.actions) {
    w.step(a);
    snapshot();
  }
  return {{"pos", pos}, {"vel", vel}, {"rot", rot}, {"ang_vel", ang_vel}, {"lidar", lidar}};
}

}  // namespace formbench::policy
