// Seeded instances of the formation MILP for tests and the formbench-vs-CBC benchmark.
#pragma once

#include <cstdint>
#include <string>

#include "formbench/lib/instance.h"

namespace formbench::milp {

enum class InstanceShape {
  kRectangles,  // Table IV: rectangle union (SPEC §1 defaults, P_s doubled for N >= 15),
                // shifted CoM
  kStar,        // E5: star polygon with 1-2 cavities, shifted CoM
};

// "rect" or "star"; throws InputError otherwise.
InstanceShape parse_instance_shape(const std::string& name);

// The footprint and CoM of generate_scene(kTable4 or kE5, n, seed), with the robots' start
// positions drawn uniformly in the footprint (uniform_point_in, from an Rng stream of seed) and
// the default spacing 2 * r_a(N). Deterministic for (shape, n, seed).
Instance benchmark_instance(InstanceShape shape, int n, std::uint64_t seed);

}  // namespace formbench::milp
