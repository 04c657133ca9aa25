// The actor's arithmetic. This translation unit is the only one of formbench that uses Eigen in
// float32, and the build may compile it alone for the host's vector instructions (AVX2/AVX-512
// with FMA), which is what lets a single-threaded Eigen GEMM keep pace with PyTorch's MKL/oneDNN
// kernels. EIGEN_MAX_ALIGN_BYTES is pinned to 16 for this file (see policy/CMakeLists.txt) so its
// heap allocations follow the same convention as every other translation unit.
#include "formbench/policy/actor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "formbench/lib/error.h"

namespace formbench::policy {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct MlpActor::Kernel {
  std::vector<RowMatrix> weights_t;  // [in, out] per layer, so that Y = X * W^T is X * weights_t
  std::vector<Eigen::RowVectorXf> biases;
};

Activation parse_activation(const std::string& name, const std::string& source) {
  std::string s = name;
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "relu") return Activation::kReLU;
  if (s == "tanh") return Activation::kTanh;
  throw InputError(source + ": unknown activation '" + name + "' (expected relu or tanh)");
}

std::string activation_name(Activation a) { return a == Activation::kReLU ? "relu" : "tanh"; }

MlpActor::MlpActor(std::vector<LinearLayer> layers, Activation activation)
    : layers_(std::move(layers)), activation_(activation), kernel_(std::make_unique<Kernel>()) {
  require(!layers_.empty(), "actor has no layers");
  for (size_t k = 0; k < layers_.size(); ++k) {
    const LinearLayer& l = layers_[k];
    const std::string name = "layers." + std::to_string(k);
    require(l.in > 0 && l.out > 0, name + ": empty layer");
    require(l.weight.size() == static_cast<size_t>(l.in) * static_cast<size_t>(l.out),
            name + ".weight: size does not match [out, in]");
    require(l.bias.size() == static_cast<size_t>(l.out), name + ".bias: size does not match out");
    if (k > 0)
      require(l.in == layers_[k - 1].out, name + ".weight: input width " + std::to_string(l.in) +
                                              " does not match the previous layer's output " +
                                              std::to_string(layers_[k - 1].out));
    for (float w : l.weight) require(std::isfinite(w), name + ".weight: non-finite value");
    for (float b : l.bias) require(std::isfinite(b), name + ".bias: non-finite value");
    kernel_->weights_t.push_back(
        Eigen::Map<const RowMatrix>(l.weight.data(), l.out, l.in).transpose());
    kernel_->biases.push_back(Eigen::Map<const Eigen::RowVectorXf>(l.bias.data(), l.out));
  }
  require(layers_.back().out % 2 == 0, "layers." + std::to_string(layers_.size() - 1) +
                                           ": output width must be 2A (loc and scale), got " +
                                           std::to_string(layers_.back().out));
}

MlpActor::~MlpActor() = default;
MlpActor::MlpActor(MlpActor&&) noexcept = default;
MlpActor& MlpActor::operator=(MlpActor&&) noexcept = default;
MlpActor::MlpActor(const MlpActor& o)
    : layers_(o.layers_),
      activation_(o.activation_),
      kernel_(std::make_unique<Kernel>(*o.kernel_)) {}

int MlpActor::input_dim() const { return layers_.front().in; }
int MlpActor::output_dim() const { return layers_.back().out; }
std::vector<int> MlpActor::hidden_sizes() const {
  std::vector<int> h;
  for (size_t k = 0; k + 1 < layers_.size(); ++k) h.push_back(layers_[k].out);
  return h;
}

void MlpActor::forward(const float* obs, int batch, float* out) const {
  if (batch <= 0) return;
  // Two ping-pong buffers reused across layers; thread_local so concurrent callers (one per
  // evaluation job) never share them and a call allocates only when the batch grows.
  thread_local RowMatrix a, b;
  Eigen::Map<const RowMatrix> x(obs, batch, input_dim());
  const size_t n = kernel_->weights_t.size();
  const RowMatrix* in = nullptr;
  for (size_t k = 0; k < n; ++k) {
    RowMatrix& y = (k % 2 == 0) ? a : b;
    y.resize(batch, layers_[k].out);
    if (k == 0) {
      y.noalias() = x * kernel_->weights_t[k];
    } else {
      y.noalias() = *in * kernel_->weights_t[k];
    }
    y.rowwise() += kernel_->biases[k];
    if (k + 1 < n) {
      if (activation_ == Activation::kReLU) {
        y = y.cwiseMax(0.0f);
      } else {
        y = y.array().tanh().matrix();
      }
    }
    in = &y;
  }
  Eigen::Map<RowMatrix>(out, batch, output_dim()) = *in;
}

void MlpActor::act(const float* obs, int batch, double u_range, float* actions) const {
  const int o = output_dim(), na = action_dim();
  std::vector<float> raw(static_cast<size_t>(batch) * static_cast<size_t>(o));
  forward(obs, batch, raw.data());
  for (int r = 0; r < batch; ++r)
    for (int c = 0; c < na; ++c)
      actions[r * na + c] =
          static_cast<float>(u_range * std::tanh(raw[static_cast<size_t>(r * o + c)]));
}

void MlpActor::sample(const float* obs, int batch, double u_range, const std::vector<Rng*>& rngs,
                      float* actions) const {
  require(rngs.size() >= static_cast<size_t>(batch), "sample: one generator per row is needed");
  const int o = output_dim(), na = action_dim();
  std::vector<float> raw(static_cast<size_t>(batch) * static_cast<size_t>(o));
  forward(obs, batch, raw.data());
  const double bias = std::log(std::expm1(0.99));
  for (int r = 0; r < batch; ++r) {
    for (int c = 0; c < na; ++c) {
      const double loc = raw[static_cast<size_t>(r * o + c)];
      const double x = raw[static_cast<size_t>(r * o + na + c)] + bias;
      // Numerically stable softplus.
      const double scale = (x > 20 ? x : std::log1p(std::exp(x))) + 0.01;
      actions[r * na + c] = static_cast<float>(
          u_range * std::tanh(loc + scale * rngs[static_cast<size_t>(r)]->normal()));
    }
  }
}

}  // namespace formbench::policy
