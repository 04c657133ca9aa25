// `formbench optimal` (SPEC §7) and `formbench bench-polish`; `formbench bench-milp` is in
// cmd_bench_milp.cc.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/io.h"
#include "formbench/lib/load_model.h"
#include "formbench/milp/cbc.h"
#include "formbench/milp/euclidean_polish.h"
#include "formbench/milp/export.h"
#include "formbench/milp/formation.h"
#include "formbench/milp/instances.h"
#include "formbench/milp/targets_check.h"
#include "milp_cli.h"

namespace formbench::cli {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

static nlohmann::json result_json(const Instance& inst, const milp::FormationResult& r,
                                  const std::optional<milp::TargetsCheck>& check) {
  nlohmann::json targets = nlohmann::json::array(), exact = nlohmann::json::array();
  for (const Vec2& t : r.targets) targets.push_back({t.x, t.y});
  for (const auto& [x, y] : r.exact_targets) exact.push_back({x, y});
  nlohmann::json j = {{"status", milp::status_name(r.status)},
                      {"objective", finite_or_null(r.objective)},
                      {"bound", finite_or_null(r.bound)},
                      {"gap", finite_or_null(r.gap)},
                      {"targets", targets},
                      {"exact_targets", exact},
                      {"nodes", r.nodes},
                      {"lp_iterations", r.lp_iterations},
                      {"time_s", r.time_s},
                      {"certified", r.certified},
                      {"exact_feasible", r.exact_feasible},
                      {"safe_bound", finite_or_null(r.safe_bound)},
                      {"n", inst.robots.size()},
                      {"spacing", inst.spacing}};
  if (!r.targets.empty()) {
    j["s_load"] = evaluate_loads(inst.footprint, inst.com, r.targets).s_load;
    // What a user's own checks say about the printed doubles (exact over their values).
    const milp::TargetsCheck& c = *check;
    j["targets_objective"] = c.l1_cost;
    j["targets_check"] = {{"inside", c.inside},
                          {"exactly_inside", c.exactly_inside},
                          {"centroid_error", c.centroid_error},
                          {"spacing_shortfall", c.spacing_shortfall}};
  }
  if (!r.exact_targets.empty()) {
    j["exact_objective"] = milp::exact_l1_cost(inst, r.exact_targets);
    j["numbers"] =
        "exact_targets and exact_objective are exact rationals (the certificate: every constraint "
        "holds exactly); objective is exact_objective rounded to nearest; targets are "
        "exact_targets rounded into the footprint (each inside exactly and by lib's contains), "
        "targets_objective is their exact L1 cost rounded to nearest, and targets_check says "
        "how far the doubles miss the centroid and the spacing";
  }
  return j;
}

std::vector<milp::InstanceShape> parse_shape_list(const std::string& list) {
  std::vector<milp::InstanceShape> shapes;
  std::stringstream ss(list);
  std::string s;
  while (std::getline(ss, s, ',')) shapes.push_back(milp::parse_instance_shape(s));
  require(!shapes.empty(), "--shapes is empty");
  return shapes;
}

std::vector<int> parse_int_list(const std::string& s, const std::string& what, int max_value) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const int v = std::stoi(item, &used);
      require(used == item.size() && v >= 1 && v <= max_value, "");
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not an integer in [1, " +
                       std::to_string(max_value) + "]");
    }
  }
  require(!out.empty(), what + " is empty");
  return out;
}

