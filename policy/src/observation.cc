#include "formbench/policy/observation.h"

#include <cmath>

#include "formbench/lib/error.h"

namespace formbench::policy {
namespace {

struct KindName {
  ObsField::Kind kind;
  const char* name;
  int size;  // values per agent; 0 for variable-size fields
};
constexpr KindName kKinds[] = {
    {ObsField::Kind::kSelfPos, "self_pos", 2},
    {ObsField::Kind::kSelfVel, "self_vel", 2},
    {ObsField::Kind::kSelfLoad, "self_load", 1},
    {ObsField::Kind::kSelfHeading, "self_heading", 1},
    {ObsField::Kind::kSelfHeadingVec, "self_heading_vec", 2},
    {ObsField::Kind::kSelfAngVel, "self_ang_vel", 1},
    {ObsField::Kind::kSelfInside, "self_inside", 1},
    {ObsField::Kind::kComRel, "com_rel", 2},
    {ObsField::Kind::kOthers, "others", 0},
    {ObsField::Kind::kLidar, "lidar", 0},
    {ObsField::Kind::kFootprintRays, "footprint_rays", 0},
    {ObsField::Kind::kSLoad, "s_load", 1},
};
constexpr std::pair<ObsField::Item, const char*> kItems[] = {
    {ObsField::Item::kDpos, "dpos"},
    {ObsField::Item::kLoad, "load"},
    {ObsField::Item::kDvel, "dvel"},
    {ObsField::Item::kDist, "dist"},
};

int item_size(ObsField::Item it) {
  return it == ObsField::Item::kDpos || it == ObsField::Item::kDvel ? 2 : 1;
}

bool is_vector_field(const ObsField& f) {
  using K = ObsField::Kind;
  return f.kind == K::kSelfPos || f.kind == K::kSelfVel || f.kind == K::kComRel ||
         f.kind == K::kOthers;
}

double wrap_angle(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace

ObservationLayout ObservationLayout::paper() {
  ObservationLayout l;
  ObsField f;
  f.kind = ObsField::Kind::kSelfPos;
  f.local = false;
  l.fields.push_back(f);
  f = {};
  f.kind = ObsField::Kind::kSelfVel;
  l.fields.push_back(f);
  f = {};
  f.kind = ObsField::Kind::kSelfLoad;
  l.fields.push_back(f);
  f = {};
  f.kind = ObsField::Kind::kOthers;
  f.items = {ObsField::Item::kDpos, ObsField::Item::kLoad};
  l.fields.push_back(f);
  f = {};
  f.kind = ObsField::Kind::kLidar;
  f.rays = 12;
  f.range = 0.35;
  l.fields.push_back(f);
  f = {};
  f.kind = ObsField::Kind::kFootprintRays;
  f.rays = 12;
  f.range = 1.4;
  l.fields.push_back(f);
  f = {};
  f.kind = ObsField::Kind::kSLoad;
  l.fields.push_back(f);
  return l;
}

int ObservationLayout::dimension(int n) const {
  int d = 0;
  for (const ObsField& f : fields) {
    if (f.kind == ObsField::Kind::kOthers) {
      int per = 0;
      for (ObsField::Item it : f.items) per += item_size(it);
      d += per * (n - 1);
    } else if (f.kind == ObsField::Kind::kLidar || f.kind == ObsField::Kind::kFootprintRays) {
      d += f.rays;
    } else {
      for (const KindName& k : kKinds)
        if (k.kind == f.kind) d += k.size;
    }
  }
  return d;
}

nlohmann::json ObservationLayout::to_json() const {
  nlohmann::json arr = nlohmann::json::array();
  for (const ObsField& f : fields) {
    nlohmann::json j;
    for (const KindName& k : kKinds)
      if (k.kind == f.kind) j["field"] = k.name;
    if (is_vector_field(f)) j["frame"] = f.local ? "local" : "world";
    if (f.kind == ObsField::Kind::kOthers) {
      j["items"] = nlohmann::json::array();
      for (ObsField::Item it : f.items)
        for (const auto& [item, name] : kItems)
          if (item == it) j["items"].push_back(name);
    }
    if (f.kind == ObsField::Kind::kLidar || f.kind == ObsField::Kind::kFootprintRays) {
      j["rays"] = f.rays;
      j["range"] = f.range;
    }
    arr.push_back(j);
  }
  return {{"fields", arr}};
}

ObservationLayout ObservationLayout::from_json(const nlohmann::json& j, const std::string& source) {
  const std::string where = source + ": observation layout";
  require(j.is_object() && j.contains("fields") && j["fields"].is_array(),
          where + " must be an object with a \"fields\" array");
  ObservationLayout l;
  for (const nlohmann::json& e : j["fields"]) {
    require(e.is_object() && e.contains("field") && e["field"].is_string(),
            where + ": every entry needs a \"field\" name");
    const std::string name = e["field"].get<std::string>();
    ObsField f;
    bool known = false;
    for (const KindName& k : kKinds)
      if (name == k.name) {
        f.kind = k.kind;
        known = true;
      }
    require(known, where + ": unknown field '" + name + "'");
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string& key = it.key();
      require(key == "field" || key == "frame" || key == "items" || key == "rays" || key == "range",
              where + ": unknown key '" + key + "' in field '" + name + "'");
    }
    if (f.kind == ObsField::Kind::kSelfPos) f.local = false;  // the paper's p_i is in world frame
    if (e.contains("frame")) {
      require(is_vector_field(f), where + ": field '" + name + "' takes no frame");
      const std::string fr = e["frame"].is_string() ? e["frame"].get<std::string>() : "";
      require(fr == "local" || fr == "world",
              where + ": frame of '" + name + "' must be \"local\" or \"world\"");
      f.local = fr == "local";
    }
    if (f.kind == ObsField::Kind::kOthers) {
      require(e.contains("items") && e["items"].is_array() && !e["items"].empty(),
              where + ": field 'others' needs a non-empty \"items\" array");
      for (const nlohmann::json& it : e["items"]) {
        const std::string s = it.is_string() ? it.get<std::string>() : "";
        bool ok = false;
        for (const auto& [item, iname] : kItems)
          if (s == iname) {
            f.items.push_back(item);
            ok = true;
          }
        require(ok, where + ": unknown item '" + s + "' (expected dpos, load, dvel or dist)");
      }
    } else {
      require(!e.contains("items"), where + ": field '" + name + "' takes no items");
    }
    const bool rays = f.kind == ObsField::Kind::kLidar || f.kind == ObsField::Kind::kFootprintRays;
    if (rays) {
      f.range = f.kind == ObsField::Kind::kLidar ? 0.35 : 1.4;
      if (e.contains("rays")) {
        require(e["rays"].is_number_integer() && e["rays"].get<int>() >= 1 &&
                    e["rays"].get<int>() <= 4096,
                where + ": rays of '" + name + "' must be an integer in [1, 4096]");
        f.rays = e["rays"].get<int>();
      }
      if (e.contains("range")) {
        require(e["range"].is_number() && e["range"].get<double>() > 0 &&
                    std::isfinite(e["range"].get<double>()),
                where + ": range of '" + name + "' must be a positive number");
        f.range = e["range"].get<double>();
      }
    } else {
      require(!e.contains("rays") && !e.contains("range"),
              where + ": field '" + name + "' takes no rays or range");
    }
    l.fields.push_back(f);
  }
  require(!l.fields.empty(), where + " has no fields");
  return l;
}

namespace {

// torch.min / torch.max of two values: NaN propagates (a NaN slab bound makes the ray miss).
double nan_min(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : std::min(a, b); }
double nan_max(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : std::max(a, b); }

// TorchUtils.rotate_vector.
Vec2 rotate_vmas(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {v.x * c - v.y * s, v.x * s + v.y * c};
}

// VMAS's _cast_rays_to_box for one ray: a slab test in the box's frame; a hit needs
// t_max >= t_min and t_min > 0, so a box is invisible from inside and from behind.
double cast_ray_to_box(const OrientedBox& box, Vec2 origin, double angle, double max_range) {
  const Vec2 pos = rotate_vmas(origin - box.center, -box.angle);
  const Vec2 dir = rotate_vmas({std::cos(angle), std::sin(angle)}, -box.angle);
  const double tx1 = (-box.width / 2 - pos.x) / dir.x, tx2 = (box.width / 2 - pos.x) / dir.x;
  const double ty1 = (-box.height / 2 - pos.y) / dir.y, ty2 = (box.height / 2 - pos.y) / dir.y;
  const double tmin = nan_max(nan_min(tx1, tx2), nan_min(ty1, ty2));
  const double tmax = nan_min(nan_max(tx1, tx2), nan_max(ty1, ty2));
  if (!(tmax >= tmin && tmin > 0)) return max_range;
  const Vec2 hit =
      rotate_vmas({tmin * dir.x + pos.x, tmin * dir.y + pos.y}, box.angle) + box.center;
  const Vec2 d = origin - hit;
  return std::sqrt(d.x * d.x + d.y * d.y);
}

// VMAS's _cast_rays_to_sphere for one ray: with u1 the foot of the sphere's centre on the ray's
// line and m = sqrt(radius^2 - dist^2), a ray whose line passes within the radius of a centre
// lying ahead reads |u1| - m. From inside the sphere that is negative on the rays with a
// component towards the centre.
double cast_ray_to_sphere(Vec2 center, double radius, Vec2 origin, double angle, double max_range) {
  const Vec2 dir{std::cos(angle), std::sin(angle)};
  const Vec2 line_pos{origin.x + dir.x * (max_range / 2), origin.y + dir.y * (max_range / 2)};
  const Vec2 delta = line_pos - center;
  const double dot_p = delta.x * dir.x + delta.y * dir.y;
  const double along = (dot_p > 0 ? 1.0 : (dot_p < 0 ? -1.0 : 0.0)) * std::abs(dot_p);
  const Vec2 closest{line_pos.x - along * dir.x, line_pos.y - along * dir.y};
  const Vec2 d = center - closest;
  const double d_norm = std::sqrt(d.x * d.x + d.y * d.y);
  const Vec2 u = center - origin;
  if (!(d_norm < radius) || !(u.x * dir.x + u.y * dir.y > 0)) return max_range;
  const double a = radius * radius - d_norm * d_norm;
  const double m = std::sqrt(a > 0 ? a : 1e-8);
  const Vec2 u1 = closest - origin;
  return std::sqrt(u1.x * u1.x + u1.y * u1.y) - m;
}

// torch.linspace(0, 2 pi, rays + 1)[k], as VMAS's Lidar builds its angles.
double lidar_angle(int k, int rays) {
  const double end = 2 * M_PI, step = end / rays;
  return k < (rays + 1) / 2 ? step * k : end - step * (rays - k);
}

}  // namespace

std::vector<double> lidar_scan(const World& w, int i, int rays, double range) {
  const AgentState& a = w.agents()[static_cast<size_t>(i)];
  const double r = w.agent_radius();
  std::vector<double> out(static_cast<size_t>(rays), range);
  for (int k = 0; k < rays; ++k) {
    const double ang = lidar_angle(k, rays) + a.rot;
    double best = range;
    const auto take = [&](double d) {
      if (d < best) best = d;
    };
    for (const Obstacle& o : w.scene().obstacles) {
      if (o.kind == Obstacle::Kind::kBox)
        take(cast_ray_to_box(o.box, a.pos, ang, range));
      else
        take(cast_ray_to_sphere(o.circle.center, o.circle.radius, a.pos, ang, range));
    }
    for (int j = 0; j < w.num_agents(); ++j)
      if (j != i)
        take(cast_ray_to_sphere(w.agents()[static_cast<size_t>(j)].pos, r, a.pos, ang, range));
    out[static_cast<size_t>(k)] = best;
  }
  return out;
}

std::vector<double> footprint_scan(const World& w, int i, int rays, double range) {
  const AgentState& a = w.agents()[static_cast<size_t>(i)];
  std::vector<double> out(static_cast<size_t>(rays), range);
  for (int k = 0; k < rays; ++k) {
    const double ang = a.rot + 2 * M_PI * k / rays;
    const RayHit h = w.scene().footprint.ray_cast(a.pos, {std::cos(ang), std::sin(ang)}, range);
    if (h) out[static_cast<size_t>(k)] = std::min(*h, range);
  }
  return out;
}

void build_observations(const World& w, const LoadResult& loads, const ObservationLayout& layout,
                        float* out) {
  const int n = w.num_agents();
  const int dim = layout.dimension(n);
  require(loads.loads.size() == static_cast<size_t>(n), "loads do not match the team size");
  const std::vector<AgentState>& ag = w.agents();
  for (int i = 0; i < n; ++i) {
    const AgentState& a = ag[static_cast<size_t>(i)];
    float* row = out + static_cast<size_t>(i) * static_cast<size_t>(dim);
    int c = 0;
    const auto put = [&](double v) { row[c++] = static_cast<float>(v); };
    const auto put_vec = [&](Vec2 v, bool local) {
      if (local) v = rotate(v, -a.rot);
      put(v.x);
      put(v.y);
    };
    for (const ObsField& f : layout.fields) {
      switch (f.kind) {
        case ObsField::Kind::kSelfPos:
          put_vec(a.pos, f.local);
          break;
        case ObsField::Kind::kSelfVel:
          put_vec(a.vel, f.local);
          break;
        case ObsField::Kind::kSelfLoad:
          put(loads.loads[static_cast<size_t>(i)]);
          break;
        case ObsField::Kind::kSelfHeading:
          put(wrap_angle(a.rot));
          break;
        case ObsField::Kind::kSelfHeadingVec:
          put(std::cos(a.rot));
          put(std::sin(a.rot));
          break;
        case ObsField::Kind::kSelfAngVel:
          put(a.ang_vel);
          break;
        case ObsField::Kind::kSelfInside:
          put(loads.inside[static_cast<size_t>(i)] ? 1.0 : 0.0);
          break;
        case ObsField::Kind::kComRel:
          put_vec(w.scene().com - a.pos, f.local);
          break;
        case ObsField::Kind::kOthers:
          for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const AgentState& b = ag[static_cast<size_t>(j)];
            for (ObsField::Item it : f.items) {
              switch (it) {
                case ObsField::Item::kDpos:
                  put_vec(b.pos - a.pos, f.local);
                  break;
                case ObsField::Item::kLoad:
                  put(loads.loads[static_cast<size_t>(j)]);
                  break;
                case ObsField::Item::kDvel:
                  put_vec(b.vel - a.vel, f.local);
                  break;
                case ObsField::Item::kDist:
                  put(distance(b.pos, a.pos));
                  break;
              }
            }
          }
          break;
        case ObsField::Kind::kLidar:
          for (double d : lidar_scan(w, i, f.rays, f.range)) put(d);
          break;
        case ObsField::Kind::kFootprintRays:
          for (double d : footprint_scan(w, i, f.rays, f.range)) put(d);
          break;
        case ObsField::Kind::kSLoad:
          put(loads.s_load);
          break;
      }
    }
  }
}

}  // namespace formbench::policy
