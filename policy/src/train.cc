// MAPPO training (see train.h): rollouts on the replica with the runner's actor, GAE, K epochs of
// clipped-PPO minibatches with Adam, checkpoints and the learning curve.
#include "formbench/policy/train.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/core.h>

#include "formbench/lib/error.h"
#include "formbench/policy/policy_file.h"
#include "formbench/policy/safetensors.h"

namespace formbench::policy {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Runs f(0..count-1) on `jobs` threads; every index writes only its own outputs, so the result
// does not depend on the thread count. The first exception is rethrown.
void parallel_for(int count, int jobs, const std::function<void(int)>& f) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex m;
  const auto worker = [&]() {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= count) return;
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = count;
        return;
      }
    }
  };
  const int threads = std::max(1, std::min(jobs, count));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// Independent generator streams of a run: (seed, purpose, a, b).
Rng stream(std::uint64_t seed, std::uint64_t purpose, std::uint64_t a, std::uint64_t b = 0) {
  Rng r = Rng::stream(seed, purpose);
  Rng r2 = Rng::stream(r.bits() ^ (a * 0x9E3779B97F4A7C15ULL), b);
  return r2;
}
constexpr std::uint64_t kSceneStream = 1, kActionStream = 2, kShuffleStream = 3, kEntropyStream = 4,
                        kInitStream = 5;

void write_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    require(static_cast<bool>(f), path + ": cannot be written");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    require(static_cast<bool>(f), path + ": write failed");
  }
  require(std::rename(tmp.c_str(), path.c_str()) == 0, path + ": cannot be replaced");
}

nlohmann::json stats_json(const UpdateStats& u) {
  return {{"update", u.update},
          {"env_steps", u.env_steps},
          {"mean_episode_reward", u.mean_episode_reward},
          {"success_rate", u.success_rate},
          {"loss_objective", u.loss_objective},
          {"loss_critic", u.loss_critic},
          {"loss_entropy", u.loss_entropy},
          {"entropy", u.entropy},
          {"clip_fraction", u.clip_fraction},
          {"grad_norm", u.grad_norm},
          {"rollout_s", u.rollout_s},
          {"update_s", u.update_s}};
}

UpdateStats stats_from_json(const nlohmann::json& j) {
  UpdateStats u;
  u.update = j.at("update").get<int>();
  u.env_steps = j.at("env_steps").get<std::int64_t>();
  u.mean_episode_reward = j.at("mean_episode_reward").get<double>();
  u.success_rate = j.at("success_rate").get<double>();
  u.loss_objective = j.at("loss_objective").get<double>();
  u.loss_critic = j.at("loss_critic").get<double>();
  u.loss_entropy = j.at("loss_entropy").get<double>();
  u.entropy = j.at("entropy").get<double>();
  u.clip_fraction = j.at("clip_fraction").get<double>();
  u.grad_norm = j.at("grad_norm").get<double>();
  u.rollout_s = j.at("rollout_s").get<double>();
  u.update_s = j.at("update_s").get<double>();
  return u;
}

std::string curve_csv(const std::vector<UpdateStats>& curve) {
  std::string s =
      "update,env_steps,mean_episode_reward,success_rate,loss_objective,loss_critic,"
      "loss_entropy,entropy,clip_fraction,grad_norm,rollout_s,update_s\n";
  for (const UpdateStats& u : curve)
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{:.3f},{:.3f}\n", u.update, u.env_steps,
                     u.mean_episode_reward, u.success_rate, u.loss_objective, u.loss_critic,
                     u.loss_entropy, u.entropy, u.clip_fraction, u.grad_norm, u.rollout_s,
                     u.update_s);
  return s;
}

