// `formbench simulate`: steps the VMAS replica with a case file's actions (seeded rollouts, the
// format of tests/policy/fixtures/vmas-reference) and prints the trajectory shaped like real
// VMAS's reference `traj`.
#include <iostream>
#include <memory>

#include <fmt/core.h>

#include "cli_common.h"
#include "formbench/policy/vmas_case.h"
#include "store.h"

namespace formbench::cli {

void add_simulate_commands(CLI::App& app, Action* action) {
  struct Opts {
    std::string path;
    bool cull = false;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd =
      app.add_subcommand("simulate",
                         "Step the VMAS replica with a case file's actions (positions, velocities, "
                         "headings, lidar per step)");
  cmd->add_option("--case", o->path, "Case JSON (initial state, obstacles, actions [T][N][2])")
      ->required();
  cmd->add_flag("--vmas-cull", o->cull,
                "VMAS's broad-phase pair skip, as a single VMAS environment (num_envs = 1) has "
                "it (physics.broad_phase_skip)");
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    const policy::VmasCase c = policy::parse_vmas_case(bench::read_text_file(o->path), o->path);
    policy::PhysicsSettings physics = c.physics;
    if (o->cull) physics.broad_phase_skip = true;
    nlohmann::json traj = policy::simulate_vmas_case(c, physics);
    if (o->format == Format::kJson) {
      traj["physics"] = policy::physics_to_json(physics);
      std::cout << traj.dump() << std::endl;
      return 0;
    }
    fmt::print("case {}: {} agents, {} steps, {} circles, {} boxes; physics {}\n", c.name, c.n,
               c.steps, c.circles.size(), c.boxes.size(), policy::physics_to_json(physics).dump());
    const nlohmann::json& last = traj["pos"].back();
    for (int i = 0; i < c.n; ++i) {
      const auto& p = last[static_cast<size_t>(i)];
      fmt::print("agent {}: final pos ({:.9f}, {:.9f}), rot {:.9f}\n", i, p[0].get<double>(),
                 p[1].get<double>(), traj["rot"].back()[static_cast<size_t>(i)].get<double>());
    }
    return 0;
  });
}

}  // namespace formbench::cli
