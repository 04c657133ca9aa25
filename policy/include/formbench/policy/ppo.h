// The arithmetic of MAPPO training (paper §III-G, §IV-B; SPEC §8): multi-layer perceptrons with
// hand-written backward passes over Eigen, the clipped-surrogate PPO loss of TorchRL's
// ClipPPOLoss for the runner's TanhNormal actor and a centralised critic, generalised advantage
// estimation, per-robot advantage normalisation, global-norm gradient clipping and Adam as
// torch.optim.Adam computes it. Everything is templated on the scalar (float for training,
// double for the gradient checks against PyTorch) and takes raw row-major arrays, so no Eigen type
// crosses this interface (the compute translation unit is built for the host's SIMD width).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "formbench/lib/random.h"

namespace formbench::policy {

// Widths of an MLP: sizes[0] inputs, sizes.back() outputs, ReLU after every layer but the last.
// Parameters are stored flat, layer by layer, each as weight [out, in] row-major (PyTorch's
// nn.Linear layout) followed by bias [out].
struct MlpShape {
  std::vector<int> sizes;
  int layers() const { return static_cast<int>(sizes.size()) - 1; }
  std::int64_t param_count() const;
  // Offset of layer k's weight in the flat vector (its bias follows the weight).
  std::int64_t weight_offset(int k) const;
};

// PyTorch's default nn.Linear initialisation (kaiming_uniform with a = sqrt(5)): weights and
// biases uniform in [-1/sqrt(in), 1/sqrt(in)], drawn from rng layer by layer, weights then bias.
void init_mlp(const MlpShape& shape, Rng& rng, float* params);

// y = MLP(x) for rows inputs (row-major [rows, sizes[0]] -> [rows, sizes.back()]).
template <class T>
void mlp_forward(const MlpShape& shape, const T* params, const T* x, int rows, T* y);

// The loss constants (the paper's table; TorchRL's defaults where it is silent).
struct PpoCoefficients {
  double clip_epsilon = 0.2;
  double entropy_coef = 4e-3;
  double critic_coef = 1.0;  // BenchMARL MAPPO's critic_coef
  double u_range = 1.0;      // TanhNormal bounds [-u_range, u_range]
};

// One chunk of a minibatch: env_steps environment steps of n agents each. Rows of the actor's
// input are (env step, agent); the critic reads the same memory as [env_steps, n * obs_dim] (the
// concatenated observations of all agents, in agent order).
template <class T>
struct PpoChunk {
  int env_steps = 0;
  int n = 0;
  const T* obs = nullptr;           // [env_steps * n, obs_dim]
  const T* pre_tanh = nullptr;      // [env_steps * n, A]: the Gaussian sample x, action = u tanh(x)
  const T* log_prob_old = nullptr;  // [env_steps * n]: the behaviour policy's log-probability
  const T* advantage = nullptr;     // [env_steps * n]: normalised advantages
  const T* value_target = nullptr;  // [env_steps * n]: GAE's value target (advantage + value)
  const T* entropy_noise =
      nullptr;  // [env_steps * n, A]: standard normals of the MC entropy sample
};

// The loss terms of TorchRL's ClipPPOLoss (means over the whole minibatch; a chunk contributes its
// share, so the terms and gradients of the chunks add up to those of the minibatch).
struct PpoLossTerms {
  double loss_objective = 0;  // -mean(min(r A, clip(r, 1 - eps, 1 + eps) A))
  double loss_entropy = 0;    // -entropy_coef * mean(entropy estimate)
  double loss_critic = 0;     // critic_coef * mean((V - target)^2)
  double entropy = 0;         // mean entropy estimate
  double clip_fraction = 0;   // share of samples with |r - 1| > eps
  double total() const { return loss_objective + loss_entropy + loss_critic; }
  PpoLossTerms& operator+=(const PpoLossTerms& o);
};

// Scratch memory of ppo_loss_grad (every layer's activations and back-propagated gradients),
// kept between calls so that a training run allocates it once, not per minibatch: the
// activations of a paper-size minibatch are tens of MB, and allocating and freeing them at every
// call cost as much system time (page faults) as the GEMMs took. One workspace per concurrent
// caller; its contents never influence results. Opaque, so no Eigen type crosses this header.
template <class T>
class PpoWorkspace {
 public:
  PpoWorkspace();
  ~PpoWorkspace();
  PpoWorkspace(PpoWorkspace&&) noexcept;
  PpoWorkspace& operator=(PpoWorkspace&&) noexcept;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Loss terms of a chunk and their gradients, added to actor_grad / critic_grad (flat, as the
// parameters). minibatch_env_steps is the env-step count of the whole minibatch the chunk belongs
// to (the normaliser of the means). `workspace` (optional) is reused scratch memory.
template <class T>
PpoLossTerms ppo_loss_grad(const MlpShape& actor, const T* actor_params, const MlpShape& critic,
                           const T* critic_params, const PpoChunk<T>& chunk,
                           int minibatch_env_steps, const PpoCoefficients& c, T* actor_grad,
                           T* critic_grad, PpoWorkspace<T>* workspace = nullptr);

// TorchRL's TanhNormal log-probability of u tanh(x) for loc and pre-softplus scale (the actor's
// raw outputs), summed over the A action dimensions:
// sum_d log N(x_d; loc_d, s_d) - 2 (log 2 - x_d - softplus(-2 x_d)) - log u,
// s = softplus(scale_raw + log(expm1(0.99))) + 0.01 (biased_softplus_1.0).
double tanh_normal_log_prob(const float* raw, int a, const float* x, double u_range);
// The TanhNormal scale of a raw output.
double tanh_normal_scale(double scale_raw);

// Generalised advantage estimation (TorchRL's GAE) over a [steps, lanes] batch stepped in time:
// delta_t = r_t + gamma V_{t+1} (1 - terminated_t) - V_t and A_t = delta_t + gamma lambda
// (1 - done_t) A_{t+1}, where V_{t+1} is values[t+1] inside the batch and next_values (one per
// lane) after the last step. Done/terminated flags are per step (all lanes alike): done at the
// last step only, terminated there when `terminal_at_end`. Writes advantage and value target
// (advantage + value).
void gae(int steps, int lanes, const float* rewards, const float* values, const float* next_values,
         bool terminal_at_end, double gamma, double lambda, float* advantage, float* value_target);

// Per-robot standardisation of a minibatch's advantages (TorchRL's normalize_advantage with the
// agent dimension excluded): for each agent i over the env_steps rows, (A - mean) / max(std, 1e-6)
// with the unbiased std. adv is [env_steps, n]; out likewise.
void normalize_advantages(int env_steps, int n, const float* adv, float* out);

// torch.nn.utils.clip_grad_norm_: the l2 norm of all gradients and, when it exceeds max_norm, a
// scaling of every gradient by max_norm / (norm + 1e-6). Returns the norm before clipping.
template <class T>
double clip_grad_norm(T* grad, std::int64_t count, double max_norm);

// torch.optim.Adam (single-tensor, no weight decay, no amsgrad).
struct AdamSettings {
  double lr = 9e-5;
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
};
struct AdamState {
  std::int64_t step = 0;
  std::vector<float> m, v;
};
void adam_step(const AdamSettings& s, AdamState& state, float* params, const float* grad,
               std::int64_t count);

// The best of `reps` timings of a square float GEMM of size `size` (C = A B), in GFLOP/s, run by
// `threads` threads at once (each its own product, as the training's chunks are): the machine's
// measured aggregate peak for the benchmark.
double measure_gemm_peak(int size, int reps, int threads = 1);

}  // namespace formbench::policy
