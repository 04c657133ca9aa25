// The `__metadata__` of a weights file (format, n_agents, activation, u_range, hidden_sizes,
// obs_layout, physics). The input is a JSON object; string values are taken as they are, any
// other value is stored as its JSON text (so the fuzzer edits obs_layout and physics as JSON,
// not as escaped strings). The target gives the metadata tensors that fit it when it can (input
// width from the layout's dimension for n_agents, the recorded hidden sizes), writes the
// safetensors file with formbench's writer and loads it with load_policy, as the CLI does; a
// loaded policy then drives a 3-step episode with its own physics, as `formbench eval` runs it.
#include <cstdlib>
#include <map>
#include <memory>

#include "formbench/policy/episode.h"
#include "formbench/policy/policy_file.h"
#include "formbench/policy/safetensors.h"
#include "fuzz_common.h"

namespace {

using nlohmann::json;
namespace fp = formbench::policy;

fp::Tensor tensor(std::vector<std::int64_t> shape) {
  fp::Tensor t;
  t.dtype = "F32";
  std::size_t count = 1;
  for (std::int64_t d : shape) count *= static_cast<std::size_t>(d);
  t.shape = std::move(shape);
  t.values.resize(count);
  for (std::size_t i = 0; i < count; ++i) t.values[i] = 0.01f * static_cast<float>(i % 7) - 0.03f;
  return t;
}

// Tensors for the metadata: the input width and hidden sizes are guessed from it (a layout or
// size the library refuses falls back to something small, which load_policy then refuses).
std::map<std::string, fp::Tensor> tensors_for(const std::map<std::string, std::string>& md) {
  long n = 3;
  if (md.count("n_agents")) n = std::strtol(md.at("n_agents").c_str(), nullptr, 10);
  if (n < 1 || n > 200) n = 3;
  long dim = 1;
  try {
    const fp::ObservationLayout layout =
        md.count("obs_layout")
            ? fp::ObservationLayout::from_json(json::parse(md.at("obs_layout")), "fuzz")
            : fp::ObservationLayout::paper();
    dim = layout.dimension(static_cast<int>(n));
  } catch (const std::exception&) {
  }
  std::vector<long> hidden = {8};
  try {
    if (md.count("hidden_sizes")) {
      const json h = json::parse(md.at("hidden_sizes"));
      hidden.clear();
      for (const json& v : h) hidden.push_back(v.is_number_integer() ? v.get<long>() : 1);
    }
  } catch (const std::exception&) {
    hidden = {8};
  }
  std::vector<long> widths = {dim};
  for (long h : hidden) widths.push_back(h);
  widths.push_back(4);
  long total = 0;
  for (std::size_t k = 0; k + 1 < widths.size(); ++k) {
    if (widths[k] < 1 || widths[k] > 4096 || widths[k + 1] < 1 || widths[k + 1] > 4096) return {};
    total += widths[k] * widths[k + 1];
  }
  if (total > 200000 || widths.size() > 10) return {};
  std::map<std::string, fp::Tensor> out;
  for (std::size_t k = 0; k + 1 < widths.size(); ++k) {
    out["layers." + std::to_string(k) + ".weight"] = tensor({widths[k + 1], widths[k]});
    out["layers." + std::to_string(k) + ".bias"] = tensor({widths[k + 1]});
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  json j;
  try {
    j = json::parse(data, data + size);
  } catch (const json::exception&) {
    return 0;  // not a metadata object: nothing of formbench's to test
  }
  if (!j.is_object()) return 0;
  fp::SafetensorsFile file;
  for (const auto& [k, v] : j.items())
    file.metadata[k] = v.is_string() ? v.get<std::string>() : v.dump();
  file.tensors = tensors_for(file.metadata);
  const std::string bytes = fp::serialize_safetensors(file);
  const std::string path = formbench::fuzz::write_input(
      reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), "weights.safetensors");
  formbench::fuzz::expect_clean([&] {
    auto policy = std::make_shared<const fp::LoadedPolicy>(fp::load_policy(path));
    const int n = policy->meta.n_agents;
    if (n > 10) return;
    fp::ActorController controller(policy, "policy:fuzz", /*stochastic=*/true);
    fp::EpisodeSettings settings;
    settings.physics = policy->meta.physics;
    settings.max_steps = 3;
    static std::map<int, formbench::Scene> scenes;  // one E3 scene per team size, made once
    if (!scenes.count(n)) scenes[n] = formbench::generate_scene(formbench::Env::kE3, n, 1);
    fp::run_episode(scenes[n], controller, settings);
  });
  return 0;
}
