// Policy runner benchmark (issue 5 targets), one run, side-by-side ratios:
//   1. this machine's single-thread Eigen float32 GEMM peak,
//   2. batched actor throughput (agent-steps/s) for 3x512 and 3x1024 actors at N = 20 over 150
//      environments, next to PyTorch's (Debian python3-torch, same shapes, same thread count,
//      run by bench/policy_torch_bench.py from this program),
//   3. simulator steps/s at N = 20 in E3 without the network,
//   4. the projected wall time of a full Table III (5 N x 5 envs x 150 runs x 400 steps) with
//      paper-size actors.
// Usage: formbench_policy_bench [--quick] [--csv FILE]
#include <Eigen/Dense>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "formbench/lib/random.h"
#include "formbench/lib/scene.h"
#include "formbench/policy/actor.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/observation.h"

using namespace formbench;
using namespace formbench::policy;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

MlpActor random_actor(int in, int hidden, int layers, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<LinearLayer> ls;
  int width = in;
  for (int k = 0; k <= layers; ++k) {
    LinearLayer l;
    l.in = width;
    l.out = k == layers ? 4 : hidden;
    const double bound = 1.0 / std::sqrt(static_cast<double>(width));
    for (int i = 0; i < l.in * l.out; ++i)
      l.weight.push_back(static_cast<float>(rng.uniform(-bound, bound)));
    for (int i = 0; i < l.out; ++i)
      l.bias.push_back(static_cast<float>(rng.uniform(-bound, bound)));
    width = l.out;
    ls.push_back(std::move(l));
  }
  return MlpActor(std::move(ls), Activation::kReLU);
}

// Agent-steps per second of the actor's batched forward pass.
double actor_rate(const MlpActor& a, int rows, double min_seconds) {
  std::vector<float> obs(static_cast<size_t>(rows) * static_cast<size_t>(a.input_dim()));
  Rng rng(3);
  for (float& v : obs) v = static_cast<float>(rng.uniform(-1, 1));
  std::vector<float> act(static_cast<size_t>(rows) * 2);
  a.act(obs.data(), rows, 1.0, act.data());  // warm-up
  int reps = 0;
  const auto t0 = Clock::now();
  do {
    a.act(obs.data(), rows, 1.0, act.data());
    ++reps;
  } while (seconds_since(t0) < min_seconds);
  return static_cast<double>(reps) * rows / seconds_since(t0);
}

double flops_per_row(const MlpActor& a) {
  double f = 0;
  for (const LinearLayer& l : a.layers()) f += 2.0 * l.in * l.out;
  return f;
}

// Peak of a large square float GEMM (the best case Eigen reaches on this core).
double gemm_peak_gflops(double min_seconds) {
  const int n = 1024;
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  c.noalias() = a * b;
  int reps = 0;
  const auto t0 = Clock::now();
  do {
    c.noalias() = a * b;
    ++reps;
  } while (seconds_since(t0) < min_seconds);
  return 2.0 * n * n * n * reps / seconds_since(t0) / 1e9;
}

// A controller with constant actions, to time the simulator alone.
class ConstantController : public Controller {
 public:
  std::string name() const override { return "constant"; }
  const ObservationLayout& layout() const override { return layout_; }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<ConstantController>();
  }
  void reset(const std::vector<std::uint64_t>&, int) override {}
  void act(const float*, const std::vector<int>& slots, int n, int, float* actions) override {
    for (size_t r = 0; r < slots.size() * static_cast<size_t>(n); ++r) {
      actions[2 * r] = 0.6f;
      actions[2 * r + 1] = 0.3f;
    }
  }

 private:
  ObservationLayout layout_ = ObservationLayout::paper();
};

