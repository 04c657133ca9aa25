// The formbench._core extension module: geometry, scenes, the load model and SVG (this file),
// the solvers (bind_solvers.cc) and the policy runner and VecEnv (bind_policy.cc). Every
// formbench::InputError reaches Python as formbench.InputError, a subclass of ValueError with
// the same one-line message the CLI prints after "formbench: error: ".
#include <cmath>

#include "bindings.h"
#include "formbench/lib/geometry.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"
#include "formbench/lib/svg.h"

namespace formbench::python {

std::vector<Vec2> to_points(const py::handle& obj, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw InputError(what + ": expected a list of [x, y] points");
  if (a.size() == 0) return {};
  require(a.ndim() == 2 && a.shape(1) == 2, what + ": expected an array of shape (k, 2)");
  std::vector<Vec2> out(static_cast<size_t>(a.shape(0)));
  const double* d = a.data();
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = {d[2 * i], d[2 * i + 1]};
    if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
      throw InputError(what + "[" + std::to_string(i) + "]: non-finite coordinate");
  }
  return out;
}

Vec2 to_point(const py::handle& obj, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  require(a && a.ndim() == 1 && a.shape(0) == 2, what + ": expected a point [x, y]");
  const Vec2 p{a.data()[0], a.data()[1]};
  require(std::isfinite(p.x) && std::isfinite(p.y), what + ": non-finite coordinate");
  return p;
}

py::array_t<double> points_array(const std::vector<Vec2>& pts) {
  py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t{2}});
  double* d = a.mutable_data();
  for (size_t i = 0; i < pts.size(); ++i) {
    d[2 * i] = pts[i].x;
    d[2 * i + 1] = pts[i].y;
  }
  return a;
}

py::array_t<double> doubles_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<bool> bools_array(const std::vector<bool>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  bool* d = a.mutable_data();
  for (size_t i = 0; i < v.size(); ++i) d[i] = v[i];
  return a;
}

py::tuple point_tuple(Vec2 p) { return py::make_tuple(p.x, p.y); }

nlohmann::json to_json(const py::handle& obj) {
  const py::object dumps = py::module_::import("json").attr("dumps");
  std::string text;
  try {
    text = py::str(dumps(obj, py::arg("allow_nan") = false)).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw InputError(std::string("not JSON-serialisable (or not finite): ") + e.what());
  }
  return nlohmann::json::parse(text);
}

py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

namespace {

Scene scene_from_json(const nlohmann::json& j, const std::string& source) {
  const Instance inst = parse_instance(j, source);
  Scene s;
  const auto get = [&](const char* key) -> const nlohmann::json& {
    require(j.contains(key), source + ": a scene needs \"" + key + "\"");
    return j[key];
  };
  try {
    s.env = parse_env(get("env").get<std::string>());
    s.seed = get("seed").get<std::uint64_t>();
    s.n = get("n").get<int>();
    s.agent_radius = get("agent_radius").get<double>();
    s.object_size = j.value("object_size", 0.4);
    s.headings = j.value("headings", std::vector<double>(inst.robots.size(), 0.0));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed scene: " + e.what());
  }
  require(s.n == static_cast<int>(inst.robots.size()),
          source + ": \"n\" differs from the number of robots");
  require(s.headings.size() == inst.robots.size(),
          source + ": \"headings\" needs one value per robot");
  s.footprint = inst.footprint;
  s.com = inst.com;
  s.obstacles = inst.obstacles;
  s.starts = inst.robots;
  return s;
}

LoadSettings load_settings(double weight, double epsilon, double alpha, double beta, double d) {
  LoadSettings s;
  s.weight = weight;
  s.epsilon = epsilon;
  s.alpha = alpha;
  s.beta = beta;
  s.max_load_difference = d;
  return s;
}

py::dict load_result_dict(const LoadResult& r) {
  py::dict d;
  d["loads"] = doubles_array(r.loads);
  d["inside"] = bools_array(r.inside);
  d["num_inside"] = r.num_inside;
  d["s_load"] = r.s_load;
  d["tau_s"] = r.tau_s;
  d["max_load_diff"] = r.max_load_diff;
  d["all_inside"] = r.all_inside;
  d["success"] = r.success;
  d["strict_success"] = r.strict_success;
  return d;
}

}  // namespace

