#include "formbench/milp/instances.h"

#include "formbench/lib/error.h"
#include "formbench/lib/generators.h"
#include "formbench/lib/random.h"
#include "formbench/lib/scene.h"

namespace formbench::milp {

InstanceShape parse_instance_shape(const std::string& name) {
  if (name == "rect") return InstanceShape::kRectangles;
  if (name == "star") return InstanceShape::kStar;
  throw InputError("unknown instance shape '" + name + "' (expected rect or star)");
}

Instance benchmark_instance(InstanceShape shape, int n, std::uint64_t seed) {
  const Scene scene =
      generate_scene(shape == InstanceShape::kRectangles ? Env::kTable4 : Env::kE5, n, seed);
  Instance inst;
  inst.footprint = scene.footprint;
  inst.com = scene.com;
  inst.spacing = 2 * default_agent_radius(n);
  Rng rng = Rng::stream(seed, 0x6d696c70);  // "milp"
  for (int i = 0; i < n; ++i) inst.robots.push_back(uniform_point_in(inst.footprint, rng));
  return inst;
}

}  // namespace formbench::milp