// Environment steps per second (physics, loads, rewards, observations) for n agents in env.
double sim_rate(Env env, int n, int episodes, int steps) {
  ConstantController c;
  EpisodeSettings s;
  s.max_steps = steps;
  s.stop_at_success = false;
  const auto t0 = Clock::now();
  const EvaluationResult r = evaluate(env, n, episodes, 0, c, s, 1);
  return static_cast<double>(episodes) * steps / seconds_since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string csv;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else {
      std::cerr << "usage: formbench_policy_bench [--quick] [--csv FILE]\n";
      return 2;
    }
  }
  const double t = quick ? 0.3 : 2.0;
  const int n = 20, envs = 150, rows = n * envs, in = 3 * n + 27;
  nlohmann::json report;
  const double peak = gemm_peak_gflops(t);
  report["eigen_gemm_peak_gflops"] = peak;
  std::printf("Eigen float32 GEMM peak (1024^3, 1 thread): %.1f GFLOP/s\n", peak);

  // PyTorch side by side, same shapes and one thread.
  const std::string script = std::string(FORMBENCH_SOURCE_DIR) + "/bench/policy_torch_bench.py";
  const std::string cmd = "/usr/bin/python3 " + script + " --rows " + std::to_string(rows) +
                          " --in " + std::to_string(in) + " --threads 1 --seconds " +
                          std::to_string(t) + " 2>/dev/null";
  nlohmann::json torch = nlohmann::json::object();
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::string out;
    char buf[4096];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, got);
    if (pclose(p) == 0) {
      try {
        torch = nlohmann::json::parse(out);
      } catch (const std::exception&) {
      }
    }
  }
  if (torch.empty())
    std::printf("PyTorch benchmark unavailable (/usr/bin/python3 with torch needed)\n");

  std::vector<std::string> lines = {
      "actor,hidden,rows,formbench_agent_steps_per_s,torch_agent_steps_per_s,ratio,share_of_gemm_"
      "peak"};
  for (int hidden : {512, 1024}) {
    const MlpActor a = random_actor(in, hidden, 3, 7);
    const double rate = actor_rate(a, rows, t);
    const double gflops = rate * flops_per_row(a) / 1e9;
    const std::string key = "3x" + std::to_string(hidden);
    const double trate = torch.contains(key) ? torch[key].get<double>() : 0.0;
    report["actor"][key] = {{"formbench_agent_steps_per_s", rate},
                            {"torch_agent_steps_per_s", trate},
                            {"ratio_vs_torch", trate > 0 ? rate / trate : 0.0},
                            {"gflops", gflops},
                            {"share_of_gemm_peak", gflops / peak}};
    std::printf(
        "actor %s, N=%d x %d envs (%d rows): formbench %.3g agent-steps/s (%.1f GFLOP/s, %.0f%% of "
        "peak)"
        ", PyTorch %.3g agent-steps/s, ratio %.2f\n",
        key.c_str(), n, envs, rows, rate, gflops, 100 * gflops / peak, trate,
        trate > 0 ? rate / trate : 0.0);
    lines.push_back(fmt::format("{},{},{},{:.6g},{:.6g},{:.4f},{:.4f}", key, hidden, rows, rate,
                                trate, trate > 0 ? rate / trate : 0.0, gflops / peak));
  }

  // Simulator alone.
  const int sim_steps = quick ? 40 : 200;
  double projected = 0;
  nlohmann::json sim = nlohmann::json::object();
  for (int nn : {3, 5, 10, 15, 20}) {
    const double steps_per_s = sim_rate(Env::kE3, nn, quick ? 2 : 6, sim_steps);
    const int hidden = nn <= 10 ? 512 : 1024;
    const MlpActor a = random_actor(3 * nn + 27, hidden, 3, 9);
    const double agent_rate = actor_rate(a, 25 * nn, t / 2);  // batch_envs = 25 episodes in flight
    // Worst case: every run lasts 400 steps. Seconds on one core for 5 envs x 150 runs x 400.
    const double env_steps = 5.0 * 150 * 400;
    const double cell = env_steps / steps_per_s + env_steps * nn / agent_rate;
    projected += cell;
    sim[std::to_string(nn)] = {{"sim_env_steps_per_s", steps_per_s},
                               {"actor_agent_steps_per_s_batch25", agent_rate},
                               {"table3_worst_case_s_one_core", cell}};
    std::printf(
        "E3 N=%2d: simulator %.0f env-steps/s, actor 3x%d %.3g agent-steps/s (25 envs in flight)"
        "; Table III column worst case %.0f s on one core\n",
        nn, steps_per_s, hidden, agent_rate, cell);
  }
  report["simulator_e3"] = sim;
  report["table3_projected_worst_case_s_one_core"] = projected;
  report["table3_projected_worst_case_s_two_jobs"] = projected / 2;
  std::printf(
      "Projected full Table III (5 N x 5 envs x 150 runs x 400 steps, no early stops): %.0f s on "
      "one core, "
      "%.0f s with --jobs 2\n",
      projected, projected / 2);
  if (!csv.empty()) {
    std::ofstream out(csv);
    for (const std::string& l : lines) out << l << "\n";
  }
  std::cout << report.dump(2) << std::endl;
  return 0;
}