// The learning curve (the paper's Fig. 6): mean episode reward per update.
std::string curve_svg(const std::vector<UpdateStats>& curve, const std::string& title) {
  const double W = 640, H = 400, l = 70, r = 20, t = 40, b = 50;
  double lo = 0, hi = 1;
  if (!curve.empty()) {
    lo = hi = curve.front().mean_episode_reward;
    for (const UpdateStats& u : curve) {
      lo = std::min(lo, u.mean_episode_reward);
      hi = std::max(hi, u.mean_episode_reward);
    }
  }
  if (hi - lo < 1e-9) {
    lo -= 1;
    hi += 1;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const int last = curve.empty() ? 1 : std::max(1, curve.back().update);
  const auto X = [&](double u) { return l + (W - l - r) * (u - 0) / last; };
  const auto Y = [&](double v) { return t + (H - t - b) * (1 - (v - lo) / (hi - lo)); };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"{}\" y=\"22\" text-anchor=\"middle\" "
      "font-size=\"14\">{}</text>\n",
      W, H, W, H, W / 2, title);
  s += fmt::format(
      "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"black\"/>\n<line x1=\"{0}\" "
      "y1=\"{2}\" x2=\"{3}\" y2=\"{2}\" stroke=\"black\"/>\n",
      l, t, H - b, W - r);
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4;
    s += fmt::format(
        "<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n<text x=\"{}\" "
        "y=\"{:.1f}\" text-anchor=\"end\">{:.1f}</text>\n",
        l, Y(v), W - r, Y(v), l - 6, Y(v) + 4, v);
    const double u = last * k / 4.0;
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.0f}</text>\n", X(u),
                     H - b + 18, u);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">policy update</text>\n",
                   (l + W - r) / 2, H - 10);
  s += fmt::format(
      "<text x=\"16\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {})\">mean "
      "episode reward</text>\n",
      (t + H - b) / 2, (t + H - b) / 2);
  s += "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
  for (const UpdateStats& u : curve)
    s += fmt::format("{:.1f},{:.1f} ", X(u.update), Y(u.mean_episode_reward));
  s += "\"/>\n</svg>\n";
  return s;
}

// The rollout buffer of one update, stepped in time: index (t * envs + e) * n + i.
struct Batch {
  int steps = 0, envs = 0, n = 0, obs_dim = 0, act_dim = 2;
  std::vector<float> obs, pre_tanh, log_prob, reward, value, advantage, value_target;
  std::vector<float> final_obs;  // [envs * n, obs_dim]: after the last step
  std::vector<double> episode_return;
  std::vector<char> episode_success;
};

class Trainer {
 public:
  Trainer(const TrainSettings& s) : s_(s), actor_(actor_shape(s)), critic_(critic_shape(s)) {
    layout_ = ObservationLayout::paper();
    obs_dim_ = layout_.dimension(s.n);
    params_.resize(static_cast<size_t>(actor_.param_count() + critic_.param_count()));
    Rng init = stream(s.seed, kInitStream, 0);
    init_mlp(actor_, init, params_.data());
    init_mlp(critic_, init, params_.data() + actor_.param_count());
  }

  std::vector<float>& params() { return params_; }
  AdamState& adam() { return adam_; }

  MlpActor runner_actor() const {
    std::vector<LinearLayer> layers;
    for (int k = 0; k < actor_.layers(); ++k) {
      LinearLayer l;
      l.in = actor_.sizes[static_cast<size_t>(k)];
      l.out = actor_.sizes[static_cast<size_t>(k) + 1];
      const float* w = params_.data() + actor_.weight_offset(k);
      l.weight.assign(w, w + static_cast<std::int64_t>(l.in) * l.out);
      l.bias.assign(w + static_cast<std::int64_t>(l.in) * l.out,
                    w + static_cast<std::int64_t>(l.in) * l.out + l.out);
      layers.push_back(std::move(l));
    }
    return MlpActor(std::move(layers), Activation::kReLU);
  }

  PolicyMetadata metadata() const {
    PolicyMetadata m;
    m.n_agents = s_.n;
    m.activation = Activation::kReLU;
    m.u_range = s_.loss.u_range;
    for (int k = 0; k + 1 < actor_.layers(); ++k) m.hidden_sizes.push_back(s_.hidden);
    m.layout = layout_;
    m.physics = s_.episode.physics;
    return m;
  }

