// `formbench formation` (SPEC §7): a baseline formation for an instance, with the load metrics
// of its targets, and optionally a figure comparing every baseline on the instance.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "formbench/baselines/figure.h"
#include "formbench/baselines/formation.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"

namespace formbench::cli {

namespace {

nlohmann::json points_json(const std::vector<Vec2>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec2& p : pts) a.push_back({p.x, p.y});
  return a;
}

std::string panel_title(baselines::Method m, const LoadResult& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s  S_load %.2f%s", baselines::method_name(m).c_str(), r.s_load,
                r.success ? "  (success)" : "");
  return buf;
}

}  // namespace

void add_baseline_commands(CLI::App& app, Action* action) {
  struct Opts {
    std::string method, instance, svg;
    std::uint64_t seed = 0;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "formation", "A baseline formation (random, dud_em, ccvt) for an instance, with its loads");
  cmd->add_option("--method", o->method, "Baseline: random, dud_em or ccvt")->required();
  cmd->add_option("--instance", o->instance, "Instance JSON file (its robots are the starts)")
      ->required();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->add_option("--svg", o->svg,
                  "Also write a figure: the footprint with every baseline's formation, the CoM "
                  "and the robots' centroid");
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    const baselines::Method method = baselines::parse_method(o->method);
    const Instance inst = read_instance(o->instance);
    const baselines::FormationProblem problem = baselines::problem_from_instance(inst, o->seed);
    baselines::FormationReport rep;
    try {
      rep = baselines::run_formation(method, problem);
    } catch (const InputError& e) {
      throw InputError(o->instance + ": " + e.what());
    }
    const LoadResult loads = evaluate_loads(inst.footprint, inst.com, rep.positions);

    if (!o->svg.empty()) {
      std::vector<baselines::FormationPanel> panels;
      for (baselines::Method m : baselines::all_methods()) {
        // The figure runs the other baselines too; their errors must still name the file.
        std::vector<Vec2> f;
        try {
          f = m == method ? rep.positions : baselines::make_formation(m, problem);
        } catch (const InputError& e) {
          throw InputError(o->instance + ": --svg draws every baseline, and " +
                           baselines::method_name(m) + " failed: " + e.what());
        }
        panels.push_back({panel_title(m, evaluate_loads(inst.footprint, inst.com, f)), f});
      }
      const double radius = default_agent_radius(problem.n);
      write_file_atomically(
          o->svg, baselines::render_formations_svg(inst.footprint, inst.com, panels, radius));
    }

    if (o->format == Format::kJson) {
      nlohmann::json j = load_metrics_json(loads);
      j["method"] = baselines::method_name(method);
      j["seed"] = o->seed;
      j["targets"] = points_json(rep.positions);
      nlohmann::json diag = nlohmann::json::object();
      for (const auto& [name, value] : rep.diagnostics) diag[name] = value;
      j["diagnostics"] = diag;
      print_json(j);
    } else {
      std::cout << baselines::method_name(method) << " formation, N=" << problem.n
                << ", seed=" << o->seed << "\n";
      for (size_t i = 0; i < rep.positions.size(); ++i)
        std::cout << "robot " << i << " -> (" << rep.positions[i].x << ", " << rep.positions[i].y
                  << ") load " << loads.loads[i] << "\n";
      std::cout << "S_load " << loads.s_load << " (tau_s " << loads.tau_s
                << "), max load difference " << loads.max_load_diff << ", success "
                << (loads.success ? "yes" : "no") << ", strict "
                << (loads.strict_success ? "yes" : "no") << "\n";
    }
    return 0;
  });
}

}  // namespace formbench::cli
