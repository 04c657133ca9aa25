// MAPPO's arithmetic over Eigen (see ppo.h). Like actor.cc this translation unit may be built for
// the host's vector instructions with EIGEN_MAX_ALIGN_BYTES pinned to 16 (policy/CMakeLists.txt);
// no Eigen type leaves it.
#include "formbench/policy/ppo.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "formbench/lib/error.h"

namespace formbench::policy {

namespace {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using RowVec = Eigen::Matrix<T, 1, Eigen::Dynamic>;

// Forward pass keeping every layer's output (after ReLU for hidden layers), h[k] for layer k.
template <class T>
void forward_keep(const MlpShape& s, const T* p, const T* x, int rows, std::vector<Mat<T>>& h) {
  const int L = s.layers();
  h.resize(static_cast<size_t>(L));
  for (int k = 0; k < L; ++k) {
    const int in = s.sizes[static_cast<size_t>(k)], out = s.sizes[static_cast<size_t>(k) + 1];
    const T* w = p + s.weight_offset(k);
    Eigen::Map<const Mat<T>> W(w, out, in);
    Eigen::Map<const RowVec<T>> b(w + static_cast<std::int64_t>(out) * in, out);
    Mat<T>& y = h[static_cast<size_t>(k)];
    y.resize(rows, out);
    if (k == 0) {
      y.noalias() = Eigen::Map<const Mat<T>>(x, rows, in) * W.transpose();
    } else {
      y.noalias() = h[static_cast<size_t>(k) - 1] * W.transpose();
    }
    y.rowwise() += b;
    if (k + 1 < L) y = y.cwiseMax(T(0));
  }
}

// Backward pass: d holds dLoss/dOutput of the last layer on entry (and is consumed; prev is
// scratch); gradients of every weight and bias are added to g (flat, as the parameters).
template <class T>
void backward_acc(const MlpShape& s, const T* p, const T* x, int rows, const std::vector<Mat<T>>& h,
                  Mat<T>& d, Mat<T>& prev, T* g) {
  for (int k = s.layers() - 1; k >= 0; --k) {
    const int in = s.sizes[static_cast<size_t>(k)], out = s.sizes[static_cast<size_t>(k) + 1];
    const std::int64_t off = s.weight_offset(k);
    Eigen::Map<const Mat<T>> W(p + off, out, in);
    Eigen::Map<Mat<T>> gW(g + off, out, in);
    Eigen::Map<RowVec<T>> gb(g + off + static_cast<std::int64_t>(out) * in, out);
    if (k == 0) {
      gW.noalias() += d.transpose() * Eigen::Map<const Mat<T>>(x, rows, in);
    } else {
      gW.noalias() += d.transpose() * h[static_cast<size_t>(k) - 1];
    }
    gb += d.colwise().sum();
    if (k > 0) {
      prev.resize(rows, in);
      prev.noalias() = d * W;
      // ReLU's derivative: 1 where the layer's output was positive (PyTorch's threshold_backward).
      prev = (h[static_cast<size_t>(k) - 1].array() > T(0)).select(prev, T(0));
      d.swap(prev);
    }
  }
}

template <class T>
T softplus(T x) {
  // PyTorch's softplus (beta 1, threshold 20).
  return x > T(20) ? x : std::log1p(std::exp(x));
}
template <class T>
T sigmoid(T x) {
  return T(1) / (T(1) + std::exp(-x));
}
// The tanh transform's log|det J| at x: 2 (log 2 - x - softplus(-2 x)).
template <class T>
T tanh_log_det(T x) {
  return T(2) * (T(M_LN2) - x - softplus(T(-2) * x));
}

const double kScaleBias = std::log(std::expm1(0.99));

}  // namespace

std::int64_t MlpShape::param_count() const { return weight_offset(layers()); }

std::int64_t MlpShape::weight_offset(int k) const {
  std::int64_t off = 0;
  for (int j = 0; j < k; ++j)
    off += static_cast<std::int64_t>(sizes[static_cast<size_t>(j)] + 1) *
           sizes[static_cast<size_t>(j) + 1];
  return off;
}

void init_mlp(const MlpShape& shape, Rng& rng, float* params) {
  for (int k = 0; k < shape.layers(); ++k) {
    const int in = shape.sizes[static_cast<size_t>(k)],
              out = shape.sizes[static_cast<size_t>(k) + 1];
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    float* w = params + shape.weight_offset(k);
    const std::int64_t count = static_cast<std::int64_t>(out) * in + out;
    for (std::int64_t i = 0; i < count; ++i) w[i] = static_cast<float>(rng.uniform(-bound, bound));
  }
}

template <class T>
void mlp_forward(const MlpShape& shape, const T* params, const T* x, int rows, T* y) {
  std::vector<Mat<T>> h;
  forward_keep(shape, params, x, rows, h);
  Eigen::Map<Mat<T>>(y, rows, shape.sizes.back()) = h.back();
}

PpoLossTerms& PpoLossTerms::operator+=(const PpoLossTerms& o) {
  loss_objective += o.loss_objective;
  loss_entropy += o.loss_entropy;
  loss_critic += o.loss_critic;
  entropy += o.entropy;
  clip_fraction += o.clip_fraction;
  return *this;
}

double tanh_normal_scale(double scale_raw) { return softplus(scale_raw + kScaleBias) + 0.01; }

double tanh_normal_log_prob(const float* raw, int a, const float* x, double u_range) {
  double lp = 0;
  for (int c = 0; c < a; ++c) {
    const double loc = raw[c], s = tanh_normal_scale(raw[a + c]), xc = x[c];
    const double z = (xc - loc) / s;
    lp += -0.5 * z * z - std::log(s) - 0.5 * std::log(2 * M_PI) - tanh_log_det(xc) -
          std::log(u_range);
  }
  return lp;
}

template <class T>
struct PpoWorkspace<T>::Impl {
  std::vector<Mat<T>> h, hc;  // activations of the actor and the critic
  Mat<T> d, dv, prev;         // back-propagated gradients
};
template <class T>
PpoWorkspace<T>::PpoWorkspace() : impl_(std::make_unique<Impl>()) {}
template <class T>
PpoWorkspace<T>::~PpoWorkspace() = default;
template <class T>
PpoWorkspace<T>::PpoWorkspace(PpoWorkspace&&) noexcept = default;
template <class T>
PpoWorkspace<T>& PpoWorkspace<T>::operator=(PpoWorkspace&&) noexcept = default;

template <class T>
PpoLossTerms ppo_loss_grad(const MlpShape& actor, const T* actor_params, const MlpShape& critic,
                           const T* critic_params, const PpoChunk<T>& ch, int minibatch_env_steps,
                           const PpoCoefficients& c, T* actor_grad, T* critic_grad,
                           PpoWorkspace<T>* workspace) {
  PpoWorkspace<T> local;
  typename PpoWorkspace<T>::Impl& ws = workspace ? workspace->impl() : local.impl();
  const int n = ch.n, rows = ch.env_steps * n, obs_dim = actor.sizes.front();
  const int a = actor.sizes.back() / 2;
  require(actor.sizes.back() == 2 * a && critic.sizes.front() == n * obs_dim &&
              critic.sizes.back() == n,
          "ppo_loss_grad: actor/critic shapes do not match the chunk");
  const T inv_rows = T(1) / (T(minibatch_env_steps) * T(n));
  const T lo = T(std::log1p(-c.clip_epsilon)), hi = T(std::log1p(c.clip_epsilon));
  const T log_norm = T(0.5 * std::log(2 * M_PI) + std::log(c.u_range));
  const T bias = T(kScaleBias), ent_coef = T(c.entropy_coef);
  PpoLossTerms terms;

  // Actor: clipped surrogate and the Monte-Carlo entropy estimate (one reparameterised sample).
  std::vector<Mat<T>>& h = ws.h;
  forward_keep(actor, actor_params, ch.obs, rows, h);
  const Mat<T>& out = h.back();
  Mat<T>& d = ws.d;
  d.resize(rows, 2 * a);
  double objective = 0, entropy = 0, clipped = 0;
  for (int r = 0; r < rows; ++r) {
    T lp = 0, lpe = 0;
    for (int k = 0; k < a; ++k) {
      const T loc = out(r, k), z = out(r, a + k) + bias;
      const T s = softplus(z) + T(0.01);
      const T x = ch.pre_tanh[r * a + k], xi = ch.entropy_noise[r * a + k];
      const T u = (x - loc) / s;
      lp += -T(0.5) * u * u - std::log(s) - log_norm - tanh_log_det(x);
      const T xe = loc + s * xi;
      lpe += -T(0.5) * xi * xi - std::log(s) - log_norm - tanh_log_det(xe);
    }
    const T lw = lp - ch.log_prob_old[r];
    const T adv = ch.advantage[r];
    const T ratio = std::exp(lw);
    const T lw_clip = std::min(std::max(lw, lo), hi);
    const T gain1 = ratio * adv, gain2 = std::exp(lw_clip) * adv;
    T g_lp;  // dLoss/dlp
    if (gain1 <= gain2) {
      objective -= static_cast<double>(gain1);
      g_lp = -adv * ratio * inv_rows;
    } else {
      objective -= static_cast<double>(gain2);
      g_lp = (lw >= lo && lw <= hi) ? -adv * ratio * inv_rows : T(0);
    }
    if (lw < lo || lw > hi) clipped += 1;
    entropy -= static_cast<double>(lpe);
    const T g_lpe = ent_coef * inv_rows;  // loss_entropy = coef * mean(log p(sample))
    for (int k = 0; k < a; ++k) {
      const T loc = out(r, k), z = out(r, a + k) + bias;
      const T s = softplus(z) + T(0.01);
      const T x = ch.pre_tanh[r * a + k], xi = ch.entropy_noise[r * a + k];
      const T xe = loc + s * xi;
      const T te = std::tanh(xe);
      // d lp / d loc, d lp / d s for the stored sample; the entropy sample moves with loc and s.
      const T dlp_dloc = (x - loc) / (s * s);
      const T dlp_ds = (x - loc) * (x - loc) / (s * s * s) - T(1) / s;
      const T dlpe_dloc = T(2) * te;
      const T dlpe_ds = -T(1) / s + T(2) * te * xi;
      d(r, k) = g_lp * dlp_dloc + g_lpe * dlpe_dloc;
      d(r, a + k) = (g_lp * dlp_ds + g_lpe * dlpe_ds) * sigmoid(z);
    }
  }
  const double inv = static_cast<double>(inv_rows);
  terms.loss_objective = objective * inv;
  terms.entropy = entropy * inv;
  terms.loss_entropy = -c.entropy_coef * terms.entropy;
  terms.clip_fraction = clipped * inv;
  backward_acc(actor, actor_params, ch.obs, rows, h, d, ws.prev, actor_grad);

  // Critic: l2 loss against the value targets (BenchMARL MAPPO's loss_critic_type "l2").
  std::vector<Mat<T>>& hc = ws.hc;
  forward_keep(critic, critic_params, ch.obs, ch.env_steps, hc);
  const Mat<T>& v = hc.back();
  Mat<T>& dv = ws.dv;
  dv.resize(ch.env_steps, n);
  double critic_sum = 0;
  const T two_coef = T(2 * c.critic_coef) * inv_rows;
  for (int e = 0; e < ch.env_steps; ++e)
    for (int i = 0; i < n; ++i) {
      const T diff = v(e, i) - ch.value_target[e * n + i];
      critic_sum += static_cast<double>(diff) * static_cast<double>(diff);
      dv(e, i) = two_coef * diff;
    }
  terms.loss_critic = c.critic_coef * critic_sum * inv;
  backward_acc(critic, critic_params, ch.obs, ch.env_steps, hc, dv, ws.prev, critic_grad);
  return terms;
}

void gae(int steps, int lanes, const float* rewards, const float* values, const float* next_values,
         bool terminal_at_end, double gamma, double lambda, float* advantage, float* value_target) {
  for (int l = 0; l < lanes; ++l) {
    double acc = 0;
    for (int t = steps - 1; t >= 0; --t) {
      const size_t k = static_cast<size_t>(t) * static_cast<size_t>(lanes) + static_cast<size_t>(l);
      const bool last = t == steps - 1;
      double next_v =
          last ? (terminal_at_end ? 0.0 : next_values[l]) : values[k + static_cast<size_t>(lanes)];
      const double delta = rewards[k] + gamma * next_v - values[k];
      acc = delta + (last ? 0.0 : gamma * lambda * acc);
      advantage[k] = static_cast<float>(acc);
      value_target[k] = static_cast<float>(acc + values[k]);
    }
  }
}

void normalize_advantages(int env_steps, int n, const float* adv, float* out) {
  for (int i = 0; i < n; ++i) {
    double mean = 0;
    for (int e = 0; e < env_steps; ++e) mean += adv[e * n + i];
    mean /= env_steps;
    double var = 0;
    for (int e = 0; e < env_steps; ++e) {
      const double dlt = adv[e * n + i] - mean;
      var += dlt * dlt;
    }
    const double sd = env_steps > 1 ? std::sqrt(var / (env_steps - 1)) : 0.0;
    const double scale = std::max(sd, 1e-6);
    for (int e = 0; e < env_steps; ++e)
      out[e * n + i] = static_cast<float>((adv[e * n + i] - mean) / scale);
  }
}

template <class T>
double clip_grad_norm(T* grad, std::int64_t count, double max_norm) {
  double sq = 0;
  for (std::int64_t i = 0; i < count; ++i) sq += static_cast<double>(grad[i]) * grad[i];
  const double norm = std::sqrt(sq);
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1) {
    const T cf = static_cast<T>(coef);
    for (std::int64_t i = 0; i < count; ++i) grad[i] *= cf;
  }
  return norm;
}