namespace {

// The Footprint class.
void bind_footprint(py::module_& m) {
  py::class_<Footprint>(m, "Footprint", R"doc(
A rigid object's footprint: an outer ring with zero or more holes (cavities). Points on any
boundary count as inside. Construction validates the rings exactly (CGAL) and raises
ValueError when a ring is not simple, a hole is not strictly inside, or holes touch.)doc")
      .def(py::init([](const py::object& outer, const py::object& holes) {
             std::vector<Ring> hs;
             int k = 0;
             if (!holes.is_none())
               for (const py::handle h : holes)
                 hs.push_back(to_points(h, "holes[" + std::to_string(k++) + "]"));
             return Footprint(to_points(outer, "outer"), hs);
           }),
           py::arg("outer"), py::arg("holes") = py::none(),
           "Polygon with holes: outer ring [[x, y], ...] and a list of hole rings.")
      .def_static(
          "from_rectangles",
          [](const py::object& rects) {
            py::array_t<double, py::array::c_style | py::array::forcecast> a =
                py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(rects);
            require(a && a.ndim() == 2 && a.shape(1) == 4,
                    "rectangles: expected [[xmin, ymin, xmax, ymax], ...]");
            std::vector<Rect> rs;
            for (py::ssize_t i = 0; i < a.shape(0); ++i) {
              const double* r = a.data() + 4 * i;
              for (int c = 0; c < 4; ++c)
                require(std::isfinite(r[c]), "rectangles[" + std::to_string(i) + "]: non-finite");
              require(r[0] < r[2] && r[1] < r[3],
                      "rectangles[" + std::to_string(i) + "]: needs xmin < xmax and ymin < ymax");
              rs.push_back({r[0], r[1], r[2], r[3]});
            }
            return Footprint::from_rectangles(rs);
          },
          py::arg("rectangles"),
          "The exact polygon with holes of a connected union of axis-aligned rectangles "
          "[[xmin, ymin, xmax, ymax], ...].")
      .def_static(
          "from_dict",
          [](const py::object& d) {
            nlohmann::json j = {{"footprint", to_json(d)}, {"robots", {{0.0, 0.0}}}};
            return parse_instance(j, "footprint").footprint;
          },
          py::arg("d"),
          "From the instance file's footprint object ({'rectangles': ...} or "
          "{'polygon': {'outer': ..., 'holes': ...}}).")
      .def("to_dict", [](const Footprint& f) { return from_json(footprint_to_json(f)); })
      .def_property_readonly(
          "outer", [](const Footprint& f) { return points_array(f.outer()); },
          "Outer ring, counter-clockwise, shape (k, 2).")
      .def_property_readonly(
          "holes",
          [](const Footprint& f) {
            py::list l;
            for (const Ring& h : f.holes()) l.append(points_array(h));
            return l;
          },
          "Hole rings (clockwise), each of shape (k, 2).")
      .def_property_readonly(
          "rectangles",
          [](const Footprint& f) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(f.rectangles().size()), py::ssize_t{4}});
            double* d = a.mutable_data();
            for (const Rect& r : f.rectangles()) {
              *d++ = r.xmin;
              *d++ = r.ymin;
              *d++ = r.xmax;
              *d++ = r.ymax;
            }
            return a;
          },
          "The rectangles it was made from (shape (k, 4)); empty for polygons.")
      .def_property_readonly("is_rectangle_union", &Footprint::is_rectangle_union)
      .def(
          "contains",
          [](const Footprint& f, const py::object& p) -> py::object {
            py::array_t<double> a = py::array_t<double, py::array::forcecast>::ensure(p);
            if (a && a.ndim() == 1) return py::bool_(f.contains(to_point(p, "point")));
            std::vector<bool> out;
            for (const Vec2& q : to_points(p, "points")) out.push_back(f.contains(q));
            return bools_array(out);
          },
          py::arg("points"), "True inside or on the boundary; a point or an array (k, 2).")
      .def(
          "distance",
          [](const Footprint& f, const py::object& p) { return f.distance(to_point(p, "point")); },
          py::arg("point"), "0 inside, else the distance to the footprint.")
      .def(
          "signed_distance",
          [](const Footprint& f, const py::object& p) {
            return f.signed_distance(to_point(p, "point"));
          },
          py::arg("point"), "Signed distance to the boundary: negative inside.")
      .def(
          "closest_point",
          [](const Footprint& f, const py::object& p) {
            return point_tuple(f.closest_point(to_point(p, "point")));
          },
          py::arg("point"))
      .def(
          "ray_cast",
          [](const Footprint& f, const py::object& origin, const py::object& dir,
             double max_range) -> py::object {
            const RayHit h =
                f.ray_cast(to_point(origin, "origin"), to_point(dir, "direction"), max_range);
            return h ? py::object(py::float_(*h)) : py::object(py::none());
          },
          py::arg("origin"), py::arg("direction"), py::arg("max_range"),
          "Distance along the unit direction to the first boundary crossing, or None.")
      .def_property_readonly("area", &Footprint::area)
      .def_property_readonly("centroid",
                             [](const Footprint& f) { return point_tuple(f.centroid()); })
      .def_property_readonly(
          "bounding_box",
          [](const Footprint& f) {
            const Box b = f.bounding_box();
            return py::make_tuple(b.min.x, b.min.y, b.max.x, b.max.y);
          },
          "(xmin, ymin, xmax, ymax)")
      .def("convex_hull", [](const Footprint& f) { return points_array(f.convex_hull()); })
      .def(
          "convex_decomposition",
          [](const Footprint& f) {
            std::vector<Ring> pieces;
            {
              py::gil_scoped_release release;
              pieces = f.convex_decomposition();
            }
            py::list l;
            for (const Ring& r : pieces) l.append(points_array(r));
            return l;
          },
          "Convex pieces (the MILP's disjuncts for polygons).")
      .def(
          "translated",
          [](const Footprint& f, const py::object& off) {
            return f.translated(to_point(off, "offset"));
          },
          py::arg("offset"))
      .def("__repr__", [](const Footprint& f) {
        return "<Footprint " + std::to_string(f.outer().size()) + " vertices, " +
               std::to_string(f.holes().size()) + " holes, area " + std::to_string(f.area()) + ">";
      });
}

