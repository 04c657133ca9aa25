// Actor inference against PyTorch: committed fixtures made by tests/policy/fixtures/
// make_fixtures.py (Debian python3-torch), and a fresh BenchMARL-shaped checkpoint exported by
// tools/export_policy.py during the test.
#include "formbench/policy/actor.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "formbench/lib/instance.h"
#include "formbench/policy/policy_file.h"
#include "test_helpers.h"

namespace formbench::policy {
namespace {

using test_helpers::CommandResult;
using test_helpers::fixture_path_for_test;
using test_helpers::run_command_for_test;

struct Expected {
  std::vector<float> obs;
  std::vector<double> outputs, actions;
  int rows = 0;
};

Expected read_expected(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  Expected e;
  for (const auto& row : j["obs"]) {
    for (const auto& v : row) e.obs.push_back(v.get<float>());
    ++e.rows;
  }
  for (const auto& row : j["outputs"])
    for (const auto& v : row) e.outputs.push_back(v.get<double>());
  for (const auto& row : j["actions"])
    for (const auto& v : row) e.actions.push_back(v.get<double>());
  return e;
}

void expect_parity(const LoadedPolicy& p, const Expected& e) {
  ASSERT_GT(e.rows, 0);
  std::vector<float> out(static_cast<size_t>(e.rows) * 4), act(static_cast<size_t>(e.rows) * 2);
  p.actor.forward(e.obs.data(), e.rows, out.data());
  p.actor.act(e.obs.data(), e.rows, p.meta.u_range, act.data());
  double worst = 0;
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_NEAR(out[k], e.outputs[k], 1e-5) << "output " << k;
    worst = std::max(worst, std::abs(out[k] - e.outputs[k]));
  }
  for (size_t k = 0; k < act.size(); ++k) EXPECT_NEAR(act[k], e.actions[k], 1e-5) << "action " << k;
  ::testing::Test::RecordProperty("max_abs_output_diff", std::to_string(worst));
}

TEST(ActorParity, PaperSizeReluActorMatchesPyTorch) {
  const LoadedPolicy p = load_policy(fixture_path_for_test("actor_3x512_relu_n5.safetensors"));
  EXPECT_EQ(p.meta.n_agents, 5);
  EXPECT_EQ(p.actor.input_dim(), 42);
  EXPECT_EQ(p.meta.hidden_sizes, (std::vector<int>{512, 512, 512}));
  EXPECT_EQ(p.actor.activation(), Activation::kReLU);
  expect_parity(p, read_expected(fixture_path_for_test("actor_3x512_relu_n5.json")));
}

TEST(ActorParity, SmallTanhActorFromBenchmarlCheckpointMatchesPyTorch) {
  const LoadedPolicy p = load_policy(fixture_path_for_test("actor_2x16_tanh_n3.safetensors"));
  EXPECT_EQ(p.actor.activation(), Activation::kTanh);
  EXPECT_DOUBLE_EQ(p.meta.u_range, 0.5);
  expect_parity(p, read_expected(fixture_path_for_test("actor_2x16_tanh_n3.json")));
}

TEST(ActorParity, RowsDoNotDependOnTheBatch) {
  const LoadedPolicy p = load_policy(fixture_path_for_test("actor_3x512_relu_n5.safetensors"));
  const Expected e = read_expected(fixture_path_for_test("actor_3x512_relu_n5.json"));
  std::vector<float> all(static_cast<size_t>(e.rows) * 4), one(4);
  p.actor.forward(e.obs.data(), e.rows, all.data());
  for (int r = 0; r < e.rows; r += 5) {
    p.actor.forward(e.obs.data() + static_cast<size_t>(r) * 42, 1, one.data());
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(one[static_cast<size_t>(c)], all[static_cast<size_t>(r * 4 + c)], 1e-6);
  }
}

TEST(ActorSampling, TanhNormalSamplesHaveTheMappedLocAndScale) {
  const LoadedPolicy p = load_policy(fixture_path_for_test("actor_2x16_tanh_n3.safetensors"));
  const Expected e = read_expected(fixture_path_for_test("actor_2x16_tanh_n3.json"));
  const int samples = 20000;
  std::vector<float> obs;
  for (int s = 0; s < samples; ++s) obs.insert(obs.end(), e.obs.begin(), e.obs.begin() + 36);
  std::vector<Rng> rngs;
  for (int s = 0; s < samples; ++s) rngs.push_back(Rng::stream(5, static_cast<std::uint64_t>(s)));
  std::vector<Rng*> ptr;
  for (Rng& r : rngs) ptr.push_back(&r);
  std::vector<float> act(static_cast<size_t>(samples) * 2);
  p.actor.sample(obs.data(), samples, p.meta.u_range, ptr, act.data());
  // atanh(a / u_range) ~ N(loc, scale^2) with scale = softplus(x + log(expm1(0.99))) + 0.01.
  for (int c = 0; c < 2; ++c) {
    const double loc = e.outputs[static_cast<size_t>(c)];
    const double x = e.outputs[static_cast<size_t>(2 + c)] + std::log(std::expm1(0.99));
    const double scale = std::log1p(std::exp(x)) + 0.01;
    double m = 0, m2 = 0;
    for (int s = 0; s < samples; ++s) {
      const double z =
          std::atanh(std::clamp(act[static_cast<size_t>(2 * s + c)] / 0.5, -0.999999, 0.999999));
      m += z / samples;
      m2 += z * z / samples;
    }
    EXPECT_NEAR(m, loc, 4 * scale / std::sqrt(samples) + 1e-3);
    EXPECT_NEAR(std::sqrt(m2 - m * m), scale, 0.03 * scale + 1e-3);
  }
}

TEST(ActorParity, CliActMatchesPyTorch) {
  const Expected e = read_expected(fixture_path_for_test("actor_2x16_tanh_n3.json"));
  const CommandResult r =
      run_command_for_test(std::string(FORMBENCH_BINARY) + " act --policy " +
                           fixture_path_for_test("actor_2x16_tanh_n3.safetensors") + " --obs " +
                           fixture_path_for_test("actor_2x16_tanh_n3.json") + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["actions"].size(), static_cast<size_t>(e.rows));
  for (int k = 0; k < e.rows; ++k)
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(j["actions"][static_cast<size_t>(k)][static_cast<size_t>(c)].get<double>(),
                  e.actions[static_cast<size_t>(2 * k + c)], 1e-5);
}

TEST(Exporter, ExportsASyntheticBenchmarlCheckpointMadeWithTorch) {
  const CommandResult probe = run_command_for_test("/usr/bin/python3 -c 'import torch'");
  if (probe.exit_code != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import torch (install Debian's python3-torch): "
                 << probe.err;
  // The pid keeps concurrent runs apart (make test and make test-asan in two worktrees shared
  // one fixed folder, and one run removed the other's checkpoints).
  const std::string dir =
      ::testing::TempDir() + "policy_benchmarl_export_" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const CommandResult r =
      run_command_for_test("/usr/bin/python3 " + std::string(FORMBENCH_SOURCE_DIR) +
                           "/tests/policy/fixtures/make_fixtures.py --benchmarl " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const LoadedPolicy p = load_policy(dir + "/actor.safetensors");
  EXPECT_EQ(p.meta.n_agents, 4);
  EXPECT_EQ(p.meta.hidden_sizes, (std::vector<int>{64, 64, 64}));
  expect_parity(p, read_expected(dir + "/expected.json"));
  // The exporter refuses a wrong team size with a one-line message and exit code 2.
  const CommandResult bad = run_command_for_test(
      "/usr/bin/python3 " + std::string(FORMBENCH_SOURCE_DIR) + "/tools/export_policy.py " + dir +
      "/checkpoint.pt --n-agents 5 --out " + dir + "/bad.safetensors");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("takes 39 inputs but the observation layout gives 42"), std::string::npos)
      << bad.err;
}

// NaN or infinite weights went into the safetensors file (every action NaN at run time).
TEST(Exporter, RefusesNanAndInfiniteWeights) {
  const CommandResult probe = run_command_for_test("/usr/bin/python3 -c 'import torch'");
  if (probe.exit_code != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import torch (install Debian's python3-torch): "
                 << probe.err;
  // The pid keeps concurrent runs apart (make test and make test-asan in two worktrees shared
  // one fixed folder, and one run removed the other's checkpoints).
  const std::string dir = ::testing::TempDir() + "policy_nan_export_" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const CommandResult made = run_command_for_test(
      "/usr/bin/python3 -c \"import torch; torch.manual_seed(0); "
      "m = torch.nn.Sequential(torch.nn.Linear(36, 16), torch.nn.Tanh(), torch.nn.Linear(16, 4)); "
      "sd = m.state_dict(); sd['0.weight'][3, 5] = float('nan'); torch.save(sd, '" +
      dir +
      "/nan.pt'); sd['0.weight'][3, 5] = 0.0; sd['2.bias'][1] = float('inf'); "
      "torch.save(sd, '" +
      dir + "/inf.pt')\"");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  for (const char* name : {"nan", "inf"}) {
    const CommandResult r = run_command_for_test(
        "/usr/bin/python3 " + std::string(FORMBENCH_SOURCE_DIR) + "/tools/export_policy.py " + dir +
        "/" + name + ".pt --n-agents 3 --activation tanh --out " + dir + "/" + name +
        ".safetensors");
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(name) == "nan" ? "layer 0 weight has NaN or infinite values"
                                                    : "layer 1 bias has NaN or infinite values"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(std::ifstream(dir + "/" + name + ".safetensors").good());
  }
}

}  // namespace
}  // namespace formbench::policy
