// Tests of MAPPO training (policy/include/formbench/policy/ppo.h, train.h, `formbench train`):
// the PPO loss and its gradients against PyTorch autograd (fixtures from
// tests/policy/fixtures/make_ppo_fixtures.py), GAE against an independent sum, Adam and
// gradient clipping against torch.optim.Adam, determinism for any --jobs, bit-identical
// --resume, the training scenes, and the CLI (a two-update smoke training, bad input).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formbench/lib/error.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/policy_file.h"
#include "formbench/policy/ppo.h"
#include "formbench/policy/train.h"
#include "policy/test_helpers.h"

namespace formbench::policy {
namespace {

using test_helpers::CommandResult;
using test_helpers::fixture_path_for_test;
using test_helpers::read_text_file_for_test;
using test_helpers::run_command_for_test;

nlohmann::json fixture(const std::string& name) {
  return nlohmann::json::parse(read_text_file_for_test(fixture_path_for_test(name)));
}

template <class T>
std::vector<T> vec(const nlohmann::json& j) {
  std::vector<T> v;
  for (const auto& x : j) v.push_back(static_cast<T>(x.get<double>()));
  return v;
}

MlpShape shape(const nlohmann::json& j) {
  MlpShape s;
  for (const auto& x : j) s.sizes.push_back(x.get<int>());
  return s;
}

// Largest |a - b| / max(|b|, floor) over the elements; floor guards components that are zero.
template <class T>
double max_rel_error(const std::vector<T>& a, const std::vector<double>& b, double floor) {
  double worst = 0;
  for (size_t k = 0; k < b.size(); ++k)
    worst = std::max(worst,
                     std::abs(static_cast<double>(a[k]) - b[k]) / std::max(std::abs(b[k]), floor));
  return worst;
}

template <class T>
double norm_rel_error(const std::vector<T>& a, const std::vector<double>& b) {
  double num = 0, den = 0;
  for (size_t k = 0; k < b.size(); ++k) {
    num += (static_cast<double>(a[k]) - b[k]) * (static_cast<double>(a[k]) - b[k]);
    den += b[k] * b[k];
  }
  return std::sqrt(num / den);
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

struct LossCase {
  nlohmann::json f;
  MlpShape actor, critic;
  PpoCoefficients coef;
  int n = 0, m = 0, dim = 0;
};

LossCase load_loss_case() {
  LossCase c;
  c.f = fixture("ppo_loss_grad.json");
  c.actor = shape(c.f["actor_sizes"]);
  c.critic = shape(c.f["critic_sizes"]);
  c.coef.clip_epsilon = c.f["clip_epsilon"];
  c.coef.entropy_coef = c.f["entropy_coef"];
  c.coef.critic_coef = c.f["critic_coef"];
  c.coef.u_range = c.f["u_range"];
  c.n = c.f["n"];
  c.m = c.f["env_steps"];
  c.dim = c.f["obs_dim"];
  return c;
}

// Loss terms and gradients of the fixture's minibatch in scalar type T, optionally as two chunks.
template <class T>
PpoLossTerms run_loss(const LossCase& c, std::vector<T>& ga, std::vector<T>& gc, int split) {
  const std::vector<T> pa = vec<T>(c.f["actor_params"]), pc = vec<T>(c.f["critic_params"]);
  const std::vector<T> obs = vec<T>(c.f["obs"]), pre = vec<T>(c.f["pre_tanh"]),
                       lp = vec<T>(c.f["log_prob_old"]), adv = vec<T>(c.f["advantage"]),
                       vt = vec<T>(c.f["value_target"]), noise = vec<T>(c.f["entropy_noise"]);
  ga.assign(pa.size(), T(0));
  gc.assign(pc.size(), T(0));
  PpoLossTerms total;
  const std::vector<int> bounds =
      split > 0 ? std::vector<int>{0, split, c.m} : std::vector<int>{0, c.m};
  for (size_t k = 0; k + 1 < bounds.size(); ++k) {
    const size_t r0 = static_cast<size_t>(bounds[k]) * c.n;
    PpoChunk<T> ch;
    ch.env_steps = bounds[k + 1] - bounds[k];
    ch.n = c.n;
    ch.obs = obs.data() + r0 * c.dim;
    ch.pre_tanh = pre.data() + r0 * 2;
    ch.log_prob_old = lp.data() + r0;
    ch.advantage = adv.data() + r0;
    ch.value_target = vt.data() + r0;
    ch.entropy_noise = noise.data() + r0 * 2;
    total += ppo_loss_grad(c.actor, pa.data(), c.critic, pc.data(), ch, c.m, c.coef, ga.data(),
                           gc.data());
  }
  return total;
}

void expect_terms(const PpoLossTerms& t, const nlohmann::json& f, double tol) {
  const auto rel = [](double a, double b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-12);
  };
  EXPECT_LT(rel(t.loss_objective, f["loss_objective"]), tol) << t.loss_objective;
  EXPECT_LT(rel(t.loss_entropy, f["loss_entropy"]), tol) << t.loss_entropy;
  EXPECT_LT(rel(t.loss_critic, f["loss_critic"]), tol) << t.loss_critic;
  EXPECT_LT(rel(t.entropy, f["entropy"]), tol) << t.entropy;
  EXPECT_LT(rel(t.total(), f["total"]), tol) << t.total();
  EXPECT_NEAR(t.clip_fraction, f["clip_fraction"].get<double>(), 1e-6);
}

TEST(PpoParity, LossAndGradientsMatchPyTorchAutogradInDouble) {
  const LossCase c = load_loss_case();
  // The fixture must exercise both branches of the clipped surrogate.
  ASSERT_GT(c.f["clip_fraction"].get<double>(), 0.1);
  ASSERT_LT(c.f["clip_fraction"].get<double>(), 0.9);
  std::vector<double> ga, gc;
  const PpoLossTerms t = run_loss<double>(c, ga, gc, 0);
  expect_terms(t, c.f, 1e-10);
  const std::vector<double> ea = vec<double>(c.f["actor_grad"]),
                            ec = vec<double>(c.f["critic_grad"]);
  // Elementwise relative to each value (floor 1e-9 of the tensor's largest entry).
  const double ra = max_rel_error(ga, ea, 1e-9 * max_abs(ea));
  const double rc = max_rel_error(gc, ec, 1e-9 * max_abs(ec));
  EXPECT_LT(ra, 1e-5);
  EXPECT_LT(rc, 1e-5);
  std::printf("double: max relative gradient error actor %.3g critic %.3g\n", ra, rc);
}

TEST(PpoParity, LossAndGradientsMatchPyTorchAutogradInFloat) {
  const LossCase c = load_loss_case();
  std::vector<float> ga, gc;
  const PpoLossTerms t = run_loss<float>(c, ga, gc, 0);
  expect_terms(t, c.f, 1e-5);
  const std::vector<double> ea = vec<double>(c.f["actor_grad"]),
                            ec = vec<double>(c.f["critic_grad"]);
  // The same code in float32 (inputs rounded to float too) against the float64 reference:
  // normwise ||g - g_torch|| / ||g_torch||. The 1e-5 parity is the double test above; float32
  // reaches 1.3e-5 on the actor here because some scales sit near the 0.01 floor, where
  // d log p / d s ~ (x - loc)^2 / s^3 cancels against 1 / s.
  const double ra = norm_rel_error(ga, ea), rc = norm_rel_error(gc, ec);
  EXPECT_LT(ra, 5e-5);
  EXPECT_LT(rc, 1e-5);
  std::printf(
      "float: normwise relative gradient error actor %.3g critic %.3g (elementwise / max: %.3g "
      "%.3g)\n",
      ra, rc, max_rel_error(ga, ea, max_abs(ea)), max_rel_error(gc, ec, max_abs(ec)));
}

TEST(PpoParity, ChunksOfAMinibatchAddUpToTheMinibatch) {
  const LossCase c = load_loss_case();
  std::vector<double> ga, gc, ga2, gc2;
  const PpoLossTerms whole = run_loss<double>(c, ga, gc, 0);
  const PpoLossTerms parts = run_loss<double>(c, ga2, gc2, 3);
  EXPECT_NEAR(whole.total(), parts.total(), 1e-12);
  EXPECT_LT(max_rel_error(ga2, ga, 1e-9), 1e-9);
  EXPECT_LT(max_rel_error(gc2, gc, 1e-9), 1e-9);
}

TEST(PpoParity, TanhNormalLogProbMatchesTorchDistributions) {
  const LossCase c = load_loss_case();
  const std::vector<float> pa = vec<float>(c.f["actor_params"]), obs = vec<float>(c.f["obs"]),
                           pre = vec<float>(c.f["pre_tanh"]);
  const std::vector<double> lp = vec<double>(c.f["log_prob"]);
  std::vector<float> out(static_cast<size_t>(c.m * c.n) * 4);
  mlp_forward(c.actor, pa.data(), obs.data(), c.m * c.n, out.data());
  for (int r = 0; r < c.m * c.n; ++r)
    EXPECT_NEAR(tanh_normal_log_prob(out.data() + r * 4, 2, pre.data() + r * 2, c.coef.u_range),
                lp[static_cast<size_t>(r)],
                1e-5 * std::max(1.0, std::abs(lp[static_cast<size_t>(r)])));
}

TEST(PpoParity, MlpForwardMatchesTheRunnersActor) {
  // The trainer's forward pass and the runner's MlpActor (what `eval` runs) agree.
  const LossCase c = load_loss_case();
  const std::vector<float> pa = vec<float>(c.f["actor_params"]), obs = vec<float>(c.f["obs"]);
  std::vector<LinearLayer> layers;
  for (int k = 0; k < c.actor.layers(); ++k) {
    LinearLayer l;
    l.in = c.actor.sizes[static_cast<size_t>(k)];
    l.out = c.actor.sizes[static_cast<size_t>(k) + 1];
    const float* w = pa.data() + c.actor.weight_offset(k);
    l.weight.assign(w, w + l.in * l.out);
    l.bias.assign(w + l.in * l.out, w + l.in * l.out + l.out);
    layers.push_back(l);
  }
  const MlpActor actor(layers, Activation::kReLU);
  const int rows = c.m * c.n;
  std::vector<float> a(static_cast<size_t>(rows) * 4), b(a.size());
  mlp_forward(c.actor, pa.data(), obs.data(), rows, a.data());
  actor.forward(obs.data(), rows, b.data());
  for (size_t k = 0; k < a.size(); ++k)
    EXPECT_NEAR(a[k], b[k], 1e-5 * std::max(1.0f, std::abs(b[k])));
}

TEST(Gae, MatchesTheExplicitSumWithAndWithoutBootstrap) {
  const nlohmann::json f = fixture("gae_adam.json");
  const int steps = f["steps"], lanes = f["lanes"];
  const std::vector<float> r = vec<float>(f["rewards"]), v = vec<float>(f["values"]),
                           nv = vec<float>(f["next_values"]);
  for (const auto& c : f["cases"]) {
    std::vector<float> adv(r.size()), vt(r.size());
    gae(steps, lanes, r.data(), v.data(), nv.data(), c["terminal_at_end"].get<bool>(), f["gamma"],
        f["lambda"], adv.data(), vt.data());
    const std::vector<double> ea = vec<double>(c["advantage"]), ev = vec<double>(c["value_target"]);
    EXPECT_LT(max_rel_error(adv, ea, 1e-3), 1e-5);
    EXPECT_LT(max_rel_error(vt, ev, 1e-3), 1e-5);
  }
}

TEST(Gae, PerRobotNormalisationMatchesTorch) {
  const nlohmann::json f = fixture("gae_adam.json");
  const std::vector<float> a = vec<float>(f["norm_input"]);
  std::vector<float> out(a.size());
  normalize_advantages(13, 3, a.data(), out.data());
  EXPECT_LT(max_rel_error(out, vec<double>(f["norm_output"]), 1e-3), 1e-5);
}

TEST(Adam, MatchesTorchOptimAdamWithGlobalNormClipping) {
  const nlohmann::json f = fixture("gae_adam.json");
  std::vector<float> p = vec<float>(f["adam_init"]);
  AdamSettings s;
  s.lr = f["adam_lr"];
  AdamState st;
  const std::vector<double> norms = vec<double>(f["adam_norms"]);
  int clipped = 0;
  for (size_t k = 0; k < f["adam_grads"].size(); ++k) {
    std::vector<float> g = vec<float>(f["adam_grads"][k]);
    const double norm = clip_grad_norm(g.data(), static_cast<std::int64_t>(g.size()), 1.0);
    EXPECT_NEAR(norm, norms[k], 1e-6 * norms[k]);
    clipped += norm > 1.0;
    adam_step(s, st, p.data(), g.data(), static_cast<std::int64_t>(g.size()));
  }
  EXPECT_GE(clipped, 2);  // both branches of the clipping were exercised
  EXPECT_LT(clipped, 6);
  const std::vector<double> fin = vec<double>(f["adam_final"]), init = vec<double>(f["adam_init"]);
  // Compare the parameter change (the update itself is ~1e-4, far below the parameters).
  double worst = 0;
  for (size_t k = 0; k < fin.size(); ++k)
    worst = std::max(worst, std::abs((p[k] - init[k]) - (fin[k] - init[k])) /
                                std::max(std::abs(fin[k] - init[k]), 1e-7));
  EXPECT_LT(worst, 2e-3);  // float32 parameters of size ~1 carry ~6e-8 absolute resolution
  EXPECT_LT(max_rel_error(p, fin, 1e-3), 1e-6);
}

TrainSettings tiny(int jobs) {
  TrainSettings s;
  s.n = 3;
  s.updates = 2;
  s.envs = 6;
  s.episode_steps = 12;
  s.hidden = 8;
  s.epochs = 2;
  s.minibatch = 25;
  s.jobs = jobs;
  s.seed = 5;
  s.rollout_chunk = 4;
  return s;
}

std::string temp_dir(const std::string& name) {
  const std::string d =
      ::testing::TempDir() + "formbench_train_" + name + "_" + std::to_string(::getpid());
  ::mkdir(d.c_str(), 0777);
  return d;
}

TEST(Train, SameSeedGivesBitIdenticalWeightsForAnyJobs) {
  const TrainResult a = train(tiny(1), "", false);
  const TrainResult b = train(tiny(2), "", false);
  const TrainResult c = train(tiny(1), "", false);
  ASSERT_EQ(a.params.size(), b.params.size());
  EXPECT_EQ(a.params, b.params);
  EXPECT_EQ(a.params, c.params);
  ASSERT_EQ(a.curve.size(), 2u);
  EXPECT_EQ(a.curve[1].loss_critic, b.curve[1].loss_critic);
  // A different seed trains differently.
  TrainSettings s = tiny(1);
  s.seed = 6;
  EXPECT_NE(train(s, "", false).params, a.params);
}

TEST(Train, ResumeContinuesBitIdentically) {
  const std::string straight = temp_dir("straight"), split = temp_dir("split");
  const TrainResult a = train(tiny(2), straight, false);
  const TrainResult first = train(tiny(1), split, false, nullptr, /*stop_after=*/1);
  ASSERT_EQ(first.curve.size(), 1u);
  EXPECT_NE(first.params, a.params);
  const TrainResult b = train(tiny(2), split, true);
  EXPECT_EQ(b.resumed_from, 1);
  EXPECT_EQ(a.params, b.params);
  ASSERT_EQ(b.curve.size(), 2u);
  EXPECT_EQ(a.curve[1].mean_episode_reward, b.curve[1].mean_episode_reward);
  // The written actors are the same bytes.
  EXPECT_EQ(read_text_file_for_test(straight + "/actor.safetensors"),
            read_text_file_for_test(split + "/actor.safetensors"));
  // Resuming with other settings is refused, naming the setting.
  TrainSettings other = tiny(1);
  other.hidden = 16;
  EXPECT_THROW_MSG(train(other, split, true), InputError, "'hidden' differs");
  EXPECT_THROW_MSG(train(tiny(1), temp_dir("empty"), true), InputError, "checkpoint.safetensors");
}

TEST(Train, WritesTheRunnersWeightsFileWithTrainingMetadata) {
  const std::string dir = temp_dir("outputs");
  const TrainResult r = train(tiny(1), dir, false);
  const LoadedPolicy p = load_policy(dir + "/actor.safetensors");
  EXPECT_EQ(p.meta.n_agents, 3);
  EXPECT_EQ(p.meta.hidden_sizes, (std::vector<int>{8, 8, 8}));
  EXPECT_EQ(p.actor.input_dim(), 3 * 3 + 27);
  // The runner's actor holds exactly the trained parameters.
  const MlpShape a = actor_shape(tiny(1));
  for (int k = 0; k < a.layers(); ++k) {
    const float* w = r.params.data() + a.weight_offset(k);
    const LinearLayer& l = p.actor.layers()[static_cast<size_t>(k)];
    EXPECT_TRUE(std::equal(l.weight.begin(), l.weight.end(), w));
    EXPECT_TRUE(std::equal(l.bias.begin(), l.bias.end(), w + l.in * l.out));
  }
  const SafetensorsFile f = read_safetensors(dir + "/actor.safetensors");
  const nlohmann::json t = nlohmann::json::parse(f.metadata.at("training"));
  EXPECT_EQ(t["algorithm"], "MAPPO");
  EXPECT_EQ(t["updates_done"], 2);
  EXPECT_EQ(t["hidden"], 8);
  EXPECT_TRUE(t.contains("physics"));
  const std::string csv = read_text_file_for_test(dir + "/curve.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(read_text_file_for_test(dir + "/curve.svg").find("<polyline"), std::string::npos);
}

TEST(Train, TrainingScenesFollowThePapersMix) {
  TrainSettings s = tiny(1);
  s.n = 5;
  int cavities = 0, max_obstacles = 0;
  const int count = 300;
  for (int e = 0; e < count; ++e) {
    const Scene sc = training_scene(s, 0, e);
    EXPECT_TRUE(sc.env == Env::kE4 || sc.env == Env::kE5);
    EXPECT_LE(static_cast<int>(sc.obstacles.size()), s.max_obstacles);
    max_obstacles = std::max(max_obstacles, static_cast<int>(sc.obstacles.size()));
    cavities += sc.env == Env::kE5;
    if (sc.env == Env::kE4) {
      EXPECT_TRUE(sc.footprint.holes().empty());
    }
  }
  // Binomial(300, 0.35): mean 105, sd 8.3; 5 sd either way.
  EXPECT_GT(cavities, 105 - 42);
  EXPECT_LT(cavities, 105 + 42);
  EXPECT_EQ(max_obstacles, s.max_obstacles);
  // Deterministic.
  EXPECT_EQ(training_scene(s, 3, 7).seed, training_scene(s, 3, 7).seed);
  EXPECT_NE(training_scene(s, 3, 7).seed, training_scene(s, 4, 7).seed);
}

TEST(TrainCli, TwoUpdateSmokeTrainingThenEval) {
  const std::string dir = temp_dir("cli");
  const std::string bin = FORMBENCH_BINARY;
  CommandResult r = run_command_for_test(bin +
                                         " train --n 3 --updates 2 --envs 4 --episode-steps 15 "
                                         "--hidden 16 --minibatch 20 --epochs 2 --out " +
                                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("update 2/2"), std::string::npos) << r.err;
  r = run_command_for_test(
      bin + " eval --policy " + dir +
      "/actor.safetensors --env E3 --n 3 --runs 2 --max-steps 20 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["runs"], 2);
  // --resume with nothing left to do keeps the outputs.
  r = run_command_for_test(bin +
                           " train --n 3 --updates 2 --envs 4 --episode-steps 15 --hidden 16 "
                           "--minibatch 20 --epochs 2 --resume --out " +
                           dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(TrainCli, BenchmarkTimesTheSecondUpdate) {
  const CommandResult r = run_command_for_test(
      std::string(FORMBENCH_BINARY) +
      " train --n 3 --envs 4 --episode-steps 15 --hidden 16 --minibatch 20 --epochs 2 --benchmark");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["timed_update"], 2);
  EXPECT_GT(j["first_update_s"].get<double>(), 0);
  const double update_s = j["update_s"].get<double>();
  ASSERT_GT(update_s, 0);
  EXPECT_NEAR(j["update_gflops"].get<double>() * update_s, j["update_tflop"].get<double>() * 1e3,
              1e-9 * j["update_tflop"].get<double>() * 1e3);
  EXPECT_DOUBLE_EQ(j["seconds_per_update"].get<double>(), j["rollout_s"].get<double>() + update_s);
}

TEST(TrainCli, BadInputExitsWithTwo) {
  const std::string bin = FORMBENCH_BINARY;
  const std::string dir = temp_dir("cli_bad");
  for (const std::string& args : std::vector<std::string>{
           "--n 0", "--n 3 --envs 0", "--n 3 --hidden -4", "--n 3 --updates 0", "--n 3 --jobs 0",
           "--n 3 --lr -1", "--n 3 --epochs 0", "--n abc", "--n 3 --resume --out " + dir,
           "--n 3 --out /proc/formbench_no_such_dir/x"}) {
    const CommandResult r = run_command_for_test(bin + " train --quiet " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace formbench::policy