// The value types of instances and scenes: Obstacle, Instance, Scene.
void bind_scene_types(py::module_& m) {
  py::class_<Obstacle>(m, "Obstacle", "A circle or rotated rectangle of a scene.")
      .def_property_readonly(
          "kind",
          [](const Obstacle& o) { return o.kind == Obstacle::Kind::kCircle ? "circle" : "box"; })
      .def_property_readonly(
          "center",
          [](const Obstacle& o) {
            return point_tuple(o.kind == Obstacle::Kind::kCircle ? o.circle.center : o.box.center);
          })
      .def_property_readonly("radius", [](const Obstacle& o) { return o.circle.radius; })
      .def_property_readonly("width", [](const Obstacle& o) { return o.box.width; })
      .def_property_readonly("height", [](const Obstacle& o) { return o.box.height; })
      .def_property_readonly("angle", [](const Obstacle& o) { return o.box.angle; })
      .def(
          "distance",
          [](const Obstacle& o, const py::object& p) { return o.distance(to_point(p, "point")); },
          py::arg("point"));

  py::class_<Instance>(m, "Instance", R"doc(
An instance (SPEC §3): footprint, centre of mass, robots (current positions) and spacing; scene
files are instances with extra keys.)doc")
      .def(py::init([](const Footprint& f, const py::object& robots, const py::object& com,
                       const py::object& spacing) {
             Instance inst;
             inst.footprint = f;
             inst.robots = to_points(robots, "robots");
             require(!inst.robots.empty(), "robots is empty (need at least one robot)");
             inst.com = com.is_none() ? f.centroid() : to_point(com, "com");
             inst.spacing = spacing.is_none()
                                ? 2.0 * default_agent_radius(static_cast<int>(inst.robots.size()))
                                : spacing.cast<double>();
             require(std::isfinite(inst.spacing) && inst.spacing >= 0,
                     "spacing must be non-negative");
             // The same validation as an instance file (coordinate range, ...).
             return parse_instance(instance_to_json(inst), "instance");
           }),
           py::arg("footprint"), py::arg("robots"), py::arg("com") = py::none(),
           py::arg("spacing") = py::none(),
           "com defaults to the area centroid, spacing to 2 r_a for N robots.")
      .def_static(
          "from_dict",
          [](const py::object& d, const std::string& source) {
            return parse_instance(to_json(d), source);
          },
          py::arg("d"), py::arg("source") = "instance",
          "Parses an instance object; errors name source.")
      .def_static("read", &read_instance, py::arg("path"), "Reads an instance (or scene) file.")
      .def("to_dict", [](const Instance& i) { return from_json(instance_to_json(i)); })
      .def_readonly("footprint", &Instance::footprint)
      .def_property_readonly("com", [](const Instance& i) { return point_tuple(i.com); })
      .def_property_readonly("robots", [](const Instance& i) { return points_array(i.robots); })
      .def_readonly("spacing", &Instance::spacing)
      .def_readonly("obstacles", &Instance::obstacles)
      .def_property_readonly("n", [](const Instance& i) { return i.robots.size(); });

  py::class_<Scene>(m, "Scene", R"doc(
A generated scene (SPEC §5): environment, seed, footprint, CoM, obstacles, start positions and
headings. generate_scene(env, n, seed) gives the scene of `formbench scene --env --n --seed`.)doc")
      .def_property_readonly("env", [](const Scene& s) { return env_name(s.env); })
      .def_readonly("seed", &Scene::seed)
      .def_readonly("n", &Scene::n)
      .def_readonly("agent_radius", &Scene::agent_radius)
      .def_readonly("object_size", &Scene::object_size)
      .def_readonly("footprint", &Scene::footprint)
      .def_property_readonly("com", [](const Scene& s) { return point_tuple(s.com); })
      .def_readonly("obstacles", &Scene::obstacles)
      .def_property_readonly("starts", [](const Scene& s) { return points_array(s.starts); })
      .def_property_readonly("headings", [](const Scene& s) { return doubles_array(s.headings); })
      .def(
          "to_dict", [](const Scene& s) { return from_json(scene_to_json(s)); },
          "The scene file of `formbench scene` as a dict.")
      .def_static(
          "from_dict",
          [](const py::object& d, const std::string& source) {
            return scene_from_json(to_json(d), source);
          },
          py::arg("d"), py::arg("source") = "scene")
      .def_static(
          "read",
          [](const std::string& path) { return scene_from_json(read_json_file(path), path); },
          py::arg("path"), "Reads a scene file (`formbench scene --out`, `formbench scenes`).")
      .def("to_instance", &scene_instance, "Robots = start positions, spacing = 2 r_a.")
      .def(
          "svg",
          [](const Scene& s, const py::object& positions, const std::string& title) {
            const std::vector<Vec2> p =
                positions.is_none() ? std::vector<Vec2>{} : to_points(positions, "positions");
            return render_scene_svg(s, p, title);
          },
          py::arg("positions") = py::none(), py::arg("title") = "",
          "SVG text in the paper's Fig. 4 style (robots at positions, default the starts).")
      .def("__repr__", [](const Scene& s) {
        return "<Scene " + env_name(s.env) + " n=" + std::to_string(s.n) +
               " seed=" + std::to_string(s.seed) + ">";
      });
}

