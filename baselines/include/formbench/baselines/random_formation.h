// The paper's neutral baseline (§IV-C): "a randomized formation generated within the
// footprint by sampling x and y coordinates independently from uniform distributions".
#pragma once

#include <vector>

#include "formbench/lib/geometry.h"
#include "formbench/lib/random.h"

namespace formbench::baselines {

// Parameters of the Random baseline.
struct RandomSettings {
  // Rejection budget per robot. The acceptance rate is area / bounding-box area (at least a
  // few per cent for any sensible footprint), so 1e6 draws only fail for degenerate shapes.
  int max_tries_per_robot = 1000000;
};

// n points, each with x ~ U(xmin, xmax) and y ~ U(ymin, ymax) over the footprint's bounding
// box (x drawn first), rejected until the point lies in the footprint (holes excluded,
// boundary included). The points are independent and uniform on the footprint. Throws
// InputError when n < 0 or a robot's budget runs out.
std::vector<Vec2> random_formation(const Footprint& footprint, int n, Rng& rng,
                                   const RandomSettings& settings = {});

}  // namespace formbench::baselines
