// The MAPPO actor of SPEC §5 (paper §III-G): BenchMARL/TorchRL's shared-parameter MultiAgentMLP
// `obs -> hidden... -> 2A` with ReLU or Tanh between layers, whose first A outputs are the
// TanhNormal's loc and last A outputs its pre-softplus scale. Inference only, float32, batched:
// one call evaluates every agent of every environment in flight as one matrix product per layer.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "formbench/lib/random.h"

namespace formbench::policy {

enum class Activation { kReLU, kTanh };

// "relu" or "tanh" (case-insensitive); throws InputError naming source otherwise.
Activation parse_activation(const std::string& name, const std::string& source);
std::string activation_name(Activation a);

// One affine layer y = W x + b with W stored row-major as [out, in], PyTorch's nn.Linear layout.
struct LinearLayer {
  int in = 0;
  int out = 0;
  std::vector<float> weight;  // out * in, row-major
  std::vector<float> bias;    // out
};

class MlpActor {
 public:
  // Takes the layers in order; the activation is applied after every layer but the last.
  // Throws InputError when consecutive sizes do not chain, a layer is empty, the weight or bias
  // sizes disagree with in/out, or the last layer's width is odd (it must be 2A).
  MlpActor(std::vector<LinearLayer> layers, Activation activation);
  ~MlpActor();
  MlpActor(MlpActor&&) noexcept;
  MlpActor& operator=(MlpActor&&) noexcept;
  MlpActor(const MlpActor&);

  int input_dim() const;
  int output_dim() const;
  int action_dim() const { return output_dim() / 2; }
  Activation activation() const { return activation_; }
  const std::vector<LinearLayer>& layers() const { return layers_; }
  std::vector<int> hidden_sizes() const;

  // Raw network outputs: obs is batch x input_dim row-major, out receives batch x output_dim
  // row-major. Each row depends only on its own input row, whatever the batch.
  void forward(const float* obs, int batch, float* out) const;

  // Deterministic actions u_range * tanh(loc) (the TanhNormal's mode as BenchMARL evaluates it),
  // batch x action_dim row-major.
  void act(const float* obs, int batch, double u_range, float* actions) const;

  // Stochastic actions u_range * tanh(loc + scale * z), z ~ N(0, 1) drawn from rngs[row]
  // (one generator per row, so a row's draws do not depend on the batch), with
  // scale = softplus(x + log(expm1(0.99))) + 0.01 (TorchRL's biased_softplus_1.0).
  void sample(const float* obs, int batch, double u_range, const std::vector<Rng*>& rngs,
              float* actions) const;

 private:
  struct Kernel;  // Eigen matrices, private to the compute translation unit
  std::vector<LinearLayer> layers_;
  Activation activation_;
  std::unique_ptr<Kernel> kernel_;
};

}  // namespace formbench::policy