  // Collects envs episodes of episode_steps steps with stochastic actions.
  void rollout(int update, Batch& b) const {
    const int T = s_.episode_steps, E = s_.envs, n = s_.n, D = obs_dim_, A = 2;
    b.steps = T;
    b.envs = E;
    b.n = n;
    b.obs_dim = D;
    const size_t rows = static_cast<size_t>(T) * E * n;
    b.obs.assign(rows * D, 0.0f);
    b.pre_tanh.assign(rows * A, 0.0f);
    b.log_prob.assign(rows, 0.0f);
    b.reward.assign(rows, 0.0f);
    b.final_obs.assign(static_cast<size_t>(E) * n * D, 0.0f);
    b.episode_return.assign(static_cast<size_t>(E), 0.0);
    b.episode_success.assign(static_cast<size_t>(E), 0);
    const MlpActor actor = runner_actor();
    const int chunk = std::max(1, s_.rollout_chunk);
    const int chunks = (E + chunk - 1) / chunk;
    const double u_range = s_.loss.u_range;
    parallel_for(chunks, s_.jobs, [&](int c) {
      const int e0 = c * chunk, e1 = std::min(E, e0 + chunk), ne = e1 - e0;
      std::vector<Scene> scenes;
      std::vector<std::unique_ptr<World>> worlds;
      std::vector<LoadResult> loads;
      std::vector<std::vector<double>> prev;
      std::vector<Rng> rngs;
      for (int e = e0; e < e1; ++e) scenes.push_back(training_scene(s_, update, e));
      for (int k = 0; k < ne; ++k) {
        const Scene& sc = scenes[static_cast<size_t>(k)];
        worlds.push_back(std::make_unique<World>(sc, s_.episode.physics));
        loads.push_back(
            evaluate_loads(sc.footprint, sc.com, worlds.back()->positions(), s_.episode.loads));
        std::vector<double> d;
        for (const Vec2& p : worlds.back()->positions()) d.push_back(sc.footprint.distance(p));
        prev.push_back(std::move(d));
        rngs.push_back(stream(s_.seed, kActionStream, static_cast<std::uint64_t>(update),
                              static_cast<std::uint64_t>(e0 + k)));
      }
      std::vector<float> raw(static_cast<size_t>(ne) * n * 2 * A);
      std::vector<Vec2> act(static_cast<size_t>(n));
      for (int t = 0; t < T; ++t) {
        const size_t base = (static_cast<size_t>(t) * E + e0) * n;  // first row of the chunk
        for (int k = 0; k < ne; ++k)
          build_observations(*worlds[static_cast<size_t>(k)], loads[static_cast<size_t>(k)],
                             layout_, b.obs.data() + (base + static_cast<size_t>(k) * n) * D);
        actor.forward(b.obs.data() + base * D, ne * n, raw.data());
        for (int k = 0; k < ne; ++k) {
          World& w = *worlds[static_cast<size_t>(k)];
          for (int i = 0; i < n; ++i) {
            const size_t row = base + static_cast<size_t>(k) * n + i;
            const float* o = raw.data() + (static_cast<size_t>(k) * n + i) * 2 * A;
            float* x = b.pre_tanh.data() + row * A;
            float a2[2];
            for (int d = 0; d < A; ++d) {
              // The runner's TanhNormal sample (MlpActor::sample): u tanh(loc + scale z).
              const double loc = o[d], scale = tanh_normal_scale(o[A + d]);
              const double xd = loc + scale * rngs[static_cast<size_t>(k)].normal();
              x[d] = static_cast<float>(xd);
              a2[d] = static_cast<float>(u_range * std::tanh(xd));
            }
            b.log_prob[row] = static_cast<float>(tanh_normal_log_prob(o, A, x, u_range));
            act[static_cast<size_t>(i)] = {a2[0], a2[1]};
          }
          w.step(act);
          const Scene& sc = scenes[static_cast<size_t>(k)];
          loads[static_cast<size_t>(k)] =
              evaluate_loads(sc.footprint, sc.com, w.positions(), s_.episode.loads);
          const StepRewards r = step_rewards(w, loads[static_cast<size_t>(k)], s_.episode.rewards,
                                             prev[static_cast<size_t>(k)]);
          double team = 0;
          for (int i = 0; i < n; ++i) {
            const double ri = r.pos[static_cast<size_t>(i)] + r.collide[static_cast<size_t>(i)] +
                              r.load_share + r.success;
            b.reward[base + static_cast<size_t>(k) * n + i] = static_cast<float>(ri);
            team += ri;
          }
          b.episode_return[static_cast<size_t>(e0 + k)] += team / n;
          if (loads[static_cast<size_t>(k)].success)
            b.episode_success[static_cast<size_t>(e0 + k)] = 1;
        }
      }
      for (int k = 0; k < ne; ++k)
        build_observations(*worlds[static_cast<size_t>(k)], loads[static_cast<size_t>(k)], layout_,
                           b.final_obs.data() + (static_cast<size_t>(e0 + k) * n) * D);
    });
  }