void adam_step(const AdamSettings& s, AdamState& st, float* params, const float* grad,
               std::int64_t count) {
  if (st.m.size() != static_cast<size_t>(count)) {
    st.m.assign(static_cast<size_t>(count), 0.0f);
    st.v.assign(static_cast<size_t>(count), 0.0f);
  }
  ++st.step;
  const double bc1 = 1 - std::pow(s.beta1, static_cast<double>(st.step));
  const double bc2 = 1 - std::pow(s.beta2, static_cast<double>(st.step));
  const float step_size = static_cast<float>(s.lr / bc1);
  const float bc2_sqrt = static_cast<float>(std::sqrt(bc2));
  const float b1 = static_cast<float>(s.beta1), b2 = static_cast<float>(s.beta2);
  const float one_b1 = static_cast<float>(1 - s.beta1), one_b2 = static_cast<float>(1 - s.beta2);
  const float eps = static_cast<float>(s.eps);
  for (std::int64_t i = 0; i < count; ++i) {
    const size_t k = static_cast<size_t>(i);
    const float g = grad[i];
    st.m[k] = st.m[k] * b1 + one_b1 * g;
    st.v[k] = st.v[k] * b2 + one_b2 * (g * g);
    const float denom = std::sqrt(st.v[k]) / bc2_sqrt + eps;
    params[i] = params[i] - step_size * (st.m[k] / denom);
  }
}

