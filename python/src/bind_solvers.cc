// Python bindings of the exact solver (formbench::milp), its Euclidean polish, the baselines and
// the harness's L1 scorer.
#include <cmath>

#include "bindings.h"
#include "formbench/baselines/formation.h"
#include "formbench/bench/study.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "formbench/milp/euclidean_polish.h"
#include "formbench/milp/export.h"
#include "formbench/milp/formation.h"

namespace formbench::python {
namespace {

py::object finite_or_none(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

// The result of closest_balanced_formation, with the instance it was solved for (the
// Euclidean polish and to_dict need it).
struct PyFormationResult {
  Instance instance;
  milp::FormationResult r;
  std::optional<milp::PolishResult> polish;
};

py::dict polish_dict(const milp::PolishResult& p) {
  py::dict d;
  d["status"] = milp::polish_status_name(p.status);
  d["objective"] = finite_or_none(p.objective);
  d["lower_bound"] = finite_or_none(p.lower_bound);
  d["lower_bound_status"] = p.lower_bound_status;
  d["start_objective"] = finite_or_none(p.start_objective);
  d["targets"] = points_array(p.targets);
  d["regions"] = p.regions;
  d["ipopt_status"] = p.ipopt_status;
  d["ipopt_iterations"] = p.ipopt_iterations;
  d["message"] = p.message;
  d["polish_time_s"] = p.polish_time_s;
  d["lower_bound_time_s"] = p.lower_bound_time_s;
  return d;
}

// The JSON object of `formbench optimal --format json` (bench/src/cmd_optimal.cc).
py::dict result_dict(const PyFormationResult& pr) {
  const milp::FormationResult& r = pr.r;
  py::dict d;
  d["status"] = milp::status_name(r.status);
  d["objective"] = finite_or_none(r.objective);
  d["bound"] = finite_or_none(r.bound);
  d["gap"] = finite_or_none(r.gap);
  d["targets"] = points_array(r.targets);
  py::list exact;
  for (const auto& [x, y] : r.exact_targets) exact.append(py::make_tuple(x, y));
  d["exact_targets"] = exact;
  d["nodes"] = r.nodes;
  d["lp_iterations"] = r.lp_iterations;
  d["time_s"] = r.time_s;
  d["certified"] = r.certified;
  d["exact_feasible"] = r.exact_feasible;
  d["safe_bound"] = finite_or_none(r.safe_bound);
  d["n"] = pr.instance.robots.size();
  d["spacing"] = pr.instance.spacing;
  if (!r.targets.empty())
    d["s_load"] = evaluate_loads(pr.instance.footprint, pr.instance.com, r.targets).s_load;
  if (pr.polish) d["euclidean"] = polish_dict(*pr.polish);
  return d;
}

milp::Settings settings_from_kwargs(const py::kwargs& kw, bool certify) {
  milp::Settings s = milp::default_settings();
  for (const auto& item : kw) {
    std::string key = py::str(item.first);
    std::string cli = key;
    for (char& c : cli)
      if (c == '_') c = '-';
    bool found = false;
    for (const milp::OptionInfo& o : milp::settings_table())
      if (cli == o.name) {
        try {
          s.*(o.member) = item.second.cast<double>();
        } catch (const py::cast_error&) {
          throw InputError("option --" + cli + " must be a number");
        }
        found = true;
      }
    if (!found) {
      std::string known;
      for (const milp::OptionInfo& o : milp::settings_table()) {
        std::string n = o.name;
        for (char& c : n)
          if (c == '-') c = '_';
        known += (known.empty() ? "" : ", ") + n;
      }
      throw InputError("unknown solver setting '" + key + "' (known: " + known +
                       ", certify, euclidean)");
    }
  }
  milp::validate_settings(s);
  s.certify = certify;
  return s;
}

std::vector<std::pair<std::string, std::string>> rational_targets(const py::handle& targets) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const py::handle t : targets) {
    const py::sequence xy = py::reinterpret_borrow<py::sequence>(t);
    require(py::len(xy) == 2, "targets: expected (x, y) pairs");
    out.emplace_back(py::str(xy[0]).cast<std::string>(), py::str(xy[1]).cast<std::string>());
  }
  return out;
}

baselines::FormationProblem problem_of(const py::object& problem, const py::object& seed) {
  if (py::isinstance<Scene>(problem)) {
    baselines::FormationProblem p = baselines::problem_from_scene(problem.cast<const Scene&>());
    if (!seed.is_none()) p.seed = seed.cast<std::uint64_t>();
    return p;
  }
  return baselines::problem_from_instance(problem.cast<const Instance&>(),
                                          seed.is_none() ? 0 : seed.cast<std::uint64_t>());
}

}  // namespace