  // Critic values of every env step (and of the final observations), in fixed chunks.
  void values(Batch& b) const {
    const int n = b.n, D = b.obs_dim;
    const int env_steps = b.steps * b.envs;
    b.value.assign(static_cast<size_t>(env_steps) * n, 0.0f);
    const float* cp = params_.data() + actor_.param_count();
    const int chunk = 1000;
    const int chunks = (env_steps + chunk - 1) / chunk;
    parallel_for(chunks, s_.jobs, [&](int c) {
      const int r0 = c * chunk, r1 = std::min(env_steps, r0 + chunk);
      mlp_forward(critic_, cp, b.obs.data() + static_cast<size_t>(r0) * n * D, r1 - r0,
                  b.value.data() + static_cast<size_t>(r0) * n);
    });
    next_value_.assign(static_cast<size_t>(b.envs) * n, 0.0f);
    if (s_.bootstrap_horizon)
      mlp_forward(critic_, cp, b.final_obs.data(), b.envs, next_value_.data());
    b.advantage.assign(b.value.size(), 0.0f);
    b.value_target.assign(b.value.size(), 0.0f);
    gae(b.steps, b.envs * n, b.reward.data(), b.value.data(), next_value_.data(),
        !s_.bootstrap_horizon, s_.gamma, s_.lambda, b.advantage.data(), b.value_target.data());
  }

  // K epochs of minibatches over the batch. Returns the mean loss terms and gradient norm.
  PpoLossTerms optimise(int update, const Batch& b, double* mean_grad_norm) {
    const int n = b.n, D = b.obs_dim, A = b.act_dim;
    const int env_steps = b.steps * b.envs;
    const int M = std::min(s_.minibatch, env_steps);
    const std::int64_t pa = actor_.param_count(), pc = critic_.param_count();
    const int G = std::max(1, s_.grad_chunks);
    std::vector<std::vector<float>> grads(static_cast<size_t>(G),
                                          std::vector<float>(static_cast<size_t>(pa + pc)));
    std::vector<PpoLossTerms> chunk_terms(static_cast<size_t>(G));
    if (workspaces_.size() != static_cast<size_t>(G)) workspaces_.resize(static_cast<size_t>(G));
    std::vector<float> mobs, mpre, mlp, madv_raw, madv, mvt, mnoise;
    std::vector<int> perm(static_cast<size_t>(env_steps));
    PpoLossTerms sum;
    double norm_sum = 0;
    int minibatches = 0;
    for (int epoch = 0; epoch < s_.epochs; ++epoch) {
      for (int i = 0; i < env_steps; ++i) perm[static_cast<size_t>(i)] = i;
      Rng shuffle = stream(s_.seed, kShuffleStream, static_cast<std::uint64_t>(update),
                           static_cast<std::uint64_t>(epoch));
      for (int i = env_steps - 1; i > 0; --i)
        std::swap(perm[static_cast<size_t>(i)],
                  perm[static_cast<size_t>(shuffle.uniform_int(0, i))]);
      Rng noise = stream(s_.seed, kEntropyStream, static_cast<std::uint64_t>(update),
                         static_cast<std::uint64_t>(epoch));
      for (int start = 0; start < env_steps; start += M) {
        const int m = std::min(M, env_steps - start);
        mobs.resize(static_cast<size_t>(m) * n * D);
        mpre.resize(static_cast<size_t>(m) * n * A);
        mlp.resize(static_cast<size_t>(m) * n);
        madv_raw.resize(static_cast<size_t>(m) * n);
        madv.resize(static_cast<size_t>(m) * n);
        mvt.resize(static_cast<size_t>(m) * n);
        mnoise.resize(static_cast<size_t>(m) * n * A);
        for (int j = 0; j < m; ++j) {
          const size_t src = static_cast<size_t>(perm[static_cast<size_t>(start + j)]) * n;
          const size_t dst = static_cast<size_t>(j) * n;
          std::copy_n(b.obs.data() + src * D, n * D, mobs.data() + dst * D);
          std::copy_n(b.pre_tanh.data() + src * A, n * A, mpre.data() + dst * A);
          std::copy_n(b.log_prob.data() + src, n, mlp.data() + dst);
          std::copy_n(b.advantage.data() + src, n, madv_raw.data() + dst);
          std::copy_n(b.value_target.data() + src, n, mvt.data() + dst);
        }
        for (float& z : mnoise) z = static_cast<float>(noise.normal());
        normalize_advantages(m, n, madv_raw.data(), madv.data());
        const int per = (m + G - 1) / G;
        parallel_for(G, s_.jobs, [&](int g) {
          std::vector<float>& gr = grads[static_cast<size_t>(g)];
          std::fill(gr.begin(), gr.end(), 0.0f);
          chunk_terms[static_cast<size_t>(g)] = PpoLossTerms{};
          const int j0 = g * per, j1 = std::min(m, j0 + per);
          if (j1 <= j0) return;
          PpoChunk<float> ch;
          ch.env_steps = j1 - j0;
          ch.n = n;
          const size_t r0 = static_cast<size_t>(j0) * n;
          ch.obs = mobs.data() + r0 * D;
          ch.pre_tanh = mpre.data() + r0 * A;
          ch.log_prob_old = mlp.data() + r0;
          ch.advantage = madv.data() + r0;
          ch.value_target = mvt.data() + r0;
          ch.entropy_noise = mnoise.data() + r0 * A;
          chunk_terms[static_cast<size_t>(g)] =
              ppo_loss_grad(actor_, params_.data(), critic_, params_.data() + pa, ch, m, s_.loss,
                            gr.data(), gr.data() + pa, &workspaces_[static_cast<size_t>(g)]);
        });
        std::vector<float>& g0 = grads[0];
        for (int g = 1; g < G; ++g) {
          const std::vector<float>& gg = grads[static_cast<size_t>(g)];
          for (size_t k = 0; k < g0.size(); ++k) g0[k] += gg[k];
        }
        PpoLossTerms t;
        for (const PpoLossTerms& ct : chunk_terms) t += ct;
        norm_sum += clip_grad_norm(g0.data(), pa + pc, s_.max_grad_norm);
        adam_step(s_.adam, adam_, params_.data(), g0.data(), pa + pc);
        sum += t;
        ++minibatches;
      }
    }
    const double inv = minibatches > 0 ? 1.0 / minibatches : 0.0;
    sum.loss_objective *= inv;
    sum.loss_critic *= inv;
    sum.loss_entropy *= inv;
    sum.entropy *= inv;
    sum.clip_fraction *= inv;
    *mean_grad_norm = norm_sum * inv;
    return sum;
  }

