// `formbench bench-milp`: the exact solver against CBC and HiGHS on seeded instances of several
// classes, side by side in one run (issue 13). Every solve is a CSV row; each class and N gets
// a table row with proven counts, times, time ratios and the largest disagreement.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/io.h"
#include "formbench/lib/scene.h"
#include "formbench/lib/scratch_dir.h"
#include "formbench/milp/cbc.h"
#include "formbench/milp/export.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "milp_cli.h"

namespace formbench::cli {
namespace {

// ---- instance classes ----

// rect (Table IV rectangle unions, robots uniform), star (E5 stars with cavities, robots
// uniform), E1..E5 (generate_scene's footprint, CoM and start positions: what Table III's final
// scoring meets), scene (E1..E5 in turn over the seeds).
struct InstanceClass {
  std::string name;
  bool benchmark_shape = false;
  milp::InstanceShape shape = milp::InstanceShape::kRectangles;
  int env = 0;  // 1..5 for E1..E5, 0 for "scene" (cycled)
};

std::vector<InstanceClass> parse_classes(const std::string& list) {
  std::vector<InstanceClass> out;
  std::stringstream ss(list);
  std::string s;
  while (std::getline(ss, s, ',')) {
    InstanceClass c;
    c.name = s;
    if (s == "rect" || s == "star") {
      c.benchmark_shape = true;
      c.shape = milp::parse_instance_shape(s);
    } else if (s == "scene") {
      c.env = 0;
    } else if (s.size() == 2 && s[0] == 'E' && s[1] >= '1' && s[1] <= '5') {
      c.env = s[1] - '0';
    } else {
      throw InputError("--shapes: unknown class '" + s + "' (expected rect, star, scene, E1..E5)");
    }
    out.push_back(c);
  }
  require(!out.empty(), "--shapes is empty");
  return out;
}

// The instance and the name of its environment.
Instance make_instance(const InstanceClass& c, int n, std::uint64_t seed, std::string* env) {
  if (c.benchmark_shape) {
    *env = c.name == "rect" ? "table4" : "E5";
    return milp::benchmark_instance(c.shape, n, seed);
  }
  const int e = c.env ? c.env : 1 + static_cast<int>((seed - 1) % 5);
  const Env which = static_cast<Env>(e);
  *env = env_name(which);
  return scene_instance(generate_scene(which, n, seed));
}

// ---- solvers ----

struct Outcome {
  std::string status;  // optimal, infeasible, time_limit, node_limit, ..., error
  double objective = NAN;
  double time_s = NAN;
  long nodes = -1;     // formbench only
  int certified = -1;  // formbench only
  double bound = NAN;  // formbench only: the proven lower bound (open nodes' at a limit)
  std::string message;
  bool proven() const { return status == "optimal" || status == "infeasible"; }
};

Outcome solve_formbench(const Instance& inst, const milp::Settings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  const milp::FormationResult r = milp::closest_balanced_formation(inst, settings);
  Outcome o;
  o.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.call_ok) {
    o.status = "error";
    o.message = r.call_error;
    return o;
  }
  o.status = milp::status_name(r.status);
  if (std::isfinite(r.objective)) o.objective = r.objective;
  o.nodes = r.nodes;
  o.certified = r.certified;
  if (std::isfinite(r.bound)) o.bound = r.bound;
  return o;
}

Outcome solve_cbc(const Instance& inst, double limit) {
  const milp::CbcResult c = milp::solve_with_cbc(inst, limit);
  Outcome o;
  if (!c.ran) {
    o.status = "error";
    o.message = c.message;
    return o;
  }
  o.status = c.status;
  o.time_s = c.time_s;
  if (c.status == "optimal" || c.status == "time_limit") o.objective = c.objective;
  return o;
}

// HiGHS as Debian's python3-scipy ships it: scipy.optimize.milp on the exported MPS (read by the
// small parser below), relative gap 0, the same time limit. time_s is milp()'s own call.
const char* kHighsScript = R"PY(
import json, sys, time
import numpy as np
from scipy.optimize import milp, LinearConstraint, Bounds
from scipy.sparse import coo_matrix
path, limit = sys.argv[1], float(sys.argv[2])
rows, senses, cols, integer = {}, [], {}, []
ri, ci, vals, cost, rhs = [], [], [], {}, {}
lo, hi = {}, {}
section, in_int = None, False
for line in open(path):
    t = line.split()
    if not t:
        continue
    if not line.startswith(" "):
        section = t[0]
        continue
    if section == "ROWS":
        if t[0] == "N":
            objname = t[1]
        else:
            rows[t[1]] = len(senses)
            senses.append(t[0])
    elif section == "COLUMNS":
        if t[1] == "'MARKER'":
            in_int = t[2] == "'INTORG'"
            continue
        if t[0] not in cols:
            cols[t[0]] = len(cols)
            integer.append(1 if in_int else 0)
        j = cols[t[0]]
        if t[1] == objname:
            cost[j] = float(t[2])
        else:
            ri.append(rows[t[1]]); ci.append(j); vals.append(float(t[2]))
    elif section == "RHS":
        rhs[rows[t[1]]] = float(t[2])
    elif section == "BOUNDS":
        j = cols[t[2]]
        if t[0] == "LO": lo[j] = float(t[3])
        elif t[0] == "UP": hi[j] = float(t[3])
        elif t[0] == "BV": lo[j], hi[j], integer[j] = 0.0, 1.0, 1
m, n = len(senses), len(cols)
c = np.zeros(n)
for j, v in cost.items(): c[j] = v
A = coo_matrix((vals, (ri, ci)), shape=(m, n)).tocsr()
b = np.array([rhs.get(r, 0.0) for r in range(m)])
rlo = np.where(np.array([s in "EG" for s in senses]), b, -np.inf)
rhi = np.where(np.array([s in "EL" for s in senses]), b, np.inf)
l = np.array([lo.get(j, 0.0) for j in range(n)])
u = np.array([hi.get(j, np.inf) for j in range(n)])
t0 = time.perf_counter()
res = milp(c, constraints=LinearConstraint(A, rlo, rhi), integrality=np.array(integer),
           bounds=Bounds(l, u), options={"time_limit": limit, "mip_rel_gap": 0.0})
t = time.perf_counter() - t0
status = {0: "optimal", 1: "time_limit", 2: "infeasible"}.get(res.status, "other")
print(json.dumps({"status": status, "objective": None if res.fun is None else float(res.fun),
                  "time_s": t, "message": str(res.message)}))
)PY";