namespace {

// The FormationResult class.
void bind_formation_result(py::module_& m) {
  py::class_<PyFormationResult>(m, "FormationResult", R"doc(
The exact L1-closest balanced formation (SPEC §3) of an instance: status ('optimal',
'infeasible', 'time_limit', 'node_limit', 'numerical_trouble'), objective, bound, gap, targets,
exact_targets (fractions.Fraction pairs satisfying every constraint exactly), certified, nodes,
lp_iterations, time_s, and the Euclidean polish when asked for.)doc")
      .def_property_readonly(
          "status", [](const PyFormationResult& p) { return milp::status_name(p.r.status); })
      .def_property_readonly(
          "objective", [](const PyFormationResult& p) { return finite_or_none(p.r.objective); })
      .def_property_readonly("bound",
                             [](const PyFormationResult& p) { return finite_or_none(p.r.bound); })
      .def_property_readonly("gap",
                             [](const PyFormationResult& p) { return finite_or_none(p.r.gap); })
      .def_property_readonly(
          "safe_bound", [](const PyFormationResult& p) { return finite_or_none(p.r.safe_bound); })
      .def_property_readonly("targets",
                             [](const PyFormationResult& p) { return points_array(p.r.targets); })
      .def_property_readonly(
          "exact_targets",
          [](const PyFormationResult& p) {
            const py::object fraction = py::module_::import("fractions").attr("Fraction");
            py::list l;
            for (const auto& [x, y] : p.r.exact_targets)
              l.append(py::make_tuple(fraction(x), fraction(y)));
            return l;
          },
          "Targets as exact rationals: a list of (Fraction, Fraction).")
      .def_property_readonly("nodes", [](const PyFormationResult& p) { return p.r.nodes; })
      .def_property_readonly("lp_iterations",
                             [](const PyFormationResult& p) { return p.r.lp_iterations; })
      .def_property_readonly("time_s", [](const PyFormationResult& p) { return p.r.time_s; })
      .def_property_readonly("certified", [](const PyFormationResult& p) { return p.r.certified; })
      .def_property_readonly("exact_feasible",
                             [](const PyFormationResult& p) { return p.r.exact_feasible; })
      .def_property_readonly(
          "euclidean",
          [](const PyFormationResult& p) -> py::object {
            return p.polish ? py::object(polish_dict(*p.polish)) : py::object(py::none());
          },
          "The Euclidean polish (a dict like `optimal --euclidean`'s) or None.")
      .def("to_dict", &result_dict, "The JSON object of `formbench optimal --format json`.")
      .def("__repr__", [](const PyFormationResult& p) {
        return "<FormationResult " + milp::status_name(p.r.status) +
               " objective=" + std::to_string(p.r.objective) + ">";
      });
}

// The exact solver: closest balanced formation and its checks.
void bind_exact_solver(py::module_& m) {
  m.def(
      "closest_balanced_formation",
      [](const Instance& inst, bool certify, bool euclidean, const py::kwargs& kw) {
        const milp::Settings s = settings_from_kwargs(kw, certify);
        PyFormationResult out{inst, {}, std::nullopt};
        {
          py::gil_scoped_release release;
          out.r = milp::closest_balanced_formation(inst, s);
          if (!out.r.call_ok) throw InputError("instance: " + out.r.call_error);
          if (euclidean) {
            milp::PolishSettings ps;
            ps.milp = s;
            out.polish = milp::polish_euclidean(inst, out.r, ps);
          }
        }
        return out;
      },
      py::arg("instance"), py::kw_only(), py::arg("certify") = true, py::arg("euclidean") = false,
      R"doc(
Solves the instance's L1-closest balanced formation to proven optimality with formbench's own
branch-and-bound, as `formbench optimal` does. Keyword settings (the CLI's options with '_' for
'-'): time_limit, node_limit, absolute_gap, relative_gap, spacing_facets, strong_branching,
feasibility_tolerance (see milp_settings_table()); certify=False is --no-certify;
euclidean=True adds the Euclidean polish (--euclidean). Releases the GIL.)doc");

  m.def(
      "milp_settings_table",
      []() {
        py::list l;
        for (const milp::OptionInfo& o : milp::settings_table()) {
          py::dict d;
          std::string n = o.name;
          for (char& c : n)
            if (c == '-') c = '_';
          d["name"] = n;
          d["cli"] = std::string("--") + o.name;
          d["description"] = o.description;
          d["min"] = o.min_value;
          d["max"] = o.max_value;
          d["default"] = o.default_value;
          l.append(d);
        }
        return l;
      },
      "The solver's numeric settings: name, CLI option, description, range and default.");

  m.def(
      "exact_feasibility_violation",
      [](const Instance& inst, const py::object& targets, int facets) {
        const auto t = rational_targets(targets);
        py::gil_scoped_release release;
        return milp::exact_feasibility_violation(inst, t, facets);
      },
      py::arg("instance"), py::arg("targets"), py::arg("spacing_facets") = 4,
      "'' when the targets (Fractions, decimal strings or floats) are exactly feasible, else the "
      "first violation.");
  m.def(
      "export_lp", [](const Instance& inst, int facets) { return milp::milp_as_lp(inst, facets); },
      py::arg("instance"), py::arg("spacing_facets") = 4, "The big-M MILP in CPLEX-LP format.");
  m.def(
      "export_mps",
      [](const Instance& inst, int facets) { return milp::milp_as_mps(inst, facets); },
      py::arg("instance"), py::arg("spacing_facets") = 4, "The big-M MILP in MPS format.");
  m.def(
      "euclidean_feasibility_problem",
      [](const Instance& inst, const py::object& targets, double tol) {
        return milp::euclidean_feasibility_problem(inst, to_points(targets, "targets"), tol);
      },
      py::arg("instance"), py::arg("targets"), py::arg("tol") = 1e-9,
      "'' when targets lie in the footprint, have the CoM as centroid and are Euclidean apart by "
      "the spacing (within tol), else the first problem (the polish's independent check).");
}

// The baselines and the studies' seed derivation.
void bind_baselines_and_seeds(py::module_& m) {
  m.def(
      "baseline_methods",
      []() {
        std::vector<std::string> names;
        for (baselines::Method mm : baselines::all_methods())
          names.push_back(baselines::method_name(mm));
        return names;
      },
      "The baseline names accepted by baseline_formation: random, dud_em, ccvt.");
  m.def(
      "baseline_formation",
      [](const std::string& method, const py::object& problem, const py::object& seed) {
        const baselines::Method mm = baselines::parse_method(method);
        const baselines::FormationProblem p = problem_of(problem, seed);
        baselines::FormationReport rep;
        LoadResult loads;
        {
          py::gil_scoped_release release;
          rep = baselines::run_formation(mm, p);
          loads = evaluate_loads(p.footprint, p.com, rep.positions);
        }
        py::dict d;
        d["method"] = baselines::method_name(mm);
        d["seed"] = p.seed;
        d["targets"] = points_array(rep.positions);
        py::dict diag;
        for (const auto& [k, v] : rep.diagnostics) diag[py::str(k)] = v;
        d["diagnostics"] = diag;
        d["loads"] = doubles_array(loads.loads);
        d["inside"] = bools_array(loads.inside);
        d["num_inside"] = loads.num_inside;
        d["s_load"] = loads.s_load;
        d["tau_s"] = loads.tau_s;
        d["max_load_diff"] = loads.max_load_diff;
        d["success"] = loads.success;
        d["strict_success"] = loads.strict_success;
        return d;
      },
      py::arg("method"), py::arg("problem"), py::arg("seed") = py::none(), R"doc(
A baseline formation ('random', 'dud_em', 'ccvt') with its load metrics. problem is an
Instance (its robots are the starts; seed defaults to 0, as `formbench formation`) or a Scene
(seed defaults to the scene's). Releases the GIL.)doc");

  m.def(
      "score_formation",
      [](const Scene& scene, const py::object& formation) {
        std::vector<Vec2> f = to_points(formation, "formation");
        require(static_cast<int>(f.size()) == scene.n,
                "formation: " + std::to_string(f.size()) +
                    " positions for a scene of N = " + std::to_string(scene.n) + " robots");
        // The harness's scorer (bench/src/cmd_bench.cc, cli_scorer): the MILP with default
        // settings and spacing 2 r_a on the run's footprint.
        Instance inst;
        inst.footprint = scene.footprint;
        inst.com = scene.com;
        inst.robots = f;
        inst.spacing = 2.0 * scene.agent_radius;
        milp::FormationResult r;
        LoadResult loads;
        {
          py::gil_scoped_release release;
          r = milp::closest_balanced_formation(inst, milp::default_settings());
          loads = evaluate_loads(scene.footprint, scene.com, f);
        }
        py::dict d;
        d["status"] = milp::status_name(r.status);
        d["l1_cost"] =
            r.targets.empty() ? py::object(py::float_(NAN)) : py::object(py::float_(r.objective));
        d["bound"] = std::isfinite(r.bound) ? py::float_(r.bound) : py::float_(NAN);
        d["certified"] = r.certified;
        d["optimal"] = points_array(r.targets);
        d["num_inside"] = loads.num_inside;
        d["all_inside"] = loads.all_inside;
        d["success"] = loads.success;
        d["strict_success"] = loads.strict_success;
        d["s_load"] = loads.s_load;
        d["tau_s"] = loads.tau_s;
        d["max_load_diff"] = loads.max_load_diff;
        return d;
      },
      py::arg("scene"), py::arg("formation"), R"doc(
Scores a final formation as table3/table4 do: the load metrics (SPEC §2) and the L1 cost to the
closest optimal formation (the MILP, spacing 2 r_a): status, l1_cost, bound, certified,
optimal, num_inside, all_inside, success, strict_success, s_load, tau_s, max_load_diff.)doc");

  m.def(
      "derive_scene_seed",
      [](std::uint64_t study_seed, const std::string& env, int n, int run) {
        return bench::derive_scene_seed(study_seed, parse_env(env), n, run);
      },
      py::arg("study_seed"), py::arg("env"), py::arg("n"), py::arg("run"),
      "The scene seed of run `run` of cell (env, n) in a table3/table4 study.");
  m.def("derive_method_seed", &bench::derive_method_seed, py::arg("scene_seed"), py::arg("method"),
        "A method's own seed in a study run.");
}

}  // namespace

void bind_solvers(py::module_& m) {
  bind_formation_result(m);
  bind_exact_solver(m);
  bind_baselines_and_seeds(m);
}

}  // namespace formbench::python