  UpdateStats update(int u) {
    UpdateStats st;
    st.update = u + 1;
    st.env_steps = static_cast<std::int64_t>(u + 1) * s_.envs * s_.episode_steps;
    Batch b;
    auto t0 = Clock::now();
    rollout(u, b);
    st.rollout_s = seconds_since(t0);
    t0 = Clock::now();
    values(b);
    const PpoLossTerms t = optimise(u, b, &st.grad_norm);
    st.update_s = seconds_since(t0);
    for (double r : b.episode_return) st.mean_episode_reward += r / s_.envs;
    for (char c : b.episode_success) st.success_rate += c ? 1.0 / s_.envs : 0.0;
    st.loss_objective = t.loss_objective;
    st.loss_critic = t.loss_critic;
    st.loss_entropy = t.loss_entropy;
    st.entropy = t.entropy;
    st.clip_fraction = t.clip_fraction;
    return st;
  }

  const MlpShape& actor_shape_() const { return actor_; }
  const MlpShape& critic_shape_() const { return critic_; }

 private:
  TrainSettings s_;
  MlpShape actor_, critic_;
  ObservationLayout layout_;
  int obs_dim_ = 0;
  std::vector<float> params_;
  AdamState adam_;
  mutable std::vector<float> next_value_;
  std::vector<PpoWorkspace<float>> workspaces_;  // one per gradient chunk, kept between minibatches
};

std::string checkpoint_path(const std::string& dir) { return dir + "/checkpoint.safetensors"; }

Tensor flat_tensor(const std::vector<float>& v) {
  Tensor t;
  t.dtype = "F32";
  t.shape = {static_cast<std::int64_t>(v.size())};
  t.values = v;
  return t;
}

