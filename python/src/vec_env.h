// The replica environments (SPEC §5) as one batched environment for training loops: num_envs
// worlds of n agents stepped together, every per-step quantity written into flat buffers laid
// out [envs, agents, ...] so that the Python binding hands them to NumPy without copying.
//
// One step does exactly what policy::run_episodes does for an episode in flight (the C++ loop
// of `formbench eval`): World::step, evaluate_loads of the new positions, contacts, the paper's
// rewards (SPEC §5, R_pos with SPEC's sign) and the observations of the new state. With
// auto_reset off, a finished environment is frozen until reset(), so a VecEnv driven by the
// same controller reproduces run_episodes bit for bit (python/tests/test_vec_env.py checks it).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "formbench/lib/scene.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/observation.h"
#include "formbench/policy/world.h"

namespace formbench::python {

struct VecEnvConfig {
  Env env = Env::kE1;
  int n = 5;
  int num_envs = 1;
  std::uint64_t seed = 0;              // environment e's first episode uses scene seed seed + e
  policy::EpisodeSettings settings{};  // physics, rewards, loads, scene, max_steps, stop_at_success
  policy::ObservationLayout layout = policy::ObservationLayout::paper();
  // Restart a finished environment at once with the next unused scene seed (seed + num_envs,
  // seed + num_envs + 1, ... in the order environments finish, lowest index first within a
  // step). Off: a finished environment is not stepped again until reset().
  bool auto_reset = true;
};

// Every buffer the environment writes, owned through a shared_ptr so that NumPy views can keep
// them alive after the VecEnv is gone. Sizes never change after construction.
struct VecEnvBuffers {
  int envs = 0, n = 0, obs_dim = 0;
  std::vector<float> obs;                   // [envs, n, obs_dim]
  std::vector<float> rewards;               // [envs, n] per-agent reward of the last step
  std::vector<std::uint8_t> terminated;     // [envs] success ended the episode (stop_at_success)
  std::vector<std::uint8_t> truncated;      // [envs] max_steps reached without termination
  std::vector<std::uint8_t> success;        // [envs] success (SPEC §2) holds after the last step
  std::vector<std::uint8_t> inside;         // [envs, n]
  std::vector<std::uint8_t> colliding;      // [envs, n]
  std::vector<double> loads;                // [envs, n] normalised loads (0 outside)
  std::vector<double> s_load;               // [envs]
  std::vector<double> positions;            // [envs, n, 2]
  std::vector<double> velocities;           // [envs, n, 2]
  std::vector<double> headings;             // [envs, n]
  std::vector<std::int32_t> steps;          // [envs] steps of the current episode
  std::vector<std::uint64_t> episode_seed;  // [envs] scene seed of the current episode
  std::vector<double> episode_return;       // [envs] sum over steps of the agents' mean reward
  std::vector<std::int32_t> success_step;   // [envs] first successful step, -1 when none
  // The last finished episode of each environment (kept across an auto-reset).
  std::vector<double> final_return;              // [envs]
  std::vector<std::int32_t> final_steps;         // [envs], 0 before any episode finished
  std::vector<std::int32_t> final_success_step;  // [envs]
  std::vector<std::uint64_t> final_seed;         // [envs]
  std::vector<double> final_positions;           // [envs, n, 2]
};

class VecEnv {
 public:
  // Generates the first scenes (throws InputError on bad settings: n outside [1, 200],
  // num_envs outside [1, 100000], env table4, an empty layout, max_steps < 1).
  explicit VecEnv(VecEnvConfig config);
  ~VecEnv();

  // Restarts every environment: environment e gets scene seed seed + e, and the auto-reset
  // counter restarts at seed + num_envs.
  void reset(std::uint64_t seed);
  void reset() { reset(config_.seed); }
  // One step of every environment still running; actions are [envs, n, 2] (v, omega), clamped
  // to u_range by the physics. Throws InputError on a non-finite action.
  void step(const float* actions);

  const VecEnvConfig& config() const { return config_; }
  const std::shared_ptr<VecEnvBuffers>& buffers() const { return buf_; }
  const Scene& scene(int e) const;
  // True when environment e finished and waits for reset() (auto_reset off).
  bool frozen(int e) const;

 private:
  struct Slot;
  void start_episode(int e, std::uint64_t scene_seed);
  void write_state(int e);
  VecEnvConfig config_;
  std::shared_ptr<VecEnvBuffers> buf_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::uint64_t next_seed_ = 0;
};

}  // namespace formbench::python
