// `formbench act`, `formbench eval` and `formbench tune` (SPEC §7): the policy runner's CLI.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include <fmt/core.h>

#include "cli_common.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/policy_file.h"
#include "formbench/policy/scripted.h"
#include "formbench/policy/tune.h"

namespace formbench::cli {
namespace {

using namespace formbench::policy;

nlohmann::json evaluation_json(const EvaluationResult& r, const Controller& c,
                               const EpisodeSettings& s) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const EpisodeResult& e : r.episodes) {
    nlohmann::json fp = nlohmann::json::array();
    for (const Vec2& p : e.final_positions) fp.push_back({p.x, p.y});
    episodes.push_back({{"seed", e.seed},
                        {"success", e.success},
                        {"success_step", e.success_step},
                        {"steps", e.steps},
                        {"return", e.mean_return},
                        {"collision_steps", e.collision_steps},
                        {"final_positions", fp},
                        {"final_headings", e.final_headings},
                        {"final_s_load", e.final_loads.s_load},
                        {"final_strict_success", e.final_loads.strict_success},
                        {"trajectory_hash", fmt::format("{:016x}", e.trajectory_hash)}});
  }
  return {{"controller", c.name()},
          {"env", env_name(r.env)},
          {"n", r.n},
          {"runs", r.runs},
          {"seed", r.seed},
          {"max_steps", s.max_steps},
          {"sr", r.sr},
          {"mes", r.mes},
          {"mean_return", r.mean_return},
          {"collisions_per_episode", r.collisions_per_episode},
          {"wall_s", r.wall_s},
          {"physics", physics_to_json(s.physics)},
          {"observation_layout", c.layout().to_json()},
          {"episodes", episodes}};
}

void add_act_command(CLI::App& app, Action* action) {
  struct Opts {
    std::string policy, obs;
    bool stochastic = false;
    std::uint64_t seed = 0;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("act", "Actions of an imported actor for given observations");
  cmd->add_option("--policy", o->policy, "Weights file (safetensors, see tools/export_policy.py)")
      ->required();
  cmd->add_option("--obs", o->obs, "JSON file {\"obs\": [[...], ...]}, one row per agent")
      ->required();
  cmd->add_flag("--stochastic", o->stochastic, "Sample from the TanhNormal instead of its mode");
  cmd->add_option("--seed", o->seed, "Seed of the stochastic actions")->capture_default_str();
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    const LoadedPolicy p = load_policy(o->policy);
    const nlohmann::json j = read_json_file(o->obs);
    require(j.is_object() && j.contains("obs") && j["obs"].is_array(),
            o->obs + ": expected an object with an \"obs\" array of rows");
    const int dim = p.actor.input_dim();
    std::vector<float> obs;
    int rows = 0;
    for (const auto& row : j["obs"]) {
      require(row.is_array() && static_cast<int>(row.size()) == dim,
              o->obs + ": row " + std::to_string(rows) + " must hold " + std::to_string(dim) +
                  " numbers (the policy's observation dimension)");
      for (const auto& v : row) {
        // The actor runs in float32: a double beyond float range would become infinite.
        require(v.is_number() && std::isfinite(v.get<double>()) &&
                    std::isfinite(static_cast<float>(v.get<double>())),
                o->obs + ": row " + std::to_string(rows) +
                    " holds a non-numeric value or one beyond float range");
        obs.push_back(v.get<float>());
      }
      ++rows;
    }
    require(rows >= 1, o->obs + ": \"obs\" has no rows (one row per agent is expected)");
    std::vector<float> act(static_cast<size_t>(rows) * 2);
    if (o->stochastic) {
      std::vector<Rng> rngs;
      for (int r = 0; r < rows; ++r)
        rngs.push_back(Rng::stream(o->seed, static_cast<std::uint64_t>(r)));
      std::vector<Rng*> ptr;
      for (Rng& r : rngs) ptr.push_back(&r);
      p.actor.sample(obs.data(), rows, p.meta.u_range, ptr, act.data());
    } else {
      p.actor.act(obs.data(), rows, p.meta.u_range, act.data());
    }
    for (int r = 0; r < rows; ++r)
      require(std::isfinite(act[2 * r]) && std::isfinite(act[2 * r + 1]),
              o->obs + ": row " + std::to_string(r) +
                  " drives the actor to a non-finite output (observation values too large)");
    nlohmann::json actions = nlohmann::json::array();
    for (int r = 0; r < rows; ++r) actions.push_back({act[2 * r], act[2 * r + 1]});
    if (o->format == Format::kJson) {
      print_json({{"actions", actions}});
    } else {
      for (int r = 0; r < rows; ++r)
        std::cout << "agent " << r << ": v " << act[2 * r] << " omega " << act[2 * r + 1] << "\n";
    }
    return 0;
  });
}