void write_outputs(const TrainSettings& s, const std::string& dir, Trainer& tr,
                   const std::vector<UpdateStats>& curve) {
  SafetensorsFile ck;
  ck.tensors["params"] = flat_tensor(tr.params());
  ck.tensors["adam_m"] = flat_tensor(tr.adam().m);
  ck.tensors["adam_v"] = flat_tensor(tr.adam().v);
  ck.metadata["format"] = "formbench-train-checkpoint/1";
  ck.metadata["settings"] = s.to_json().dump();
  ck.metadata["updates_done"] = std::to_string(curve.size());
  ck.metadata["adam_step"] = std::to_string(tr.adam().step);
  nlohmann::json cj = nlohmann::json::array();
  for (const UpdateStats& u : curve) cj.push_back(stats_json(u));
  ck.metadata["curve"] = cj.dump();
  write_atomically(checkpoint_path(dir), serialize_safetensors(ck));

  SafetensorsFile pf = policy_to_safetensors(tr.runner_actor(), tr.metadata());
  pf.metadata["source"] = "formbench train (MAPPO, paper recipe; policy/README.md)";
  nlohmann::json training = s.to_json();
  training["updates_done"] = curve.size();
  training["env_steps"] = curve.empty() ? 0 : curve.back().env_steps;
  training["final_mean_episode_reward"] = curve.empty() ? 0.0 : curve.back().mean_episode_reward;
  pf.metadata["training"] = training.dump();
  write_atomically(dir + "/actor.safetensors", serialize_safetensors(pf));
  write_atomically(dir + "/curve.csv", curve_csv(curve));
  write_atomically(dir + "/curve.svg",
                   curve_svg(curve, fmt::format("MAPPO N = {}, width {}, {} env x {} steps", s.n,
                                                s.hidden, s.envs, s.episode_steps)));
}

// The first key whose value differs between two settings objects, "" when none.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  for (auto it = a.begin(); it != a.end(); ++it) {
    if (!b.contains(it.key())) return it.key();
    if (b[it.key()] != it.value()) return it.key();
  }
  for (auto it = b.begin(); it != b.end(); ++it)
    if (!a.contains(it.key())) return it.key();
  return "";
}

void load_checkpoint(const TrainSettings& s, const std::string& dir, Trainer& tr,
                     std::vector<UpdateStats>& curve) {
  const std::string path = checkpoint_path(dir);
  const SafetensorsFile ck = read_safetensors(path);
  const auto meta = [&](const std::string& k) {
    const auto it = ck.metadata.find(k);
    require(it != ck.metadata.end(), path + ": __metadata__ lacks '" + k + "'");
    return it->second;
  };
  require(meta("format") == "formbench-train-checkpoint/1",
          path + ": not a formbench training checkpoint");
  nlohmann::json saved;
  try {
    saved = nlohmann::json::parse(meta("settings"));
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": __metadata__ settings is not JSON");
  }
  const std::string diff = first_difference(saved, s.to_json());
  require(diff.empty(), path + ": --resume with different settings ('" + diff +
                            "' differs from the checkpoint's)");
  for (const char* name : {"params", "adam_m", "adam_v"})
    require(ck.tensors.count(name), path + ": tensor '" + std::string(name) + "' is missing");
  require(ck.tensors.at("params").values.size() == tr.params().size(),
          path + ": tensor 'params': size does not match the networks");
  tr.params() = ck.tensors.at("params").values;
  tr.adam().m = ck.tensors.at("adam_m").values;
  tr.adam().v = ck.tensors.at("adam_v").values;
  require(tr.adam().m.size() == tr.adam().v.size() &&
              (tr.adam().m.empty() || tr.adam().m.size() == tr.params().size()),
          path + ": Adam state size does not match the networks");
  try {
    tr.adam().step = std::stoll(meta("adam_step"));
    curve.clear();
    for (const nlohmann::json& j : nlohmann::json::parse(meta("curve")))
      curve.push_back(stats_from_json(j));
  } catch (const std::exception&) {
    throw InputError(path + ": __metadata__ adam_step or curve is malformed");
  }
  require(std::to_string(curve.size()) == meta("updates_done"),
          path + ": __metadata__ updates_done does not match the curve");
}

}  // namespace

