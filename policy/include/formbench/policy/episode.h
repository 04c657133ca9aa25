// Episodes and evaluations on the replica environments (SPEC §5, paper §IV-C "Post-Evaluation"):
// controllers map observations to actions; run_episode rolls one scene out; evaluate runs R
// seeded episodes of one environment in parallel, batching all episodes in flight through the
// controller, and reports SR, MES, returns, collisions and final formations.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"
#include "formbench/policy/observation.h"
#include "formbench/policy/policy_file.h"
#include "formbench/policy/world.h"

namespace formbench::policy {

// Maps a batch of observations to actions. One instance serves one thread at a time; evaluate
// clones it per worker.
class Controller {
 public:
  virtual ~Controller() = default;
  // "policy:<file>" or "scripted:<name>", for reports.
  virtual std::string name() const = 0;
  // The observation layout this controller reads.
  virtual const ObservationLayout& layout() const = 0;
  // The team size the controller was built for, or 0 when it handles any.
  virtual int team_size() const { return 0; }
  // A fresh copy (same parameters, no episode memory).
  virtual std::unique_ptr<Controller> clone() const = 0;
  // Starts one episode per seed (slot e is episode_seeds[e]) of n agents each and clears any
  // episode memory. Stochastic controllers seed their per-episode generators from these.
  virtual void reset(const std::vector<std::uint64_t>& episode_seeds, int n) = 0;
  // obs holds slots.size() * n rows of layout().dimension(n) values, slot-major then agent;
  // writes (v, omega) for each row into actions (2 values per row). step counts from 0.
  virtual void act(const float* obs, const std::vector<int>& slots, int n, int step,
                   float* actions) = 0;
};

// An imported MAPPO actor: deterministic u_range * tanh(loc) actions, or TanhNormal samples
// seeded per episode when stochastic.
class ActorController : public Controller {
 public:
  ActorController(std::shared_ptr<const LoadedPolicy> policy, std::string name, bool stochastic);
  std::string name() const override { return name_; }
  const ObservationLayout& layout() const override { return policy_->meta.layout; }
  int team_size() const override { return policy_->meta.n_agents; }
  const LoadedPolicy& policy() const { return *policy_; }
  std::unique_ptr<Controller> clone() const override;
  void reset(const std::vector<std::uint64_t>& episode_seeds, int n) override;
  void act(const float* obs, const std::vector<int>& slots, int n, int step,
           float* actions) override;

 private:
  std::shared_ptr<const LoadedPolicy> policy_;
  std::string name_;
  bool stochastic_;
  std::vector<Rng> rngs_;
};

// The paper's reward constants (Table I) and the task's load-model settings.
struct RewardSettings {
  double r_in = 0.1;        // R_in: per step inside the footprint
  double alpha_p = 0.1;     // alpha_p: shaping factor of the progress toward the footprint
  double r_collide = -0.5;  // R_collide: per step in contact with an agent or obstacle
  double r_success = 5.0;   // R_s: per step in a successful formation
};

struct EpisodeSettings {
  PhysicsSettings physics{};
  RewardSettings rewards{};
  LoadSettings loads{};
  SceneSettings scene{};
  int max_steps = 400;          // the paper's post-evaluation horizon
  bool stop_at_success = true;  // end a run at its first successful step (SR/MES protocol)
  bool record_trajectory = false;
  int batch_envs =
      25;  // episodes stepped together per worker; fixed so results never depend on --jobs
};

// The reward terms of one step (paper Eq. 20-23 with SPEC §5's sign for R_pos), shared by
// run_episodes and training: per agent R_pos (R_in inside, else alpha_p (d_prev - d_now)) and
// R_collide (r_collide when touching an agent or obstacle, else 0); team-wide R_loadShare =
// S_load and R_success (r_success while success holds). An agent's reward is
// pos[i] + collide[i] + load_share + success. prev_distance (the agents' footprint distances
// after the previous step) is updated.
struct StepRewards {
  std::vector<double> pos, collide;
  double load_share = 0, success = 0;
  int in_contact = 0;
};
StepRewards step_rewards(const World& w, const LoadResult& loads, const RewardSettings& rw,
                         std::vector<double>& prev_distance);

// One rolled-out episode. Rewards follow paper Eq. 20-23 with SPEC §5's sign for R_pos.
struct EpisodeResult {
  std::uint64_t seed = 0;      // scene seed
  bool success = false;        // success (SPEC §2) held at some step
  int success_step = -1;       // first successful step (1-based), -1 when none
  int steps = 0;               // steps simulated
  double mean_return = 0;      // sum over steps of the agents' mean reward
  double collision_steps = 0;  // sum over steps of the number of agents in contact
  std::vector<Vec2> final_positions;
  std::vector<double> final_headings;
  LoadResult final_loads;
  std::uint64_t trajectory_hash = 0;          // FNV-1a of every step's positions and headings
  std::vector<std::vector<Vec2>> trajectory;  // positions per step (when recorded), start included
};

// Rolls out several scenes together (one controller call per step for all of them).
std::vector<EpisodeResult> run_episodes(const std::vector<Scene>& scenes, Controller& controller,
                                        const EpisodeSettings& settings);
// Rolls out one scene.
EpisodeResult run_episode(const Scene& scene, Controller& controller,
                          const EpisodeSettings& settings);

struct EvaluationResult {
  Env env = Env::kE1;
  int n = 0;
  int runs = 0;
  std::uint64_t seed = 0;  // run k uses scene seed seed + k
  double sr = 0;           // share of successful runs
  double mes = 0;          // mean success step of the successful runs; NaN when none succeeded
  double mean_return = 0;  // mean over runs
  double collisions_per_episode = 0;  // mean collision_steps
  double wall_s = 0;
  std::vector<EpisodeResult> episodes;
};

// Runs `runs` episodes of env with n agents on scenes generate_scene(env, n, seed + k), on `jobs`
// threads. Episodes are grouped in fixed batches of settings.batch_envs, so every number
// (including trajectory hashes) is the same for any job count. Throws InputError when the
// controller's team size differs from n, or runs is outside [1, 1000000].
EvaluationResult evaluate(Env env, int n, int runs, std::uint64_t seed,
                          const Controller& controller, const EpisodeSettings& settings, int jobs);

// "scripted:<name>" (see scripted.h) or the path of a weights file.
std::unique_ptr<Controller> make_controller(const std::string& spec, bool stochastic = false);

// The physics a controller runs on: an imported actor's own (its weights file's "physics", the
// VMAS physics it was trained on), the defaults for scripted controllers.
PhysicsSettings controller_physics(const Controller& c);

}  // namespace formbench::policy