const char* kPython = "/usr/bin/python3";

Outcome solve_highs(const Instance& inst, double limit) {
  Outcome o;
  const ScratchDir dir("formbench_highs_");
  if (!dir.ok()) {
    o.status = "error";
    o.message = "cannot create a temporary directory";
    return o;
  }
  const std::string mps = dir.file("model.mps"), py = dir.file("highs.py"),
                    out = dir.file("out.json");
  {
    std::ofstream f(mps);
    milp::write_milp_mps(f, inst);
    std::ofstream(py) << kHighsScript;
  }
  // A hard stop well beyond HiGHS's own limit, so a stuck process cannot stall the benchmark.
  const std::string cmd =
      fmt::format("timeout -s KILL {} {} {} {} {} > {} 2> {}", static_cast<long>(2 * limit + 60),
                  kPython, py, mps, limit, out, dir.file("err.txt"));
  const int rc = std::system(cmd.c_str());
  std::ifstream in(out);
  try {
    if (rc != 0) throw std::runtime_error("exit " + std::to_string(rc));
    const nlohmann::json j = nlohmann::json::parse(in);
    o.status = j.at("status").get<std::string>();
    o.time_s = j.at("time_s").get<double>();
    if (!j.at("objective").is_null()) o.objective = j.at("objective").get<double>();
    o.message = j.at("message").get<std::string>();
  } catch (const std::exception& e) {
    o.status = "error";
    o.message = std::string("highs did not run: ") + e.what();
  }
  return o;
}

std::vector<std::string> parse_solvers(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string s;
  while (std::getline(ss, s, ',')) {
    if (s != "formbench" && s != "cbc" && s != "highs")
      throw InputError("--solvers: unknown solver '" + s + "' (expected formbench, cbc, highs)");
    if (std::find(out.begin(), out.end(), s) != out.end())
      throw InputError("--solvers: '" + s + "' is listed twice");
    out.push_back(s);
  }
  require(!out.empty(), "--solvers is empty");
  require(out[0] == "formbench",
          "--solvers must start with formbench (the others are compared "
          "with it)");
  return out;
}

