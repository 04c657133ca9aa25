// Observation layouts (the `obs_layout` metadata of a weights file): ObservationLayout::from_json
// as policy_from_safetensors calls it, then the layout's dimension and the observations it
// builds for a small E3 scene (obstacles, lidar and footprint rays), as a rollout builds them.
#include "formbench/lib/load_model.h"
#include "formbench/policy/observation.h"
#include "formbench/policy/world.h"
#include "fuzz_common.h"

namespace fp = formbench::policy;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {
    return 0;  // policy_from_safetensors refuses unparsable metadata before the layout
  }
  static const formbench::Scene scene = formbench::generate_scene(formbench::Env::kE3, 3, 7);
  formbench::fuzz::expect_clean([&] {
    const fp::ObservationLayout layout = fp::ObservationLayout::from_json(j, "fuzz: obs_layout");
    for (int n : {1, 2, 200}) layout.dimension(n);
    const int dim = layout.dimension(scene.n);
    if (dim <= 0 || dim > 100000) return;
    fp::World world(scene, {});
    const formbench::LoadResult loads =
        formbench::evaluate_loads(scene.footprint, scene.com, world.positions());
    std::vector<float> obs(static_cast<std::size_t>(dim) * scene.n);
    fp::build_observations(world, loads, layout, obs.data());
  });
  return 0;
}