nlohmann::json TrainSettings::to_json() const {
  const RewardSettings& rw = episode.rewards;
  return {{"algorithm", "MAPPO"},
          {"n", n},
          {"envs", envs},
          {"episode_steps", episode_steps},
          {"hidden", hidden},
          {"actor_layers", actor_layers},
          {"critic_layers", critic_layers},
          {"activation", "relu"},
          {"seed", seed},
          {"gamma", gamma},
          {"lambda", lambda},
          {"clip_epsilon", loss.clip_epsilon},
          {"entropy_coef", loss.entropy_coef},
          {"critic_coef", loss.critic_coef},
          {"critic_loss", "l2"},
          {"entropy_estimate", "monte-carlo, 1 rsample (TorchRL samples_mc_entropy=1)"},
          {"scale_mapping", "biased_softplus_1.0"},
          {"u_range", loss.u_range},
          {"epochs", epochs},
          {"minibatch", minibatch},
          {"advantage_normalisation", "per robot, per minibatch"},
          {"optimizer", "adam"},
          {"lr", adam.lr},
          {"adam_betas", {adam.beta1, adam.beta2}},
          {"adam_eps", adam.eps},
          {"max_grad_norm", max_grad_norm},
          {"bootstrap_horizon", bootstrap_horizon},
          {"max_obstacles", max_obstacles},
          {"cavity_probability", cavity_probability},
          {"physics", physics_to_json(episode.physics)},
          {"rewards",
           {{"r_in", rw.r_in},
            {"alpha_p", rw.alpha_p},
            {"r_collide", rw.r_collide},
            {"r_success", rw.r_success}}},
          {"rollout_chunk", rollout_chunk},
          {"grad_chunks", grad_chunks}};
}

void TrainSettings::validate() const {
  require(n >= 1 && n <= 200, "--n must lie in [1, 200]");
  require(updates >= 1 && updates <= 100000, "--updates must lie in [1, 100000]");
  require(envs >= 1 && envs <= 100000, "--envs must lie in [1, 100000]");
  require(episode_steps >= 1 && episode_steps <= 100000, "--episode-steps must lie in [1, 100000]");
  require(hidden >= 1 && hidden <= 8192, "--hidden must lie in [1, 8192]");
  require(actor_layers >= 1 && actor_layers <= 16 && critic_layers >= 1 && critic_layers <= 16,
          "layer counts must lie in [1, 16]");
  require(jobs >= 1 && jobs <= 1024, "--jobs must lie in [1, 1024]");
  require(epochs >= 1 && epochs <= 1000, "--epochs must lie in [1, 1000]");
  require(minibatch >= 1 && minibatch <= 10000000, "--minibatch must lie in [1, 10000000]");
  require(static_cast<double>(envs) * episode_steps * n <= 2e8,
          "--envs x --episode-steps x --n exceeds 2e8 agent steps per update");
  require(gamma >= 0 && gamma <= 1 && lambda >= 0 && lambda <= 1,
          "gamma and lambda must lie in [0, 1]");
  require(std::isfinite(adam.lr) && adam.lr > 0 && adam.lr < 1, "--lr must lie in (0, 1)");
  require(max_grad_norm > 0 && std::isfinite(max_grad_norm), "--max-grad-norm must be positive");
  require(loss.clip_epsilon > 0 && loss.clip_epsilon < 1, "--clip must lie in (0, 1)");
  require(loss.entropy_coef >= 0 && std::isfinite(loss.entropy_coef),
          "--entropy-coef must be non-negative");
  require(max_obstacles >= 0 && max_obstacles <= 100, "--max-obstacles must lie in [0, 100]");
  require(cavity_probability >= 0 && cavity_probability <= 1,
          "--cavity-probability must lie in [0, 1]");
}

MlpShape actor_shape(const TrainSettings& s) {
  MlpShape m;
  m.sizes.push_back(ObservationLayout::paper().dimension(s.n));
  for (int k = 0; k < s.actor_layers; ++k) m.sizes.push_back(s.hidden);
  m.sizes.push_back(4);
  return m;
}

MlpShape critic_shape(const TrainSettings& s) {
  MlpShape m;
  m.sizes.push_back(ObservationLayout::paper().dimension(s.n) * s.n);
  for (int k = 0; k < s.critic_layers; ++k) m.sizes.push_back(s.hidden);
  m.sizes.push_back(s.n);
  return m;
}