static nlohmann::json polish_json(const milp::PolishResult& p) {
  nlohmann::json targets = nlohmann::json::array();
  for (const Vec2& t : p.targets) targets.push_back({t.x, t.y});
  return {{"status", milp::polish_status_name(p.status)},
          {"objective", finite_or_null(p.objective)},
          {"lower_bound", finite_or_null(p.lower_bound)},
          {"lower_bound_status", p.lower_bound_status},
          {"start_objective", finite_or_null(p.start_objective)},
          {"targets", targets},
          {"regions", p.regions},
          {"ipopt_status", p.ipopt_status},
          {"ipopt_iterations", p.ipopt_iterations},
          {"message", p.message},
          {"polish_time_s", p.polish_time_s},
          {"lower_bound_time_s", p.lower_bound_time_s}};
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

namespace {

void add_optimal_command(CLI::App& app, Action* action) {
  {
    struct Opts {
      std::string instance, export_lp, export_mps;
      bool no_certify = false, euclidean = false;
      Format format = Format::kText;
      milp::Settings settings = milp::default_settings();
    };
    auto o = std::make_shared<Opts>();
    CLI::App* cmd = app.add_subcommand(
        "optimal", "Exact L1-closest balanced formation (own branch-and-bound, certified)");
    cmd->add_option("--instance", o->instance, "Instance JSON file")->required();
    for (const milp::OptionInfo& info : milp::settings_table())
      cmd->add_option(std::string("--") + info.name, o->settings.*(info.member), info.description)
          ->capture_default_str();
    cmd->add_option("--export-lp", o->export_lp, "Also write the big-M MILP in CPLEX-LP format");
    cmd->add_option("--export-mps", o->export_mps, "Also write the big-M MILP in MPS format");
    cmd->add_flag("--no-certify", o->no_certify, "Skip the exact rational certification");
    cmd->add_flag("--euclidean", o->euclidean,
                  "Also polish to true circular spacing with Ipopt (regions fixed) and bracket "
                  "the Euclidean optimum (lower bound: inscribed-K-gon MILP)");
    add_format_option(cmd, &o->format);
    on_run(cmd, action, [o]() {
      // --time-limit covers the whole command and time_s is its wall time: reading and checking
      // the instance (a 20,000-vertex polygon is not free) and the exports are taken off the
      // solver's budget, and time_s is measured when the result and its checks are ready (the
      // --euclidean polish reports its own times).
      const auto started = std::chrono::steady_clock::now();
      const auto since_start = [started] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      };
      const Instance inst = read_instance(o->instance);
      milp::validate_settings(o->settings);
      o->settings.certify = !o->no_certify;
      const int facets = static_cast<int>(o->settings.spacing_facets);
      if (!o->export_lp.empty())
        write_file_atomic(o->export_lp,
                          [&](std::ostream& out) { milp::write_milp_lp(out, inst, facets); });
      if (!o->export_mps.empty())
        write_file_atomic(o->export_mps,
                          [&](std::ostream& out) { milp::write_milp_mps(out, inst, facets); });
      milp::Settings settings = o->settings;
      settings.time_limit_s = std::max(0.0, o->settings.time_limit_s - since_start());
      milp::FormationResult r = milp::closest_balanced_formation(inst, settings);
      if (!r.call_ok) throw InputError(o->instance + ": " + r.call_error);
      std::optional<milp::TargetsCheck> check;
      if (!r.targets.empty()) check = milp::check_targets(inst, r.targets, facets);
      r.time_s = since_start();
      std::optional<milp::PolishResult> polish;
      if (o->euclidean) {
        milp::PolishSettings ps;
        ps.milp = o->settings;
        polish = milp::polish_euclidean(inst, r, ps);
      }
      if (o->format == Format::kJson) {
        nlohmann::json j = result_json(inst, r, check);
        if (polish) j["euclidean"] = polish_json(*polish);
        print_json(j);
      } else {
        std::cout << "status " << milp::status_name(r.status) << ", objective "
                  << fmt::format("{:.12g}", r.objective) << ", bound "
                  << fmt::format("{:.12g}", r.bound) << ", gap " << r.gap << ", " << r.nodes
                  << " nodes, " << r.lp_iterations << " LP iterations, "
                  << fmt::format("{:.4f}", r.time_s) << " s, certified "
                  << (r.certified ? "yes" : "no") << "\n";
        if (!r.targets.empty()) {
          const milp::TargetsCheck& c = *check;
          std::cout << "targets below: L1 cost " << fmt::format("{}", c.l1_cost) << ", inside "
                    << c.inside << "/" << c.n << " (exactly " << c.exactly_inside << ")"
                    << (r.exact_targets.empty()
                            ? ""
                            : ", rounded into the footprint from the exact targets (--format "
                              "json prints those)")
                    << "\n";
        }
        for (size_t i = 0; i < r.targets.size(); ++i)
          std::cout << "robot " << i << ": (" << inst.robots[i].x << ", " << inst.robots[i].y
                    << ") -> (" << fmt::format("{}", r.targets[i].x) << ", "
                    << fmt::format("{}", r.targets[i].y) << ")\n";
        if (polish) {
          const milp::PolishResult& p = *polish;
          std::cout << "euclidean: status " << milp::polish_status_name(p.status) << ", objective "
                    << fmt::format("{:.12g}", p.objective) << ", lower bound "
                    << fmt::format("{:.12g}", p.lower_bound) << " (" << p.lower_bound_status
                    << "), ipopt " << p.ipopt_status << ", " << p.ipopt_iterations
                    << " iterations, " << fmt::format("{:.4f}", p.polish_time_s) << " s"
                    << (p.message.empty() ? "" : ", " + p.message) << "\n";
          for (size_t i = 0; i < p.targets.size(); ++i)
            std::cout << "euclidean robot " << i << ": -> ("
                      << fmt::format("{:.12g}", p.targets[i].x) << ", "
                      << fmt::format("{:.12g}", p.targets[i].y) << ")\n";
        }
      }
      return 0;
    });
  }
}

void add_bench_polish_command(CLI::App& app, Action* action) {
  {
    struct Opts {
      std::string ns = "3,5", shapes = "rect,star";
      int instances = 5;
      std::uint64_t seed = 1;
      int facets = 4;
      double spacing_scale = 1;
      Format format = Format::kText;
    };
    auto o = std::make_shared<Opts>();
    CLI::App* cmd = app.add_subcommand(
        "bench-polish",
        "Euclidean polish on seeded instances: bracket gap, gain over the MILP, Ipopt time");
    cmd->add_option("--n", o->ns, "Team sizes, comma separated")->capture_default_str();
    cmd->add_option("--shapes", o->shapes, "Footprints: rect, star")->capture_default_str();
    cmd->add_option("--instances", o->instances, "Instances per N and shape")
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "First seed")->capture_default_str();
    cmd->add_option("--spacing-facets", o->facets, "K of the safe and the inscribed K-gon")
        ->check(CLI::Range(3, 64))
        ->capture_default_str();
    cmd->add_option("--spacing-scale", o->spacing_scale,
                    "Multiply each instance's spacing 2 r_a(N) (the default rarely binds)")
        ->check(CLI::Range(0.0, 100.0))
        ->capture_default_str();
    add_format_option(cmd, &o->format);
    on_run(cmd, action, [o]() {
      const std::vector<int> ns = parse_int_list(o->ns, "--n", 200);
      require(o->instances >= 1, "--instances must be at least 1");
      require(std::isfinite(o->spacing_scale), "--spacing-scale must be a number in [0, 100]");
      const std::vector<milp::InstanceShape> shapes = parse_shape_list(o->shapes);
      milp::PolishSettings ps;
      ps.milp.spacing_facets = o->facets;
      nlohmann::json rows = nlohmann::json::array();
      if (o->format == Format::kText)
        std::cout << "shape  N runs | polished | mean gap (ub-lb)/ub | mean gain over MILP | "
                     "median/max polish s | median lb s\n";
      for (milp::InstanceShape shape : shapes)
        for (int n : ns) {
          std::vector<double> gap, gain, tp, tl;
          int polished = 0;
          for (int k = 0; k < o->instances; ++k) {
            Instance inst =
                milp::benchmark_instance(shape, n, o->seed + static_cast<std::uint64_t>(k));
            inst.spacing *= o->spacing_scale;
            const milp::FormationResult r = milp::closest_balanced_formation(inst, ps.milp);
            const milp::PolishResult p = milp::polish_euclidean(inst, r, ps);
            tp.push_back(p.polish_time_s);
            tl.push_back(p.lower_bound_time_s);
            if (p.status != milp::PolishStatus::kPolished) {
              std::cerr << "[" << milp::status_name(r.status) << "/"
                        << milp::polish_status_name(p.status) << "]";
              continue;
            }
            ++polished;
            const double ub = std::max(p.objective, 1e-12);
            gap.push_back((p.objective - p.lower_bound) / ub);
            gain.push_back((r.objective - p.objective) / std::max(r.objective, 1e-12));
            std::cerr << "." << std::flush;
          }
          std::cerr << "\n";
          auto mean = [](const std::vector<double>& v) {
            double t = 0;
            for (double x : v) t += x;
            return v.empty() ? NAN : t / static_cast<double>(v.size());
          };
          const char* sname = shape == milp::InstanceShape::kRectangles ? "rect" : "star";
          const double tmax = *std::max_element(tp.begin(), tp.end());
          rows.push_back({{"shape", sname},
                          {"n", n},
                          {"runs", o->instances},
                          {"polished", polished},
                          {"mean_relative_gap", finite_or_null(mean(gap))},
                          {"mean_relative_gain", finite_or_null(mean(gain))},
                          {"median_polish_s", median(tp)},
                          {"max_polish_s", tmax},
                          {"median_lower_bound_s", median(tl)}});
          if (o->format == Format::kText)
            std::cout << fmt::format(
                "{:5} {:2} {:4} | {:4}/{:<3} | {:19.4f} | {:19.4f} | {:8.4f} {:8.4f} | {:8.4f}\n",
                sname, n, o->instances, polished, o->instances, mean(gap), mean(gain), median(tp),
                tmax, median(tl));
        }
      if (o->format == Format::kJson) print_json({{"rows", rows}});
      return 0;
    });
  }
}

}  // namespace

void add_milp_commands(CLI::App& app, Action* action) {
  add_optimal_command(app, action);
  add_bench_milp_command(app, action);
  add_bench_polish_command(app, action);
}

}  // namespace formbench::cli