// Refuses before any work when a reference solver is not installed.
void check_solvers_available(const std::vector<std::string>& solvers) {
  for (const std::string& s : solvers) {
    if (s == "cbc" && std::system("command -v cbc > /dev/null 2>&1") != 0)
      throw InputError("--solvers cbc: the cbc binary is not on PATH (Debian coinor-cbc)");
    if (s == "highs" &&
        std::system(
            (std::string(kPython) + " -c 'import scipy.optimize' > /dev/null 2>&1").c_str()) != 0)
      throw InputError(std::string("--solvers highs: ") + kPython +
                       " cannot import scipy.optimize (Debian python3-scipy)");
  }
}

// ---- aggregation ----

struct Cell {
  std::string cls;
  int n = 0;
  int runs = 0;
  std::map<std::string, std::vector<Outcome>> by_solver;
};

// |objective difference| where both proved (infinite when one says infeasible and the other
// optimal); NaN when not both proven.
double disagreement(const Outcome& a, const Outcome& b) {
  if (!a.proven() || !b.proven()) return NAN;
  if (a.status != b.status) return HUGE_VAL;
  if (a.status == "infeasible") return 0;
  return std::fabs(a.objective - b.objective);
}

constexpr double kDisagreeTolerance = 1e-6;

nlohmann::json cell_json(const Cell& c, const std::vector<std::string>& solvers) {
  nlohmann::json row = {{"class", c.cls}, {"n", c.n}, {"runs", c.runs}};
  const std::vector<Outcome>& fb = c.by_solver.at("formbench");
  for (const std::string& s : solvers) {
    const std::vector<Outcome>& v = c.by_solver.at(s);
    std::vector<double> t;
    int proven = 0, certified = 0;
    for (const Outcome& o : v) {
      t.push_back(o.time_s);
      proven += o.proven();
      certified += o.certified == 1;
    }
    nlohmann::json j = {{"proven", proven},
                        {"median_s", finite_or_null(median(t))},
                        {"max_s", finite_or_null(*std::max_element(t.begin(), t.end()))}};
    if (s == "formbench") {
      j["certified"] = certified;
    } else {
      std::vector<double> ratio;
      double worst = 0;
      int both = 0, disagree = 0;
      for (size_t k = 0; k < v.size(); ++k) {
        ratio.push_back(v[k].time_s / std::max(fb[k].time_s, 1e-6));
        const double d = disagreement(fb[k], v[k]);
        if (std::isnan(d)) continue;
        ++both;
        worst = std::max(worst, d);
        disagree += d > kDisagreeTolerance;
      }
      j["median_ratio_to_formbench"] = finite_or_null(median(ratio));
      j["both_proven"] = both;
      j["max_disagreement"] = both ? finite_or_null(worst) : nlohmann::json(nullptr);
      j["disagree"] = disagree;
    }
    row[s] = j;
  }
  return row;
}

std::string fmt_s(const nlohmann::json& v) {
  return v.is_null() ? "–" : fmt::format("{:.3g}", v.get<double>());
}

std::string table_header(const std::vector<std::string>& solvers) {
  std::string h = "| class | N | runs |", sep = "|---|---|---|";
  for (const std::string& s : solvers) {
    h += fmt::format(" {0} proven | {0} median / max s |", s);
    sep += "---|---|";
    if (s == "formbench") {
      h += " certified |";
      sep += "---|";
    } else {
      h += fmt::format(" median {0}/formbench time | max disagreement |", s);
      sep += "---|---|";
    }
  }
  return h + "\n" + sep + "\n";
}

std::string table_row(const nlohmann::json& row, const std::vector<std::string>& solvers) {
  std::string r = fmt::format("| {} | {} | {} |", row["class"].get<std::string>(),
                              row["n"].get<int>(), row["runs"].get<int>());
  const int runs = row["runs"].get<int>();
  for (const std::string& s : solvers) {
    const nlohmann::json& j = row[s];
    r += fmt::format(" {}/{} | {} / {} |", j["proven"].get<int>(), runs, fmt_s(j["median_s"]),
                     fmt_s(j["max_s"]));
    if (s == "formbench") {
      r += fmt::format(" {} |", j["certified"].get<int>());
    } else {
      const std::string ratio =
          j["median_ratio_to_formbench"].is_null()
              ? "–"
              : fmt::format("{:.3g}x", j["median_ratio_to_formbench"].get<double>());
      std::string dis =
          j["max_disagreement"].is_null()
              ? "– (0 both proven)"
              : fmt::format("{:.2g} ({} both proven)", j["max_disagreement"].get<double>(),
                            j["both_proven"].get<int>());
      if (j["disagree"].get<int>() > 0)
        dis = fmt::format("**{} DISAGREE** {}", j["disagree"].get<int>(), dis);
      r += fmt::format(" {} | {} |", ratio, dis);
    }
  }
  return r + "\n";
}

