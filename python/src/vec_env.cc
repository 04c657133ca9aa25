#include "vec_env.h"

#include <cmath>
#include <string>

#include "formbench/lib/error.h"
#include "formbench/lib/load_model.h"

namespace formbench::python {

struct VecEnv::Slot {
  std::unique_ptr<Scene> scene;  // the World points into it
  std::unique_ptr<policy::World> world;
  LoadResult loads;
  std::vector<double> prev_distance;
  bool frozen = false;
};

VecEnv::VecEnv(VecEnvConfig config) : config_(std::move(config)) {
  const VecEnvConfig& c = config_;
  require(c.env != Env::kTable4, "env must be one of E1..E5 (table4 scenes have no rollouts)");
  require(c.n >= 1 && c.n <= 200, "n must lie in [1, 200]");
  require(c.num_envs >= 1 && c.num_envs <= 100000, "num_envs must lie in [1, 100000]");
  require(c.settings.max_steps >= 1, "max_steps must be at least 1");
  const int dim = c.layout.dimension(c.n);
  require(dim > 0, "observation layout is empty");
  buf_ = std::make_shared<VecEnvBuffers>();
  VecEnvBuffers& b = *buf_;
  b.envs = c.num_envs;
  b.n = c.n;
  b.obs_dim = dim;
  const size_t E = static_cast<size_t>(c.num_envs), EN = E * static_cast<size_t>(c.n);
  b.obs.assign(EN * static_cast<size_t>(dim), 0.0f);
  b.rewards.assign(EN, 0.0f);
  b.terminated.assign(E, 0);
  b.truncated.assign(E, 0);
  b.success.assign(E, 0);
  b.inside.assign(EN, 0);
  b.colliding.assign(EN, 0);
  b.loads.assign(EN, 0.0);
  b.s_load.assign(E, 0.0);
  b.positions.assign(EN * 2, 0.0);
  b.velocities.assign(EN * 2, 0.0);
  b.headings.assign(EN, 0.0);
  b.steps.assign(E, 0);
  b.episode_seed.assign(E, 0);
  b.episode_return.assign(E, 0.0);
  b.success_step.assign(E, -1);
  b.final_return.assign(E, 0.0);
  b.final_steps.assign(E, 0);
  b.final_success_step.assign(E, -1);
  b.final_seed.assign(E, 0);
  b.final_positions.assign(EN * 2, 0.0);
  slots_.resize(E);
  for (auto& s : slots_) s = std::make_unique<Slot>();
  reset(c.seed);
}

VecEnv::~VecEnv() = default;

const Scene& VecEnv::scene(int e) const {
  require(e >= 0 && e < config_.num_envs, "environment index out of range");
  return *slots_[static_cast<size_t>(e)]->scene;
}

bool VecEnv::frozen(int e) const {
  require(e >= 0 && e < config_.num_envs, "environment index out of range");
  return slots_[static_cast<size_t>(e)]->frozen;
}

void VecEnv::start_episode(int e, std::uint64_t scene_seed) {
  Slot& s = *slots_[static_cast<size_t>(e)];
  const policy::EpisodeSettings& st = config_.settings;
  auto scene =
      std::make_unique<Scene>(generate_scene(config_.env, config_.n, scene_seed, st.scene));
  s.world = std::make_unique<policy::World>(*scene, st.physics);
  s.scene = std::move(scene);
  const std::vector<Vec2> pos = s.world->positions();
  s.loads = evaluate_loads(s.scene->footprint, s.scene->com, pos, st.loads);
  s.prev_distance.clear();
  for (const Vec2& p : pos) s.prev_distance.push_back(s.scene->footprint.distance(p));
  s.frozen = false;
  VecEnvBuffers& b = *buf_;
  const size_t ue = static_cast<size_t>(e);
  b.steps[ue] = 0;
  b.episode_seed[ue] = scene_seed;
  b.episode_return[ue] = 0;
  b.success_step[ue] = -1;
  const std::vector<bool> colliding = s.world->colliding();
  for (int i = 0; i < config_.n; ++i)
    b.colliding[ue * static_cast<size_t>(config_.n) + static_cast<size_t>(i)] =
        colliding[static_cast<size_t>(i)];
  write_state(e);
}

// Loads, kinematics and the observation of environment e's current state.
void VecEnv::write_state(int e) {
  const Slot& s = *slots_[static_cast<size_t>(e)];
  VecEnvBuffers& b = *buf_;
  const size_t n = static_cast<size_t>(config_.n), base = static_cast<size_t>(e) * n;
  for (size_t i = 0; i < n; ++i) {
    const policy::AgentState& a = s.world->agents()[i];
    b.loads[base + i] = s.loads.loads[i];
    b.inside[base + i] = s.loads.inside[i];
    b.positions[2 * (base + i)] = a.pos.x;
    b.positions[2 * (base + i) + 1] = a.pos.y;
    b.velocities[2 * (base + i)] = a.vel.x;
    b.velocities[2 * (base + i) + 1] = a.vel.y;
    b.headings[base + i] = a.rot;
  }
  b.s_load[static_cast<size_t>(e)] = s.loads.s_load;
  b.success[static_cast<size_t>(e)] = s.loads.success;
  policy::build_observations(*s.world, s.loads, config_.layout,
                             b.obs.data() + base * static_cast<size_t>(b.obs_dim));
}

void VecEnv::reset(std::uint64_t seed) {
  VecEnvBuffers& b = *buf_;
  for (int e = 0; e < config_.num_envs; ++e) {
    start_episode(e, seed + static_cast<std::uint64_t>(e));
    const size_t ue = static_cast<size_t>(e);
    b.terminated[ue] = b.truncated[ue] = 0;
    for (int i = 0; i < config_.n; ++i)
      b.rewards[ue * static_cast<size_t>(config_.n) + static_cast<size_t>(i)] = 0.0f;
  }
  next_seed_ = seed + static_cast<std::uint64_t>(config_.num_envs);
}

void VecEnv::step(const float* actions) {
  const int n = config_.n;
  const size_t un = static_cast<size_t>(n);
  const size_t total = static_cast<size_t>(config_.num_envs) * un * 2;
  for (size_t k = 0; k < total; ++k)
    if (!std::isfinite(actions[k]))
      throw InputError("actions[" + std::to_string(k / (2 * un)) + ", " +
                       std::to_string((k / 2) % un) + "] is not finite");
  const policy::EpisodeSettings& st = config_.settings;
  const policy::RewardSettings& rw = st.rewards;
  VecEnvBuffers& b = *buf_;
  std::vector<Vec2> act(un);
  for (int e = 0; e < config_.num_envs; ++e) {
    Slot& s = *slots_[static_cast<size_t>(e)];
    const size_t ue = static_cast<size_t>(e), base = ue * un;
    if (s.frozen) {
      for (size_t i = 0; i < un; ++i) b.rewards[base + i] = 0.0f;
      continue;
    }
    for (size_t i = 0; i < un; ++i) act[i] = {actions[2 * (base + i)], actions[2 * (base + i) + 1]};
    s.world->step(act);
    const Scene& sc = *s.scene;
    const std::vector<Vec2> pos = s.world->positions();
    s.loads = evaluate_loads(sc.footprint, sc.com, pos, st.loads);
    const std::vector<bool> colliding = s.world->colliding();
    // The same terms in the same order as policy::run_episodes, so returns agree bit for bit.
    double reward = 0;
    for (size_t i = 0; i < un; ++i) {
      const double d_now = sc.footprint.distance(pos[i]);
      const double r_pos = s.loads.inside[i] ? rw.r_in : rw.alpha_p * (s.prev_distance[i] - d_now);
      s.prev_distance[i] = d_now;
      double r_i = r_pos;
      reward += r_pos;
      if (colliding[i]) {
        reward += rw.r_collide;
        r_i += rw.r_collide;
      }
      reward += s.loads.s_load;
      r_i += s.loads.s_load;
      if (s.loads.success) {
        reward += rw.r_success;
        r_i += rw.r_success;
      }
      b.rewards[base + i] = static_cast<float>(r_i);
      b.colliding[base + i] = colliding[i];
    }
    b.episode_return[ue] += reward / n;
    const int step = ++b.steps[ue];
    if (s.loads.success && b.success_step[ue] < 0) b.success_step[ue] = step;
    const bool terminated = s.loads.success && st.stop_at_success;
    const bool truncated = !terminated && step >= st.max_steps;
    b.terminated[ue] = terminated;
    b.truncated[ue] = truncated;
    write_state(e);
    if (terminated || truncated) {
      b.final_return[ue] = b.episode_return[ue];
      b.final_steps[ue] = step;
      b.final_success_step[ue] = b.success_step[ue];
      b.final_seed[ue] = b.episode_seed[ue];
      for (size_t k = 0; k < 2 * un; ++k)
        b.final_positions[2 * base + k] = b.positions[2 * base + k];
      if (config_.auto_reset) {
        const std::uint8_t stepped_success = b.success[ue];
        start_episode(e, next_seed_++);
        b.success[ue] = stepped_success;  // success describes the step taken, not the new start
      } else {
        s.frozen = true;
      }
    }
  }
}

}  // namespace formbench::python
