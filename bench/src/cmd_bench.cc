// `formbench table3`, `table4`, `merge`, `compare` and `render` (SPEC §6, §7): the command
// line of the benchmark harness (formbench::bench).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cli_common.h"
#include "formbench/baselines/formation.h"
#include "formbench/bench/compare.h"
#include "formbench/bench/figures.h"
#include "formbench/bench/report.h"
#include "formbench/bench/study.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/limits.h"
#include "formbench/lib/svg.h"
#include "formbench/milp/formation.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/world.h"
#include "store.h"

namespace formbench::cli {

using bench::MethodRegistry;
using bench::Scorer;
using nlohmann::json;

namespace {

// ---------------------------------------------------------------------------------------------
// Where the modules plug in. Each method is one call on the registry; the scorer is one
// function. Until a module lands its names are registered as unavailable, so asking for them
// fails with a plain exit-2 message instead of "unknown method".

MethodRegistry cli_registry() {
  MethodRegistry reg = bench::builtin_registry();
  for (const baselines::Method m : baselines::all_methods()) {
    const std::string name = baselines::method_name(m);
    reg.register_method(
        name,
        [m](const bench::RunSpec& r, const Scene& scene) {
          baselines::FormationProblem problem = baselines::problem_from_scene(scene);
          problem.seed = r.method_seed;
          return baselines::make_formation(m, problem);
        },
        json{{"module", "baselines"}, {"method", name}});
  }
  // Rollouts of the policy module: imported MAPPO actors ("policy:FILE") and scripted
  // controllers ("scripted:NAME"), on the VMAS replica. A run ends at its first successful step
  // (SPEC §5), whose formation is the one scored; run 0 keeps its trajectory for figures.
  auto rollout_family = [](const std::string& prefix) {
    return [prefix](const std::string& argument) {
      const std::string spec = prefix == "scripted" ? "scripted:" + argument : argument;
      std::shared_ptr<const policy::Controller> proto = policy::make_controller(spec);
      // Each policy runs on its own physics (its weights file's), as `eval` does.
      const policy::PhysicsSettings physics = policy::controller_physics(*proto);
      bench::Method m;
      m.name = prefix + ":" + argument;
      m.is_rollout = true;
      m.description = {{"module", "policy"},
                       {"controller", proto->name()},
                       {"physics", policy::physics_to_json(physics)},
                       {"vmas_physics", policy::vmas_physics_note(physics)},
                       {"observation_layout", proto->layout().to_json()}};
      m.run = [proto, physics](const bench::RunSpec& r, const Scene& scene) {
        policy::EpisodeSettings settings;
        settings.physics = physics;
        settings.stop_at_success = r.stop_at_success;
        settings.max_steps = r.max_steps;
        settings.record_trajectory = r.run == 0;
        std::unique_ptr<policy::Controller> controller = proto->clone();
        const policy::EpisodeResult e = policy::run_episode(scene, *controller, settings);
        bench::MethodOutcome out;
        out.formation = e.final_positions;
        out.rollout = true;
        if (e.success_step >= 0) out.success_step = e.success_step;
        out.steps = e.steps;
        if (settings.record_trajectory) {
          // Per robot, its position per step (the policy module records per step, per robot).
          const size_t n = e.final_positions.size();
          out.trajectory.assign(n, {});
          for (const auto& step : e.trajectory)
            for (size_t i = 0; i < n && i < step.size(); ++i) out.trajectory[i].push_back(step[i]);
        }
        return out;
      };
      return m;
    };
  };
  reg.register_family("policy", rollout_family("policy"));
  reg.register_family("scripted", rollout_family("scripted"));
  register_file_methods(reg);  // file:PATH, formations from another simulator (cmd_scenes.cc)
  return reg;
}

// The L1 scorer (paper §IV-D, SPEC §3): the L1 transport cost from the final formation to the
// closest balanced formation with spacing 2 r_a, solved to proven optimality by formbench's own
// branch-and-bound on the run's footprint (rectangles for Table IV, convex pieces for E1-E5).
Scorer cli_scorer() {
  Scorer s;
  s.name = "milp";
  const milp::Settings settings = milp::default_settings();
  s.description = {{"solver", "formbench::milp::closest_balanced_formation"},
                   {"spacing", "2 * agent_radius (L-infinity)"},
                   {"time_limit_s", settings.time_limit_s},
                   {"node_limit", settings.node_limit},
                   {"absolute_gap", settings.absolute_gap},
                   {"relative_gap", settings.relative_gap},
                   {"certify", settings.certify}};
  s.fn = [settings](const Scene& scene, const std::vector<Vec2>& formation) {
    Instance inst;
    inst.footprint = scene.footprint;
    inst.com = scene.com;
    inst.robots = formation;
    inst.spacing = 2.0 * scene.agent_radius;
    const milp::FormationResult r = milp::closest_balanced_formation(inst, settings);
    bench::Score score;
    score.status = milp::status_name(r.status);
    if (!r.targets.empty()) score.l1_cost = r.objective;
    if (std::isfinite(r.bound)) score.bound = r.bound;
    score.certified = r.certified;
    score.optimal = r.targets;
    return score;
  };
  return s;
}

// ---------------------------------------------------------------------------------------------
// Interruption: the first SIGINT/SIGTERM asks the study to start no new run; runs in flight
// finish and are saved. The handler resets itself, so a second signal ends the process at once
// (finished runs are on disk either way).

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct StudyOpts {
  std::vector<std::string> methods;
  std::vector<int> ns{3, 5, 10, 15, 20};
  std::vector<std::string> envs;
  int runs = 100;
  std::uint64_t seed = 1;
  int max_steps = 400;
  int jobs = 1;
  bool resume = false;
  std::string shard = "0/1";
  std::string out;
  int run_delay_ms = 0;
  bool score = true;  // table3 scores only with --score (the MILP on star polygons is costly)
  bool no_stop = false;
  double object_scale = 1, com_shift_scale = 1;
  bool random_object_pose = false;
  Format format = Format::kText;
};

void add_study_options(CLI::App* cmd, StudyOpts* o) {
  cmd->add_option("--n", o->ns, "Team sizes N, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--runs", o->runs, "Runs per (method, environment, N) cell")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Study seed (every run seed derives from it)")
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Worker threads (results do not depend on it)")
      ->capture_default_str();
  cmd->add_flag("--resume", o->resume, "Continue the study in --out, skipping finished runs");
  cmd->add_option("--shard", o->shard, "Run only slice i/n (0 <= i < n) of the study")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_flag("--no-stop", o->no_stop,
                "Run rollouts to the step limit and score the last step's formation (success "
                "there is the sustained-success rate); default: stop at the first success");
  cmd->add_option("--run-delay-ms", o->run_delay_ms,
                  "Testing aid: pause after each run (to interrupt a study midway)")
      ->group("");  // hidden
  add_format_option(cmd, &o->format);
}

int run_study_command(bench::StudySettings settings, const StudyOpts& o) {
  settings.ns = o.ns;
  settings.runs = o.runs;
  settings.seed = o.seed;
  settings.shard = bench::parse_shard(o.shard);
  settings.stop_at_success = !o.no_stop;
  settings.object_scale = o.object_scale;
  settings.com_shift_scale = o.com_shift_scale;
  settings.random_object_pose = o.random_object_pose;
  bench::validate(settings);
  check_file_methods(settings);
  require(o.jobs >= 1, "--jobs must be at least 1");
  require(o.run_delay_ms >= 0, "--run-delay-ms must be >= 0");

  bench::ExecutionOptions ex;
  ex.jobs = o.jobs;
  ex.out_dir = o.out;
  ex.resume = o.resume;
  ex.progress = ::isatty(STDERR_FILENO) == 1;
  ex.stop = &g_stop;
  ex.run_delay_ms = o.run_delay_ms;
  install_stop_handlers();

  const MethodRegistry registry = cli_registry();
  const Scorer scorer = o.score ? cli_scorer() : bench::unscored_scorer();
  // Some bad input shows only when the first run starts (a policy built for another N), after
  // the study directory was made: a directory this command created and that holds no finished
  // run is removed again, so bad input leaves no partial output. Finished runs are kept for
  // --resume.
  std::error_code ec;
  const bool out_existed = std::filesystem::exists(o.out, ec);
  bench::StudyResult r;
  try {
    r = bench::run_study(settings, registry, scorer, ex);
  } catch (const bench::StudyBusy&) {
    throw;  // the directory is another process's study: never clean it up
  } catch (const InputError&) {
    bool finished_runs = false;
    for (const auto& e : std::filesystem::directory_iterator(o.out + "/runs", ec))
      finished_runs = finished_runs || e.path().extension() == ".json";
    if (!out_existed && !finished_runs) std::filesystem::remove_all(o.out, ec);
    throw;
  }
  const std::string what = bench::study_kind_name(settings.kind);
  if (!r.complete) {
    const int sig = g_signal != 0 ? static_cast<int>(g_signal) : SIGINT;
    std::cerr
        << fmt::format(
               "formbench {}: interrupted by {}: {} of {} runs finished and saved in {}/runs; "
               "rerun the same command with --resume to finish",
               what, sig == SIGTERM ? "SIGTERM" : "SIGINT", r.records.size(), r.planned, o.out)
        << std::endl;
    if (o.format == Format::kJson)
      print_json({{"complete", false}, {"finished", r.records.size()}, {"planned", r.planned}});
    return 128 + sig;
  }
  std::cerr << fmt::format("formbench {}: {} runs ({} resumed, {} computed) in {:.1f} s -> {}/",
                           what, r.planned, r.resumed, r.executed, r.wall_seconds, o.out)
            << std::endl;
  if (o.format == Format::kJson) {
    print_json(json::parse(bench::read_text_file(o.out + "/summary.json")));
  } else {
    std::cout << bench::read_text_file(o.out + "/table.md");
  }
  return 0;
}

void add_render_scene_command(CLI::App* render, Action* action) {
  struct Opts {
    std::string env = "E1", out;
    int n = 5;
    std::uint64_t seed = 1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = render->add_subcommand("scene", "A scene E1..E5 or table4 (paper Fig. 4 style)");
  cmd->add_option("--env", o->env, "E1..E5 or table4")->capture_default_str();
  cmd->add_option("--n", o->n, "Number of robots")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Scene seed")->capture_default_str();
  cmd->add_option("--out", o->out, "SVG file")->required();
  on_run(cmd, action, [o]() {
    require(o->n >= 1, "--n must be at least 1");
    const Scene scene = generate_scene(parse_env(o->env), o->n, o->seed);
    write_file_atomically(o->out, render_scene_svg(scene));
    return 0;
  });
}

void add_render_formation_command(CLI::App* render, Action* action) {
  struct Opts {
    std::string instance, targets, out, title;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = render->add_subcommand(
      "formation", "Fig. 5: an instance's robots against target positions with L1 paths");
  cmd->add_option("--instance", o->instance, "Instance JSON (footprint, com, robots)")->required();
  cmd->add_option("--targets", o->targets,
                  "JSON with \"targets\": [[x,y],...] (e.g. `formbench optimal --format json`)");
  cmd->add_option("--title", o->title, "Figure title");
  cmd->add_option("--out", o->out, "SVG file")->required();
  on_run(cmd, action, [o]() {
    const Instance inst = read_instance(o->instance);
    std::vector<Vec2> targets;
    if (!o->targets.empty()) {
      const json j = read_json_file(o->targets);
      require(j.is_object() && j.contains("targets"), o->targets + ": no \"targets\" array");
      targets = bench::points_from_json(j["targets"], o->targets);
      require(targets.size() == inst.robots.size(),
              o->targets + ": " + std::to_string(targets.size()) + " targets for " +
                  std::to_string(inst.robots.size()) + " robots");
    }
    write_file_atomically(o->out, bench::render_formation_svg(inst.footprint, inst.com, inst.robots,
                                                              targets, inst.spacing / 2, o->title));
    return 0;
  });
}

void add_render_trajectory_command(CLI::App* render, Action* action) {
  struct Opts {
    std::string instance, trajectory, out, title;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = render->add_subcommand("trajectory", "Robot trajectories over a scene");
  cmd->add_option("--instance", o->instance, "Instance or scene JSON")->required();
  cmd->add_option("--trajectory", o->trajectory,
                  "JSON with \"trajectories\": one [[x,y],...] path per robot")
      ->required();
  cmd->add_option("--title", o->title, "Figure title");
  cmd->add_option("--out", o->out, "SVG file")->required();
  on_run(cmd, action, [o]() {
    const Instance inst = read_instance(o->instance);
    const std::vector<std::vector<Vec2>> paths = bench::read_trajectories(o->trajectory);
    require(paths.size() == inst.robots.size(),
            o->trajectory + ": " + std::to_string(paths.size()) + " trajectories for " +
                std::to_string(inst.robots.size()) + " robots");
    Scene scene;
    scene.footprint = inst.footprint;
    scene.com = inst.com;
    scene.obstacles = inst.obstacles;
    scene.agent_radius = inst.spacing / 2;
    write_file_atomically(o->out, bench::render_trajectory_svg(scene, paths, o->title));
    return 0;
  });
}

void add_render_run_command(CLI::App* render, Action* action) {
  struct Opts {
    std::string study, out, kind = "formation";
    std::size_t index = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = render->add_subcommand("run", "A figure of one finished run of a study");
  cmd->add_option("--study", o->study, "Study directory (--out of table3/table4)")->required();
  cmd->add_option("--index", o->index, "Run index (runs.csv's index column)")->required();
  cmd->add_option("--kind", o->kind, "formation (Fig. 5), trajectory or scene")
      ->check(CLI::IsMember({"formation", "trajectory", "scene"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "SVG file")->required();
  on_run(cmd, action, [o]() {
    const bench::StoredStudy s = bench::read_study_dir(o->study);
    const bench::RunRecord* rec = nullptr;
    for (const bench::RunRecord& r : s.records)
      if (r.spec.index == o->index) rec = &r;
    require(rec != nullptr, o->study + ": run " + std::to_string(o->index) +
                                " is not a finished run of this study");
    const Scene scene = generate_scene(rec->spec.env, rec->spec.n, rec->spec.scene_seed);
    const std::string title =
        fmt::format("{}, {}, N={}, run {}", bench::method_display_name(rec->spec.method),
                    env_name(rec->spec.env), rec->spec.n, rec->spec.run);
    std::string svg;
    if (o->kind == "scene") {
      svg = render_scene_svg(scene, {}, title);
    } else if (o->kind == "trajectory") {
      require(!rec->trajectory.empty(),
              o->study + ": run " + std::to_string(o->index) +
                  " has no stored trajectory (kept for run 0 of each cell of rollouts)");
      svg = bench::render_trajectory_svg(scene, rec->trajectory, title);
    } else {
      svg = bench::render_formation_svg(scene.footprint, scene.com, rec->formation,
                                        rec->score.optimal, scene.agent_radius,
                                        title + ": L1 " + rec->score.status);
    }
    write_file_atomically(o->out, svg);
    return 0;
  });
}

void add_render_commands(CLI::App& app, Action* action) {
  CLI::App* render =
      app.add_subcommand("render", "Figures as SVG: scene, formation, trajectory, run");
  render->require_subcommand(1);
  add_render_scene_command(render, action);
  add_render_formation_command(render, action);
  add_render_trajectory_command(render, action);
  add_render_run_command(render, action);
}

void add_table4_command(CLI::App& app, Action* action) {
  auto o = std::make_shared<StudyOpts>();
  o->methods = {"random", "dud_em", "ccvt"};
  o->out = "formbench-table4";
  CLI::App* cmd = app.add_subcommand(
      "table4", "Paper's Table IV: L1 cost, success and S_load per method and N");
  cmd->add_option("--methods", o->methods,
                  "Methods, comma-separated: random, dud_em, ccvt, policy:FILE, scripted:NAME, "
                  "start (reference: the unchanged start positions)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--object-scale", o->object_scale,
                  "Protocol: the object size P_s times this (paper: 1; 0.4, 0.8 for N >= 15)")
      ->capture_default_str();
  cmd->add_option("--com-shift-scale", o->com_shift_scale,
                  "Protocol: the CoM-shift sigma (0.1 P_s / 2) times this")
      ->capture_default_str();
  cmd->add_flag("--random-object-pose", o->random_object_pose,
                "Protocol: the object at a random rotation and translation (within 0.45, in the "
                "arena); default: centred, axis-aligned");
  add_study_options(cmd, o.get());
  on_run(cmd, action, [o]() {
    bench::StudySettings s;
    s.kind = bench::StudyKind::kTable4;
    s.methods = o->methods;
    s.envs = {Env::kTable4};
    return run_study_command(s, *o);
  });
}

void add_table3_command(CLI::App& app, Action* action) {
  auto o = std::make_shared<StudyOpts>();
  o->runs = 150;
  o->envs = {"E1", "E2", "E3", "E4", "E5"};
  o->out = "formbench-table3";
  auto policy = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "table3", "Paper's Table III: SR and MES of a controller per environment and N");
  cmd->add_option("--policy", *policy,
                  "Controller: a weights FILE, scripted:NAME, or start (reference: robots that "
                  "never move)")
      ->required();
  cmd->add_option("--envs", o->envs, "Environments, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "Steps per rollout")->capture_default_str();
  o->score = false;
  cmd->add_flag("--score", o->score,
                "Also score the final formations by their L1 cost to the closest optimal one");
  add_study_options(cmd, o.get());
  on_run(cmd, action, [o, policy]() {
    bench::StudySettings s;
    s.kind = bench::StudyKind::kTable3;
    const std::string& p = *policy;
    const bool named = p == "start" || p.rfind("scripted:", 0) == 0 || p.rfind("policy:", 0) == 0 ||
                       p.rfind("file:", 0) == 0;
    s.methods = {named ? p : "policy:" + p};
    s.envs.clear();
    for (const std::string& e : o->envs) s.envs.push_back(parse_env(e));
    s.max_steps = o->max_steps;
    return run_study_command(s, *o);
  });
}

void add_merge_command(CLI::App& app, Action* action) {
  struct Opts {
    std::string out;
    std::vector<std::string> shards;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Combine the shard directories of one study into the files of a single run");
  cmd->add_option("--out", o->out, "Output directory (new)")->required();
  cmd->add_option("shards", o->shards, "Shard directories (--out of each --shard i/n run)")
      ->required();
  on_run(cmd, action, [o]() {
    bench::merge_shards(o->out, o->shards);
    std::cerr << "formbench merge: " << o->shards.size() << " shards -> " << o->out << "/"
              << std::endl;
    return 0;
  });
}

void add_compare_command(CLI::App& app, Action* action) {
  struct Opts {
    std::string baseline, current, tolerances;
    bool verbose = false;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Check a summary.json against a baseline (exit 0 ok, 1 regression, 2 bad file)");
  cmd->add_option("--baseline", o->baseline, "Baseline summary.json")->required();
  cmd->add_option("--current", o->current, "Current summary.json")->required();
  cmd->add_option("--tolerances", o->tolerances, "Tolerance file (see bench/README.md)");
  cmd->add_flag("--verbose", o->verbose, "List passing metrics too");
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    bench::Tolerances tol;
    if (!o->tolerances.empty())
      tol = bench::parse_tolerances(read_json_file(o->tolerances), o->tolerances);
    const json base = read_json_file(o->baseline);
    const json cur = read_json_file(o->current);
    const bench::Comparison c = bench::compare_summaries(base, o->baseline, cur, o->current, tol);
    if (o->format == Format::kJson)
      print_json(bench::comparison_json(c));
    else
      std::cout << bench::format_comparison(c, o->verbose);
    return c.regression() ? 1 : 0;
  });
}

}  // namespace

void add_bench_commands(CLI::App& app, Action* action) {
  add_table4_command(app, action);
  add_table3_command(app, action);
  add_merge_command(app, action);
  add_compare_command(app, action);
  add_render_commands(app, action);
}

}  // namespace formbench::cli
