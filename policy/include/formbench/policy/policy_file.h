// Policy weights files (SPEC §5): safetensors with tensors `layers.{k}.weight` ([out, in]) and
// `layers.{k}.bias` ([out]), and a `__metadata__` map that records what the actor needs to run
// as it was trained: team size, activation, u_range, hidden sizes, the observation layout and
// the physics constants. tools/export_policy.py writes these files from BenchMARL checkpoints.
#pragma once

#include <string>
#include <vector>

#include "formbench/policy/actor.h"
#include "formbench/policy/observation.h"
#include "formbench/policy/safetensors.h"
#include "formbench/policy/world.h"

namespace formbench::policy {

// The metadata keys, each value a string (safetensors allows nothing else): "format"
// ("formbench-policy/1"), "n_agents", "activation", "u_range", "hidden_sizes" (a JSON array),
// "obs_layout" (ObservationLayout JSON, default the paper's), "physics" (PhysicsSettings JSON,
// default VMAS's).
struct PolicyMetadata {
  int n_agents = 0;
  Activation activation = Activation::kReLU;
  double u_range = 1.0;
  std::vector<int> hidden_sizes;
  ObservationLayout layout = ObservationLayout::paper();
  PhysicsSettings physics{};
};

struct LoadedPolicy {
  MlpActor actor;
  PolicyMetadata meta;
};

// Builds the actor from a parsed file and checks it against its metadata: tensors named
// layers.0 .. layers.{L-1} with nothing else, 2-D weights and 1-D biases that chain, hidden sizes
// as recorded, the first layer's input width equal to the layout's dimension for n_agents, and
// an output of width 4 (loc and scale of (v, omega)). Problems throw InputError naming source and
// the tensor or metadata key.
LoadedPolicy policy_from_safetensors(const SafetensorsFile& file, const std::string& source);
// Reads a weights file (read_safetensors + policy_from_safetensors).
LoadedPolicy load_policy(const std::string& path);
// The file for an actor and its metadata (hidden sizes taken from the actor).
SafetensorsFile policy_to_safetensors(const MlpActor& actor, const PolicyMetadata& meta);

}  // namespace formbench::policy
