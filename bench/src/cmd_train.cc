// `formbench train` (SPEC §8, issue 10): MAPPO with the paper's recipe on the replica; writes the
// runner's weights file, a checkpoint after every update, curve.csv and curve.svg.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/core.h>

#include "cli_common.h"
#include "formbench/lib/error.h"
#include "formbench/policy/train.h"

namespace formbench::cli {

void add_train_commands(CLI::App& app, Action* action) {
  using namespace formbench::policy;
  struct Opts {
    TrainSettings s;
    int episode_steps = 0, hidden = 0;  // 0: the paper's value for N
    std::string out;
    bool resume = false, benchmark = false, quiet = false;
    int stop_after = 0;
    double time_limit = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train a MAPPO policy with the paper's recipe (writes DIR/actor.safetensors)");
  cmd->add_option("--n", o->s.n, "Number of robots N")->required();
  cmd->add_option("--updates", o->s.updates, "Policy updates")->capture_default_str();
  cmd->add_option("--envs", o->s.envs, "Parallel environments per update")->capture_default_str();
  cmd->add_option("--episode-steps", o->episode_steps,
                  "Steps per episode (default 200, 300 for N >= 15)");
  cmd->add_option("--hidden", o->hidden,
                  "Hidden width of actor and critic (default 512, 1024 for N >= 15)");
  cmd->add_option("--seed", o->s.seed, "Training seed")->capture_default_str();
  cmd->add_option("--jobs", o->s.jobs, "Worker threads (results do not depend on it)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory (default mappo_nN)");
  cmd->add_flag("--resume", o->resume, "Continue from DIR/checkpoint.safetensors");
  cmd->add_option("--epochs", o->s.epochs, "PPO epochs K per batch")->capture_default_str();
  cmd->add_option("--minibatch", o->s.minibatch, "Minibatch size M (environment steps)")
      ->capture_default_str();
  cmd->add_option("--lr", o->s.adam.lr, "Adam learning rate")->capture_default_str();
  cmd->add_option("--max-obstacles", o->s.max_obstacles, "Up to this many obstacles (n_O)")
      ->capture_default_str();
  cmd->add_flag("--bootstrap-horizon", o->s.bootstrap_horizon,
                "Bootstrap GAE from the critic at the episode horizon (default: terminal, as "
                "TorchRL's VmasEnv reports it)");
  cmd->add_option("--stop-after", o->stop_after,
                  "Stop after this many updates of this invocation (resume later)");
  cmd->add_option("--time-limit", o->time_limit,
                  "Start no update that would end after this many seconds (0: no limit)");
  cmd->add_flag(
      "--benchmark", o->benchmark,
      "Time a second update (after a warm-up one) and the GEMM peak; print JSON (no files "
      "written)");
  cmd->add_flag("--quiet", o->quiet, "No progress lines");
  on_run(cmd, action, [o]() {
    require(std::isfinite(o->time_limit) && o->time_limit >= 0, "--time-limit must be >= 0");
    require(o->episode_steps >= 0 && o->hidden >= 0 && o->stop_after >= 0,
            "--episode-steps, --hidden and --stop-after must be positive");
    TrainSettings s = o->s;
    s.episode_steps = o->episode_steps > 0 ? o->episode_steps : (s.n >= 15 ? 300 : 200);
    s.hidden = o->hidden > 0 ? o->hidden : (s.n >= 15 ? 1024 : 512);
    s.validate();
    if (o->benchmark) {
      print_json(benchmark_training(s));
      return 0;
    }
    const std::string dir = o->out.empty() ? fmt::format("mappo_n{}", s.n) : o->out;
    if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST)
      throw InputError(dir + ": cannot create the output directory");
    struct stat st {};
    require(::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode), dir + ": is not a directory");
    const auto progress = [&](const UpdateStats& u) {
      if (o->quiet) return;
      std::cerr << fmt::format(
                       "train N={} update {}/{}  env steps {}  mean episode reward {:.3f}  SR "
                       "{:.1f}%  entropy {:.3f}  critic {:.4f}  clip {:.3f}  |g| {:.3f}  rollout "
                       "{:.1f} s  update {:.1f} s",
                       s.n, u.update, s.updates, u.env_steps, u.mean_episode_reward,
                       100 * u.success_rate, u.entropy, u.loss_critic, u.clip_fraction, u.grad_norm,
                       u.rollout_s, u.update_s)
                << std::endl;
    };
    const TrainResult r = train(s, dir, o->resume, progress, o->stop_after, o->time_limit);
    if (!o->quiet)
      std::cerr << fmt::format("train: {} updates in {} ({} resumed); wrote {}/actor.safetensors",
                               r.curve.size(), dir, r.resumed_from, dir)
                << std::endl;
    return 0;
  });
}

}  // namespace formbench::cli
