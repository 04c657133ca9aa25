#include "formbench/policy/episode.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "formbench/lib/error.h"
#include "formbench/lib/limits.h"
#include "formbench/policy/scripted.h"

namespace formbench::policy {

ActorController::ActorController(std::shared_ptr<const LoadedPolicy> policy, std::string name,
                                 bool stochastic)
    : policy_(std::move(policy)), name_(std::move(name)), stochastic_(stochastic) {}

std::unique_ptr<Controller> ActorController::clone() const {
  return std::make_unique<ActorController>(policy_, name_, stochastic_);
}

void ActorController::reset(const std::vector<std::uint64_t>& episode_seeds, int) {
  rngs_.clear();
  // A stream of its own per episode, so samples do not depend on which episodes share a batch.
  for (std::uint64_t s : episode_seeds) rngs_.push_back(Rng::stream(s, 0xAC7104));
}

void ActorController::act(const float* obs, const std::vector<int>& slots, int n, int,
                          float* actions) {
  const int rows = static_cast<int>(slots.size()) * n;
  if (!stochastic_) {
    policy_->actor.act(obs, rows, policy_->meta.u_range, actions);
    return;
  }
  std::vector<Rng*> rngs;
  rngs.reserve(static_cast<size_t>(rows));
  for (int s : slots)
    for (int i = 0; i < n; ++i) rngs.push_back(&rngs_[static_cast<size_t>(s)]);
  policy_->actor.sample(obs, rows, policy_->meta.u_range, rngs, actions);
}

namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

void hash_bytes(std::uint64_t& h, const void* p, size_t n) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  for (size_t k = 0; k < n; ++k) {
    h ^= b[k];
    h *= kFnvPrime;
  }
}

void hash_world(std::uint64_t& h, const World& w) {
  for (const AgentState& a : w.agents()) {
    hash_bytes(h, &a.pos.x, sizeof(double));
    hash_bytes(h, &a.pos.y, sizeof(double));
    hash_bytes(h, &a.rot, sizeof(double));
  }
}

struct Slot {
  std::unique_ptr<World> world;
  LoadResult loads;
  std::vector<double> prev_distance;
  EpisodeResult result;
  bool done = false;
};

}  // namespace

StepRewards step_rewards(const World& w, const LoadResult& loads, const RewardSettings& rw,
                         std::vector<double>& prev_distance) {
  const Scene& sc = w.scene();
  const int n = w.num_agents();
  const std::vector<Vec2> pos = w.positions();
  const std::vector<bool> colliding = w.colliding();
  StepRewards r;
  r.pos.resize(static_cast<size_t>(n));
  r.collide.assign(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    const double d_now = sc.footprint.distance(pos[k]);
    // R_pos: R_in inside, else alpha_p times the progress toward the footprint (SPEC §5).
    r.pos[k] = loads.inside[k] ? rw.r_in : rw.alpha_p * (prev_distance[k] - d_now);
    prev_distance[k] = d_now;
    if (colliding[k]) {
      r.collide[k] = rw.r_collide;
      ++r.in_contact;
    }
  }
  r.load_share = loads.s_load;
  r.success = loads.success ? rw.r_success : 0.0;
  return r;
}

std::vector<EpisodeResult> run_episodes(const std::vector<Scene>& scenes, Controller& controller,
                                        const EpisodeSettings& settings) {
  if (scenes.empty()) return {};
  const int n = scenes.front().n;
  for (const Scene& s : scenes) require(s.n == n, "run_episodes needs scenes of one team size");
  require(controller.team_size() == 0 || controller.team_size() == n,
          controller.name() + " was built for N = " + std::to_string(controller.team_size()) +
              " agents, the scene has N = " + std::to_string(n));
  require(settings.max_steps >= 1, "max_steps must be at least 1");
  const ObservationLayout& layout = controller.layout();
  const size_t dim = static_cast<size_t>(layout.dimension(n));
  const RewardSettings& rw = settings.rewards;

  std::vector<Slot> slots(scenes.size());
  std::vector<std::uint64_t> seeds;
  for (size_t e = 0; e < scenes.size(); ++e) {
    Slot& s = slots[e];
    s.world = std::make_unique<World>(scenes[e], settings.physics);
    s.loads =
        evaluate_loads(scenes[e].footprint, scenes[e].com, s.world->positions(), settings.loads);
    for (const Vec2& p : s.world->positions())
      s.prev_distance.push_back(scenes[e].footprint.distance(p));
    s.result.seed = scenes[e].seed;
    s.result.trajectory_hash = kFnvOffset;
    if (settings.record_trajectory) s.result.trajectory.push_back(s.world->positions());
    seeds.push_back(scenes[e].seed);
  }
  controller.reset(seeds, n);

  std::vector<float> obs, actions;
  std::vector<int> active;
  std::vector<Vec2> act(static_cast<size_t>(n));
  for (int step = 0; step < settings.max_steps; ++step) {
    active.clear();
    for (size_t e = 0; e < slots.size(); ++e)
      if (!slots[e].done) active.push_back(static_cast<int>(e));
    if (active.empty()) break;
    obs.assign(active.size() * static_cast<size_t>(n) * dim, 0.0f);
    actions.assign(active.size() * static_cast<size_t>(n) * 2, 0.0f);
    for (size_t a = 0; a < active.size(); ++a) {
      const Slot& s = slots[static_cast<size_t>(active[a])];
      build_observations(*s.world, s.loads, layout, obs.data() + a * static_cast<size_t>(n) * dim);
    }
    controller.act(obs.data(), active, n, step, actions.data());
    for (size_t a = 0; a < active.size(); ++a) {
      Slot& s = slots[static_cast<size_t>(active[a])];
      const Scene& sc = s.world->scene();
      for (int i = 0; i < n; ++i) {
        const size_t r = (a * static_cast<size_t>(n) + static_cast<size_t>(i)) * 2;
        act[static_cast<size_t>(i)] = {actions[r], actions[r + 1]};
      }
      s.world->step(act);
      const std::vector<Vec2> pos = s.world->positions();
      s.loads = evaluate_loads(sc.footprint, sc.com, pos, settings.loads);
      const StepRewards sr = step_rewards(*s.world, s.loads, rw, s.prev_distance);
      double reward = 0;
      const int in_contact = sr.in_contact;
      for (int i = 0; i < n; ++i) {
        const size_t k = static_cast<size_t>(i);
        reward += sr.pos[k];
        reward += sr.collide[k];
        reward += sr.load_share;
        reward += sr.success;
      }
      EpisodeResult& res = s.result;
      res.mean_return += reward / n;
      res.collision_steps += in_contact;
      res.steps = step + 1;
      hash_world(res.trajectory_hash, *s.world);
      if (settings.record_trajectory) res.trajectory.push_back(pos);
      if (s.loads.success && !res.success) {
        res.success = true;
        res.success_step = step + 1;
      }
      if ((res.success && settings.stop_at_success) || step + 1 == settings.max_steps)
        s.done = true;
    }
  }
  std::vector<EpisodeResult> out;
  for (Slot& s : slots) {
    s.result.final_positions = s.world->positions();
    for (const AgentState& a : s.world->agents()) s.result.final_headings.push_back(a.rot);
    s.result.final_loads = s.loads;
    out.push_back(std::move(s.result));
  }
  return out;
}