// Scene generation, agent radius, the load computation and the paper's thresholds.
void bind_geometry_functions(py::module_& m) {
  m.def(
      "generate_scene",
      [](const std::string& env, int n, std::uint64_t seed) {
        const Env e = parse_env(env);
        require(n >= 1, "--n must be at least 1");
        py::gil_scoped_release release;
        return generate_scene(e, n, seed);
      },
      py::arg("env"), py::arg("n"), py::arg("seed"),
      "The scene of environment 'E1'..'E5' or 'table4' for n robots from seed (the CLI's "
      "`formbench scene`).");
  m.def("default_agent_radius", &default_agent_radius, py::arg("n"),
        "r_a: 0.05 for N <= 5, 0.02 above.");

  m.def(
      "evaluate_loads",
      [](const Footprint& f, const py::object& com, const py::object& robots, double weight,
         double epsilon, double alpha, double beta, double d) {
        const Vec2 c = to_point(com, "com");
        const std::vector<Vec2> r = to_points(robots, "robots");
        require(!r.empty(), "robots is empty (need at least one robot)");
        const LoadResult res =
            evaluate_loads(f, c, r, load_settings(weight, epsilon, alpha, beta, d));
        return load_result_dict(res);
      },
      py::arg("footprint"), py::arg("com"), py::arg("robots"), py::arg("weight") = 1.0,
      py::arg("epsilon") = 1e-9, py::arg("alpha") = 2.0, py::arg("beta") = 10.0,
      py::arg("max_load_difference") = 0.15, R"doc(
The paper's load model (SPEC §2) for robots at the given positions: a dict with loads (N,),
inside (N,) bool, num_inside, s_load, tau_s, max_load_diff, all_inside, success (paper's
criterion) and strict_success (max L - min L <= d), the numbers of `formbench load`.)doc");
  m.def(
      "success_threshold",
      [](int n, double d) {
        require(n >= 1, "n must be at least 1");
        return success_threshold(n, d);
      },
      py::arg("n"), py::arg("d") = 0.15, "tau_s(N, d) of the paper's §III-F.");
}

}  // namespace

void bind_geometry(py::module_& m) {
  bind_footprint(m);
  bind_scene_types(m);
  bind_geometry_functions(m);
}

}  // namespace formbench::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "formbench's C++ core (see the formbench package for the documented API).";
  static py::exception<formbench::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const formbench::InputError& e) {
      input_error(e.what());
    } catch (const nlohmann::json::exception& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  formbench::python::bind_geometry(m);
  formbench::python::bind_solvers(m);
  formbench::python::bind_policy(m);
}
