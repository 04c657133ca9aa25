// `formbench train`: MAPPO with the paper's recipe (§III-D, §IV-B, hyperparameter table; SPEC §8)
// on the replica environments, without Python. The actor is the runner's TanhNormal MLP, so the
// weights file it writes is what `eval` runs. Every choice where the paper is silent follows
// BenchMARL's MAPPO and TorchRL's ClipPPOLoss defaults (policy/README.md, "Training").
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/policy/episode.h"
#include "formbench/policy/ppo.h"

namespace formbench::policy {

struct TrainSettings {
  int n = 3;                // team size N
  int updates = 125;        // policy updates
  int envs = 150;           // parallel environments per update
  int episode_steps = 200;  // steps per episode (= per update and environment); 300 for N >= 15
  int hidden = 512;         // width of every hidden layer of actor and critic (1024 for N >= 15)
  int actor_layers = 3;     // L_pi
  int critic_layers = 2;    // L_V
  std::uint64_t seed = 0;
  int jobs = 1;  // threads; results do not depend on it
  double gamma = 0.98, lambda = 0.935;
  PpoCoefficients loss{};
  int epochs = 8;        // K
  int minibatch = 1000;  // M, environment steps per minibatch
  AdamSettings adam{};   // eta 9e-5
  double max_grad_norm = 1.0;
  // TorchRL's VmasEnv reports the horizon as done and terminated, so BenchMARL's GAE does not
  // bootstrap there; true bootstraps from the critic's value of the last observation instead.
  bool bootstrap_horizon = false;
  int max_obstacles = 10;            // "up to n_O obstacles as in E3": uniform in [0, n_O]
  double cavity_probability = 0.35;  // P_cav
  EpisodeSettings episode{};         // physics, rewards, load model, scene generator settings
  int rollout_chunk = 25;  // environments stepped together per worker (fixed: results never
                           // depend on jobs)
  int grad_chunks = 2;     // fixed sub-batches of a minibatch whose gradients are summed in order

  // The settings that determine the weights (everything but updates and jobs), for metadata and
  // for --resume's consistency check.
  nlohmann::json to_json() const;
  // Throws InputError on out-of-range values.
  void validate() const;
};

// One line of the learning curve.
struct UpdateStats {
  int update = 0;                  // 1-based
  std::int64_t env_steps = 0;      // environment steps so far
  double mean_episode_reward = 0;  // mean over the update's episodes of the sum over steps of
                                   // the agents' mean reward (eval's mean_return)
  double success_rate = 0;         // share of episodes with a successful step
  double loss_objective = 0, loss_critic = 0, loss_entropy = 0, entropy = 0, clip_fraction = 0;
  double grad_norm = 0;  // mean pre-clipping gradient norm over the minibatches
  double rollout_s = 0, update_s = 0;
};

struct TrainResult {
  std::vector<UpdateStats> curve;
  std::vector<float> params;  // actor then critic, flat (ppo.h layout)
  int resumed_from = 0;       // updates found in the checkpoint
};

// The training scene of environment e in update u: k ~ U{0..max_obstacles} obstacles as in E3,
// the CoM shifted as in E4, cavities (E5's generator) with probability cavity_probability.
Scene training_scene(const TrainSettings& s, int update, int env);

// Trains, writing after every update DIR/checkpoint.safetensors (atomically),
// DIR/actor.safetensors, DIR/curve.csv and DIR/curve.svg when out_dir is not empty. With resume,
// continues from the checkpoint in out_dir (whose settings must equal s's, but for updates and
// jobs) bit-identically. stop_after (> 0) ends the run after that many updates of this call (for
// tests of --resume); time_limit_s (> 0) starts no update that would, at the last update's
// duration, end after that many seconds from the call (a wall-clock budget; the weights stay those
// of whole updates).
TrainResult train(const TrainSettings& s, const std::string& out_dir, bool resume,
                  const std::function<void(const UpdateStats&)>& progress = nullptr,
                  int stop_after = 0, double time_limit_s = 0);

// The actor's and critic's shapes for settings s.
MlpShape actor_shape(const TrainSettings& s);
MlpShape critic_shape(const TrainSettings& s);

// One update with timings: rollout environment steps/s, the update phase's achieved GFLOP/s and
// its share of the measured GEMM peak (a 1024^3 float GEMM measured in the same run).
nlohmann::json benchmark_training(const TrainSettings& s);

}  // namespace formbench::policy