EpisodeResult run_episode(const Scene& scene, Controller& controller,
                          const EpisodeSettings& settings) {
  return run_episodes({scene}, controller, settings).front();
}

EvaluationResult evaluate(Env env, int n, int runs, std::uint64_t seed,
                          const Controller& controller, const EpisodeSettings& settings, int jobs) {
  // The cap matches the harness's (bench::validate): every episode's result is kept in memory,
  // and 2e9 runs ended in std::bad_alloc.
  require(runs >= 1 && runs <= 1000000, "--runs must lie in [1, 1000000]");
  require(jobs >= 1, "--jobs must be at least 1");
  require(n >= 1 && n <= kMaxRobots, "--n must lie in [1, " + std::to_string(kMaxRobots) + "]");
  require(controller.team_size() == 0 || controller.team_size() == n,
          controller.name() + " was built for N = " + std::to_string(controller.team_size()) +
              " agents, not N = " + std::to_string(n));
  require(controller.layout().dimension(n) > 0, "observation layout is empty");
  const auto t0 = std::chrono::steady_clock::now();
  const int batch = std::max(1, settings.batch_envs);
  const int chunks = (runs + batch - 1) / batch;
  EvaluationResult r;
  r.env = env;
  r.n = n;
  r.runs = runs;
  r.seed = seed;
  r.episodes.resize(static_cast<size_t>(runs));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&]() {
    std::unique_ptr<Controller> c = controller.clone();
    for (;;) {
      const int chunk = next.fetch_add(1);
      if (chunk >= chunks) return;
      try {
        std::vector<Scene> scenes;
        for (int k = chunk * batch; k < std::min(runs, (chunk + 1) * batch); ++k)
          scenes.push_back(
              generate_scene(env, n, seed + static_cast<std::uint64_t>(k), settings.scene));
        std::vector<EpisodeResult> res = run_episodes(scenes, *c, settings);
        for (size_t k = 0; k < res.size(); ++k)
          r.episodes[static_cast<size_t>(chunk * batch) + k] = std::move(res[k]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = chunks;
        return;
      }
    }
  };
  const int threads = std::min(jobs, chunks);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  int successes = 0;
  double steps = 0;
  for (const EpisodeResult& e : r.episodes) {
    if (e.success) {
      ++successes;
      steps += e.success_step;
    }
    r.mean_return += e.mean_return / runs;
    r.collisions_per_episode += e.collision_steps / runs;
  }
  r.sr = static_cast<double>(successes) / runs;
  // Undefined when no run succeeded: NaN (null in JSON, "–" in text), never 0.
  r.mes = successes > 0 ? steps / successes : std::numeric_limits<double>::quiet_NaN();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::unique_ptr<Controller> make_controller(const std::string& spec, bool stochastic) {
  const std::string prefix = "scripted:";
  if (spec.rfind(prefix, 0) == 0) {
    const std::string name = spec.substr(prefix.size());
    if (name == "load-feedback") return std::make_unique<LoadFeedbackController>();
    std::string known;
    for (const std::string& k : scripted_controller_names())
      known += (known.empty() ? "" : ", ") + k;
    throw InputError("unknown scripted controller '" + name + "' (known: " + known + ")");
  }
  auto policy = std::make_shared<const LoadedPolicy>(load_policy(spec));
  return std::make_unique<ActorController>(policy, "policy:" + spec, stochastic);
}

PhysicsSettings controller_physics(const Controller& c) {
  if (const auto* a = dynamic_cast<const ActorController*>(&c)) return a->policy().meta.physics;
  return PhysicsSettings{};
}

}  // namespace formbench::policy