Scene training_scene(const TrainSettings& s, int update, int env) {
  Rng rng = stream(s.seed, kSceneStream, static_cast<std::uint64_t>(update),
                   static_cast<std::uint64_t>(env));
  for (int attempt = 0;; ++attempt) {
    SceneSettings sc = s.episode.scene;
    sc.num_obstacles = static_cast<int>(rng.uniform_int(0, s.max_obstacles));
    const bool cavities = rng.uniform() < s.cavity_probability;
    const std::uint64_t seed = rng.bits();
    try {
      return generate_scene(cavities ? Env::kE5 : Env::kE4, s.n, seed, sc);
    } catch (const InputError&) {
      // A rejection-sampling budget ran out (crowded scene): draw another, deterministically.
      if (attempt >= 20) throw;
    }
  }
}

TrainResult train(const TrainSettings& s, const std::string& out_dir, bool resume,
                  const std::function<void(const UpdateStats&)>& progress, int stop_after,
                  double time_limit_s) {
  s.validate();
  const auto t_start = Clock::now();
  Trainer tr(s);
  TrainResult res;
  if (resume) {
    require(!out_dir.empty(), "--resume needs --out DIR");
    load_checkpoint(s, out_dir, tr, res.curve);
    res.resumed_from = static_cast<int>(res.curve.size());
  }
  int done_now = 0;
  for (int u = static_cast<int>(res.curve.size()); u < s.updates; ++u) {
    if (stop_after > 0 && done_now >= stop_after) break;
    if (time_limit_s > 0 && done_now > 0) {
      const UpdateStats& last = res.curve.back();
      if (seconds_since(t_start) + last.rollout_s + last.update_s > time_limit_s) break;
    }
    res.curve.push_back(tr.update(u));
    ++done_now;
    if (!out_dir.empty()) write_outputs(s, out_dir, tr, res.curve);
    if (progress) progress(res.curve.back());
  }
  if (!out_dir.empty() && done_now == 0) write_outputs(s, out_dir, tr, res.curve);
  res.params = tr.params();
  return res;
}

nlohmann::json benchmark_training(const TrainSettings& s) {
  s.validate();
  // The aggregate peak of as many threads as the update's chunks can keep busy.
  const int threads = std::max(1, std::min(s.jobs, s.grad_chunks));
  const double peak = measure_gemm_peak(1024, 5, threads);
  Trainer tr(s);
  // The first update pays for first touches (workspaces, page faults, cold caches) and is not
  // what the other updates of a run cost: time the second one, and report the first beside it.
  const UpdateStats first = tr.update(0);
  const UpdateStats st = tr.update(1);
  const MlpShape a = actor_shape(s), c = critic_shape(s);
  double macs_a = 0, macs_c = 0;
  for (int k = 0; k < a.layers(); ++k)
    macs_a +=
        static_cast<double>(a.sizes[static_cast<size_t>(k)]) * a.sizes[static_cast<size_t>(k) + 1];
  for (int k = 0; k < c.layers(); ++k)
    macs_c +=
        static_cast<double>(c.sizes[static_cast<size_t>(k)]) * c.sizes[static_cast<size_t>(k) + 1];
  const double env_steps = static_cast<double>(s.envs) * s.episode_steps;
  // Update phase: the critic's values once, then per epoch forward (2) + backward (4) FLOP per
  // multiply-accumulate of the actor on env_steps * n rows and of the critic on env_steps rows.
  const double flop_update =
      2 * macs_c * env_steps + s.epochs * 6.0 * (macs_a * s.n + macs_c) * env_steps;
  const double flop_rollout = 2 * macs_a * s.n * env_steps;
  const double gflops = flop_update / st.update_s / 1e9;
  return {{"n", s.n},
          {"hidden", s.hidden},
          {"envs", s.envs},
          {"episode_steps", s.episode_steps},
          {"epochs", s.epochs},
          {"minibatch", s.minibatch},
          {"jobs", s.jobs},
          {"gemm_threads", threads},
          {"gemm_peak_gflops", peak},
          {"rollout_s", st.rollout_s},
          {"rollout_env_steps_per_s", env_steps / st.rollout_s},
          {"rollout_actor_gflop", flop_rollout / 1e9},
          {"update_s", st.update_s},
          {"update_tflop", flop_update / 1e12},
          {"update_gflops", gflops},
          {"update_share_of_peak", gflops / peak},
          {"seconds_per_update", st.rollout_s + st.update_s},
          {"timed_update", 2},
          {"first_update_s", first.rollout_s + first.update_s},
          {"training_env_steps_per_s", env_steps / (st.rollout_s + st.update_s)}};
}

}  // namespace formbench::policy
