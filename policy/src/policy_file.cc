#include "formbench/policy/policy_file.h"

#include <cmath>

#include "formbench/lib/error.h"

namespace formbench::policy {
namespace {

nlohmann::json parse_meta_json(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + " is not valid JSON");
  }
}

}  // namespace

LoadedPolicy policy_from_safetensors(const SafetensorsFile& file, const std::string& source) {
  const auto& md = file.metadata;
  const auto meta_key = [&](const std::string& k) -> const std::string& {
    auto it = md.find(k);
    require(it != md.end(), source + ": __metadata__ lacks '" + k + "'");
    return it->second;
  };
  PolicyMetadata meta;
  if (md.count("format"))
    require(md.at("format") == "formbench-policy/1",
            source + ": __metadata__ format '" + md.at("format") + "' is not formbench-policy/1");
  {
    const std::string& s = meta_key("n_agents");
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    require(end && *end == '\0' && !s.empty() && v >= 1 && v <= 200,
            source + ": __metadata__ n_agents '" + s + "' is not an integer in [1, 200]");
    meta.n_agents = static_cast<int>(v);
  }
  meta.activation = md.count("activation") ? parse_activation(md.at("activation"),
                                                              source + ": __metadata__ activation")
                                           : Activation::kReLU;
  if (md.count("u_range")) {
    const std::string& s = md.at("u_range");
    char* end = nullptr;
    meta.u_range = std::strtod(s.c_str(), &end);
    require(end && *end == '\0' && !s.empty() && std::isfinite(meta.u_range) && meta.u_range > 0 &&
                meta.u_range <= kMaxActionRange,
            source + ": __metadata__ u_range '" + s + "' is not a number in (0, " +
                nlohmann::json(kMaxActionRange).dump() + "]");
  }
  if (md.count("obs_layout"))
    meta.layout = ObservationLayout::from_json(
        parse_meta_json(md.at("obs_layout"), source + ": __metadata__ obs_layout"),
        source + ": __metadata__");
  if (md.count("physics"))
    meta.physics =
        physics_from_json(parse_meta_json(md.at("physics"), source + ": __metadata__ physics"),
                          source + ": __metadata__");
  meta.physics.u_range = meta.u_range;

  // Tensors: layers.0 .. layers.{L-1}, nothing else.
  size_t count = 0;
  while (file.tensors.count("layers." + std::to_string(count) + ".weight")) ++count;
  require(count >= 1, source + ": tensor 'layers.0.weight' is missing");
  for (const auto& [name, t] : file.tensors) {
    bool expected = false;
    for (size_t k = 0; k < count; ++k)
      expected = expected || name == "layers." + std::to_string(k) + ".weight" ||
                 name == "layers." + std::to_string(k) + ".bias";
    require(expected, source + ": tensor '" + name +
                          "': unexpected (layers must be numbered layers.0 .. layers." +
                          std::to_string(count - 1) + " without gaps)");
  }
  std::vector<LinearLayer> layers;
  for (size_t k = 0; k < count; ++k) {
    const std::string wn = "layers." + std::to_string(k) + ".weight";
    const std::string bn = "layers." + std::to_string(k) + ".bias";
    const Tensor& w = file.tensors.at(wn);
    require(file.tensors.count(bn), source + ": tensor '" + bn + "' is missing");
    const Tensor& b = file.tensors.at(bn);
    require(w.shape.size() == 2, source + ": tensor '" + wn + "': shape must be [out, in], got " +
                                     std::to_string(w.shape.size()) + " dimensions");
    require(b.shape.size() == 1, source + ": tensor '" + bn + "': shape must be [out], got " +
                                     std::to_string(b.shape.size()) + " dimensions");
    LinearLayer l;
    l.out = static_cast<int>(w.shape[0]);
    l.in = static_cast<int>(w.shape[1]);
    require(l.out > 0 && l.in > 0, source + ": tensor '" + wn + "': empty shape");
    require(b.shape[0] == w.shape[0], source + ": tensor '" + bn +
                                          "': " + std::to_string(b.shape[0]) + " entries but '" +
                                          wn + "' has " + std::to_string(l.out) + " outputs");
    if (k == 0) {
      const int dim = meta.layout.dimension(meta.n_agents);
      require(l.in == dim, source + ": tensor '" + wn + "': input width " + std::to_string(l.in) +
                               " does not match the observation dimension " + std::to_string(dim) +
                               " of N = " + std::to_string(meta.n_agents) +
                               " agents under the file's observation layout");
    } else {
      require(l.in == layers.back().out, source + ": tensor '" + wn + "': input width " +
                                             std::to_string(l.in) +
                                             " does not match the previous layer's output " +
                                             std::to_string(layers.back().out));
    }
    for (float v : w.values)
      require(std::isfinite(v), source + ": tensor '" + wn + "': non-finite value");
    for (float v : b.values)
      require(std::isfinite(v), source + ": tensor '" + bn + "': non-finite value");
    l.weight = w.values;
    l.bias = b.values;
    layers.push_back(std::move(l));
  }
  const std::string last = "layers." + std::to_string(count - 1) + ".weight";
  require(layers.back().out == 4, source + ": tensor '" + last + "': output width " +
                                      std::to_string(layers.back().out) +
                                      " is not 4 (loc and scale of the action (v, omega))");
  LoadedPolicy p{MlpActor(std::move(layers), meta.activation), meta};
  p.meta.hidden_sizes = p.actor.hidden_sizes();
  if (md.count("hidden_sizes")) {
    const nlohmann::json h =
        parse_meta_json(md.at("hidden_sizes"), source + ": __metadata__ hidden_sizes");
    require(h.is_array(), source + ": __metadata__ hidden_sizes is not a JSON array");
    std::vector<int> hs;
    for (const auto& v : h) {
      require(v.is_number_integer(), source + ": __metadata__ hidden_sizes holds a non-integer");
      hs.push_back(v.get<int>());
    }
    require(hs == p.meta.hidden_sizes, source + ": __metadata__ hidden_sizes " + h.dump() +
                                           " does not match the tensors' " +
                                           nlohmann::json(p.meta.hidden_sizes).dump());
  }
  return p;
}

LoadedPolicy load_policy(const std::string& path) {
  return policy_from_safetensors(read_safetensors(path), path);
}

SafetensorsFile policy_to_safetensors(const MlpActor& actor, const PolicyMetadata& meta) {
  SafetensorsFile f;
  for (size_t k = 0; k < actor.layers().size(); ++k) {
    const LinearLayer& l = actor.layers()[k];
    f.tensors["layers." + std::to_string(k) + ".weight"] = {"F32", {l.out, l.in}, l.weight};
    f.tensors["layers." + std::to_string(k) + ".bias"] = {"F32", {l.out}, l.bias};
  }
  f.metadata["format"] = "formbench-policy/1";
  f.metadata["n_agents"] = std::to_string(meta.n_agents);
  f.metadata["activation"] = activation_name(actor.activation());
  f.metadata["u_range"] = nlohmann::json(meta.u_range).dump();
  f.metadata["hidden_sizes"] = nlohmann::json(actor.hidden_sizes()).dump();
  f.metadata["obs_layout"] = meta.layout.to_json().dump();
  f.metadata["physics"] = physics_to_json(meta.physics).dump();
  f.metadata["vmas_physics"] = vmas_physics_note(meta.physics);
  return f;
}

}  // namespace formbench::policy