double measure_gemm_peak(int size, int reps, int threads) {
  threads = std::max(1, threads);
  std::vector<Mat<float>> A(static_cast<size_t>(threads)), B(A.size()), C(A.size());
  for (size_t t = 0; t < A.size(); ++t) {
    A[t] = Mat<float>::Random(size, size);
    B[t] = Mat<float>::Random(size, size);
    C[t].resize(size, size);
    C[t].noalias() = A[t] * B[t];  // warm-up
  }
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (size_t t = 1; t < A.size(); ++t)
      pool.emplace_back([&, t] { C[t].noalias() = A[t] * B[t]; });
    C[0].noalias() = A[0] * B[0];
    for (std::thread& th : pool) th.join();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  volatile float sink = C[0](0, 0);
  (void)sink;
  return 2.0 * threads * size * static_cast<double>(size) * size / best / 1e9;
}

template void mlp_forward<float>(const MlpShape&, const float*, const float*, int, float*);
template void mlp_forward<double>(const MlpShape&, const double*, const double*, int, double*);
template class PpoWorkspace<float>;
template class PpoWorkspace<double>;
template PpoLossTerms ppo_loss_grad<float>(const MlpShape&, const float*, const MlpShape&,
                                           const float*, const PpoChunk<float>&, int,
                                           const PpoCoefficients&, float*, float*,
                                           PpoWorkspace<float>*);
template PpoLossTerms ppo_loss_grad<double>(const MlpShape&, const double*, const MlpShape&,
                                            const double*, const PpoChunk<double>&, int,
                                            const PpoCoefficients&, double*, double*,
                                            PpoWorkspace<double>*);
template double clip_grad_norm<float>(float*, std::int64_t, double);
template double clip_grad_norm<double>(double*, std::int64_t, double);

}  // namespace formbench::policy