struct BenchOptions {
  std::string ns = "3,5,10,15,20", shapes = "rect,star", csv, solvers = "formbench,cbc";
  std::string instances_dir;  // when given, every instance is written there as JSON
  int instances = 20;
  std::uint64_t seed = 1;
  double time_limit = 60;
  double reference_time_limit = 0;  // CBC and HiGHS, when given; else time_limit
  bool reference_given = false;
  bool skip_cbc = false;
  Format format = Format::kText;
  milp::Settings settings = milp::default_settings();  // optimal's options but --time-limit
};

void csv_row(std::ostream& csv, const std::string& cls, int n, std::uint64_t seed,
             const std::string& env, const std::string& solver, const Outcome& o) {
  csv << cls << "," << n << "," << seed << "," << env << "," << solver << "," << o.status << ","
      << (std::isnan(o.objective) ? std::string() : fmt::format("{}", o.objective)) << ","
      << (std::isnan(o.time_s) ? std::string() : fmt::format("{:.6f}", o.time_s)) << ","
      << (o.nodes < 0 ? std::string() : std::to_string(o.nodes)) << ","
      << (o.certified < 0 ? std::string() : std::to_string(o.certified)) << ","
      << (std::isnan(o.bound) ? std::string() : fmt::format("{}", o.bound)) << "\n";
  csv.flush();
}

// DIR/<class>_N<n>_seed<seed>.json: the instance of one benchmark row, for `formbench optimal`.
std::string instance_path(const std::string& dir, const std::string& cls, int n,
                          std::uint64_t seed) {
  return fmt::format("{}/{}_N{}_seed{}.json", dir, cls, n, seed);
}

// Solves every class x N x instance with every solver; prints the text table as it goes.
void run_cells(const BenchOptions& o, const std::vector<InstanceClass>& classes,
               const std::vector<int>& ns, const std::vector<std::string>& solvers,
               const milp::Settings& settings, double ref_limit, std::ostream* csv,
               nlohmann::json* rows, int* flagged) {
  if (o.format == Format::kText) std::cout << table_header(solvers) << std::flush;
  for (const InstanceClass& cls : classes)
    for (int n : ns) {
      Cell cell;
      cell.cls = cls.name;
      cell.n = n;
      cell.runs = o.instances;
      for (int k = 0; k < o.instances; ++k) {
        const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
        std::string env;
        const Instance inst = make_instance(cls, n, seed, &env);
        if (!o.instances_dir.empty())
          write_file_atomic(instance_path(o.instances_dir, cls.name, n, seed),
                            instance_to_json(inst).dump(2) + "\n");
        for (const std::string& s : solvers) {
          Outcome r = s == "formbench" ? solve_formbench(inst, settings)
                      : s == "cbc"     ? solve_cbc(inst, ref_limit)
                                       : solve_highs(inst, ref_limit);
          if (r.status == "error")
            std::cerr << "\nbench-milp: " << s << " failed on " << cls.name << " N=" << n
                      << " seed " << seed << ": " << r.message << "\n";
          if (csv) csv_row(*csv, cls.name, n, seed, env, s, r);
          cell.by_solver[s].push_back(r);
        }
        const Outcome& fb = cell.by_solver["formbench"].back();
        for (const std::string& s : solvers) {
          if (s == "formbench") continue;
          const Outcome& other = cell.by_solver[s].back();
          const double d = disagreement(fb, other);
          if (!std::isnan(d) && d > kDisagreeTolerance) {
            ++*flagged;
            std::cerr << fmt::format(
                "\n*** DISAGREEMENT *** {} N={} seed {}: formbench {} {} vs {} {} {} (|diff| "
                "{:.3g} > {:g})\n",
                cls.name, n, seed, fb.status, fb.objective, s, other.status, other.objective, d,
                kDisagreeTolerance);
          }
        }
        std::cerr << "." << std::flush;
      }
      std::cerr << "\n";
      const nlohmann::json row = cell_json(cell, solvers);
      rows->push_back(row);
      if (o.format == Format::kText) std::cout << table_row(row, solvers) << std::flush;
    }
}

