// `formbench scene` and `formbench load` (SPEC §7).
#include <iostream>

#include "cli_common.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"
#include "formbench/lib/svg.h"

namespace formbench::cli {

nlohmann::json load_metrics_json(const LoadResult& r) {
  nlohmann::json inside = nlohmann::json::array();
  for (bool b : r.inside) inside.push_back(b);
  return {{"loads", r.loads},           {"inside", inside},
          {"num_inside", r.num_inside}, {"s_load", r.s_load},
          {"tau_s", r.tau_s},           {"max_load_diff", r.max_load_diff},
          {"success", r.success},       {"strict_success", r.strict_success}};
}

void add_scene_commands(CLI::App& app, Action* action) {
  {
    struct Opts {
      std::string env = "E1";
      int n = 5;
      std::uint64_t seed = 0;
      std::string svg, out;
      Format format = Format::kText;
    };
    auto o = std::make_shared<Opts>();
    CLI::App* cmd =
        app.add_subcommand("scene", "Generate a scene (E1..E5 or table4) as an instance");
    cmd->add_option("--env", o->env, "Environment: E1..E5 or table4")->capture_default_str();
    cmd->add_option("--n", o->n, "Number of robots")->capture_default_str();
    cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
    cmd->add_option("--svg", o->svg, "Also write the scene as an SVG figure");
    cmd->add_option("--out", o->out, "Write the scene JSON to this file instead of stdout");
    add_format_option(cmd, &o->format);
    on_run(cmd, action, [o]() {
      require(o->n >= 1, "--n must be at least 1");
      const Scene scene = generate_scene(parse_env(o->env), o->n, o->seed);
      const nlohmann::json j = scene_to_json(scene);
      if (!o->svg.empty()) write_file_atomically(o->svg, render_scene_svg(scene));
      if (!o->out.empty()) write_file_atomically(o->out, j.dump(2) + "\n");
      if (o->format == Format::kJson || o->out.empty()) {
        print_json(j);
      } else {
        std::cout << env_name(scene.env) << " N=" << scene.n << " seed=" << scene.seed << ": area "
                  << scene.footprint.area() << ", " << scene.footprint.holes().size()
                  << " cavities, " << scene.obstacles.size() << " obstacles -> " << o->out << "\n";
      }
      return 0;
    });
  }
  {
    struct Opts {
      std::string instance;
      Format format = Format::kText;
    };
    auto o = std::make_shared<Opts>();
    CLI::App* cmd = app.add_subcommand("load", "Loads, S_load and success of an instance's robots");
    cmd->add_option("--instance", o->instance, "Instance JSON file")->required();
    add_format_option(cmd, &o->format);
    on_run(cmd, action, [o]() {
      const Instance inst = read_instance(o->instance);
      const LoadResult r = evaluate_loads(inst.footprint, inst.com, inst.robots);
      if (o->format == Format::kJson) {
        print_json(load_metrics_json(r));
      } else {
        for (size_t i = 0; i < r.loads.size(); ++i)
          std::cout << "robot " << i << (r.inside[i] ? " inside " : " outside") << " load "
                    << r.loads[i] << "\n";
        std::cout << "S_load " << r.s_load << " (tau_s " << r.tau_s << "), max load difference "
                  << r.max_load_diff << ", success " << (r.success ? "yes" : "no") << ", strict "
                  << (r.strict_success ? "yes" : "no") << "\n";
      }
      return 0;
    });
  }
}

}  // namespace formbench::cli