void add_eval_command(CLI::App& app, Action* action) {
  struct Opts {
    std::string policy, env = "E1";
    int n = 5, runs = 150, max_steps = 400, jobs = 1;
    std::uint64_t seed = 0;
    bool stochastic = false, no_stop = false;
    std::string gains;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate a policy or scripted controller (SR, MES)");
  cmd->add_option("--policy", o->policy,
                  "Weights file or scripted:NAME (e.g. scripted:load-feedback)")
      ->required();
  cmd->add_option("--env", o->env, "Environment E1..E5")->capture_default_str();
  cmd->add_option("--n", o->n, "Number of robots")->capture_default_str();
  cmd->add_option("--runs", o->runs, "Number of runs (scene seeds seed .. seed+runs-1)")
      ->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "Step limit per run")->capture_default_str();
  cmd->add_option("--seed", o->seed, "First scene seed")->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Worker threads (results do not depend on it)")
      ->capture_default_str();
  cmd->add_flag("--stochastic", o->stochastic,
                "Sample actions from the TanhNormal (seeded per run)");
  cmd->add_flag("--no-stop", o->no_stop,
                "Run every episode to --max-steps instead of stopping at success");
  cmd->add_option("--gains", o->gains,
                  "JSON file of scripted:load-feedback gains (e.g. `formbench tune --out`'s)");
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    const Env env = parse_env(o->env);
    require(env != Env::kTable4, "--env must be one of E1..E5");
    require(o->max_steps >= 1, "--max-steps must be at least 1");
    std::unique_ptr<Controller> c = make_controller(o->policy, o->stochastic);
    if (!o->gains.empty()) {
      require(o->policy == "scripted:load-feedback",
              "--gains applies to scripted:load-feedback only");
      c = std::make_unique<LoadFeedbackController>(
          gains_from_json(read_json_file(o->gains), o->gains));
    }
    EpisodeSettings s;
    s.max_steps = o->max_steps;
    s.stop_at_success = !o->no_stop;
    s.physics = controller_physics(*c);
    const EvaluationResult r = evaluate(env, o->n, o->runs, o->seed, *c, s, o->jobs);
    if (o->format == Format::kJson) {
      print_json(evaluation_json(r, *c, s));
    } else {
      std::cout << fmt::format(
          "{} {} N={} runs={}: SR {:.2f}% MES {} mean return {:.3f} "
          "collisions/episode {:.2f} ({:.2f} s)\n",
          c->name(), env_name(env), o->n, r.runs, 100 * r.sr,
          std::isnan(r.mes) ? std::string("–") : fmt::format("{:.2f}", r.mes), r.mean_return,
          r.collisions_per_episode, r.wall_s);
    }
    return 0;
  });
}

void add_tune_command(CLI::App& app, Action* action) {
  struct Opts {
    std::string envs = "E1,E3,E5", ns = "3,10,20", algorithm = "bobyqa", out, start;
    int runs = 20, max_evals = 60, max_steps = 400, jobs = 1;
    std::uint64_t seed = kTrainingSeedBase;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Tune scripted:load-feedback's gains with NLopt on training seeds");
  cmd->add_option("--envs", o->envs, "Training environments")->capture_default_str();
  cmd->add_option("--n", o->ns, "Training team sizes")->capture_default_str();
  cmd->add_option("--runs", o->runs, "Training episodes per (env, N)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "First training seed (>= 1000000, disjoint from evaluation)")
      ->capture_default_str();
  cmd->add_option("--max-evals", o->max_evals, "NLopt evaluation budget")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "Step limit per episode")->capture_default_str();
  cmd->add_option("--algorithm", o->algorithm, "bobyqa (NLOPT_LN_BOBYQA) or neldermead")
      ->capture_default_str();
  cmd->add_option("--start", o->start, "JSON file of starting gains (default: the built-in ones)");
  cmd->add_option("--jobs", o->jobs, "Worker threads")->capture_default_str();
  cmd->add_option("--out", o->out,
                  "Write the tuned gains (and the run's record) to this JSON file");
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    TuneSettings s;
    s.envs.clear();
    std::stringstream es(o->envs), ns(o->ns);
    for (std::string t; std::getline(es, t, ',');) s.envs.push_back(parse_env(t));
    s.team_sizes.clear();
    for (std::string t; std::getline(ns, t, ',');) {
      // std::stoi alone would read "3abc" as 3.
      std::size_t used = 0;
      try {
        s.team_sizes.push_back(std::stoi(t, &used));
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != t.size()) throw InputError("--n: '" + t + "' is not an integer");
    }
    for (Env e : s.envs) require(e != Env::kTable4, "--envs must be among E1..E5");
    s.runs = o->runs;
    s.seed = o->seed;
    s.max_evaluations = o->max_evals;
    s.algorithm = o->algorithm;
    s.jobs = o->jobs;
    s.episode.max_steps = o->max_steps;
    const LoadFeedbackGains start = o->start.empty()
                                        ? LoadFeedbackGains{}
                                        : gains_from_json(read_json_file(o->start), o->start);
    const TuneResult r =
        tune_load_feedback(start, s, [](int k, double f, const LoadFeedbackGains& g) {
          std::cerr << "tune: evaluation " << k << " score " << f << " " << gains_to_json(g).dump()
                    << std::endl;
        });
    const nlohmann::json j = {{"gains", gains_to_json(r.best)},
                              {"initial_gains", gains_to_json(r.initial)},
                              {"best_score", r.best_score},
                              {"initial_score", r.initial_score},
                              {"train_mean_sr", r.best_sr},
                              {"train_mean_mes", r.best_mes},
                              {"evaluations", r.evaluations},
                              {"nlopt_status", r.nlopt_status},
                              {"algorithm", o->algorithm},
                              {"envs", o->envs},
                              {"n", o->ns},
                              {"runs", o->runs},
                              {"seed", o->seed}};
    if (!o->out.empty()) write_file_atomically(o->out, j.dump(2) + "\n");
    if (o->format == Format::kJson) {
      print_json(j);
    } else {
      std::cout << fmt::format(
                       "tuned in {} evaluations: score {:.4f} -> {:.4f} (training SR {:.1f}%, "
                       "MES {:.1f})\n",
                       r.evaluations, r.initial_score, r.best_score, 100 * r.best_sr, r.best_mes)
                << gains_to_json(r.best).dump(2) << "\n";
    }
    return 0;
  });
}

}  // namespace

void add_policy_commands(CLI::App& app, Action* action) {
  add_act_command(app, action);
  add_eval_command(app, action);
  add_tune_command(app, action);
}

}  // namespace formbench::cli