int run_bench_milp(const BenchOptions& o) {
  const std::vector<int> ns = parse_int_list(o.ns, "--n", 200);
  require(o.instances >= 1, "--instances must be at least 1");
  const std::vector<InstanceClass> classes = parse_classes(o.shapes);
  std::vector<std::string> solvers = parse_solvers(o.solvers);
  if (o.skip_cbc) solvers.erase(std::remove(solvers.begin(), solvers.end(), "cbc"), solvers.end());
  milp::Settings settings = o.settings;
  settings.time_limit_s = o.time_limit;
  milp::validate_settings(settings);
  const double ref_limit = o.reference_given ? o.reference_time_limit : o.time_limit;
  require(std::isfinite(ref_limit) && ref_limit > 0 && ref_limit <= 1e6,
          "option --reference-time-limit must lie in (0, 1e6]");
  check_solvers_available(solvers);
  if (!o.csv.empty()) check_output_path(o.csv);
  if (!o.instances_dir.empty())
    check_output_path(instance_path(o.instances_dir, classes.front().name, ns.front(), o.seed));
  // Every solve is streamed into the CSV's temporary file as it finishes (lib's atomic writer
  // renames it into place at the end).
  nlohmann::json rows = nlohmann::json::array();
  int flagged = 0;
  auto run_all = [&](std::ostream* csv) {
    if (csv) *csv << "class,n,seed,env,solver,status,objective,time_s,nodes,certified,bound\n";
    run_cells(o, classes, ns, solvers, settings, ref_limit, csv, &rows, &flagged);
  };
  if (o.csv.empty())
    run_all(nullptr);
  else
    write_file_atomic(o.csv, [&](std::ostream& csv) { run_all(&csv); });
  if (flagged)
    std::cerr << "bench-milp: *** " << flagged << " DISAGREEMENT(S) beyond " << kDisagreeTolerance
              << " (see above) ***\n";
  if (o.format == Format::kJson)
    print_json({{"rows", rows},
                {"solvers", solvers},
                {"time_limit_s", o.time_limit},
                {"reference_time_limit_s", ref_limit},
                {"disagreements", flagged}});
  return 0;
}

}  // namespace

void add_bench_milp_command(CLI::App& app, Action* action) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench-milp", "Benchmark the exact solver against CBC and HiGHS on seeded instances");
  cmd->add_option("--n", o->ns, "Team sizes, comma separated (at most 200)")->capture_default_str();
  cmd->add_option("--shapes", o->shapes,
                  "Instance classes: rect (Table IV), star (E5 with cavities), E1..E5 (scenes "
                  "from the robots' start positions), scene (E1..E5 in turn over the seeds)")
      ->capture_default_str();
  cmd->add_option("--solvers", o->solvers, "formbench first, then any of cbc, highs")
      ->capture_default_str();
  cmd->add_option("--instances", o->instances, "Instances per N and class")->capture_default_str();
  cmd->add_option("--seed", o->seed, "First seed")->capture_default_str();
  cmd->add_option("--time-limit", o->time_limit,
                  "Per-solve limit, seconds (formbench; also the "
                  "others unless --reference-time-limit)")
      ->capture_default_str();
  cmd->add_option("--reference-time-limit", o->reference_time_limit,
                  "Per-solve limit of CBC and HiGHS, seconds");
  cmd->add_option("--csv", o->csv, "Write every solve to this CSV file");
  cmd->add_flag("--skip-cbc", o->skip_cbc, "Drop cbc from --solvers");
  cmd->add_option("--instances-dir", o->instances_dir,
                  "Write every instance to DIR/<class>_N<n>_seed<seed>.json (an existing "
                  "directory), to rerun one with `formbench optimal --instance`");
  // formbench's own settings, as optimal has them (--time-limit is the one above), so that a
  // part of the search can be switched off for a whole benchmark (e.g. --symmetry 0).
  for (const milp::OptionInfo& info : milp::settings_table())
    if (std::string(info.name) != "time-limit")
      cmd->add_option(std::string("--") + info.name, o->settings.*(info.member),
                      std::string("formbench: ") + info.description)
          ->capture_default_str();
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o, cmd]() {
    o->reference_given = cmd->count("--reference-time-limit") > 0;
    return run_bench_milp(*o);
  });
}

}  // namespace formbench::cli
