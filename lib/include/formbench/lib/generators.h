// Seeded generators for the paper's objects, obstacles and scenes (SPEC §1, paper §IV-A and
// Table I). Every generator draws only from the Rng it is given, so a seed fixes the result.
#pragma once

#include <string>
#include <vector>

#include "formbench/lib/geometry.h"
#include "formbench/lib/random.h"

namespace formbench {

// Star polygon of diameter size (base radius size/2) centred at center: vertex k at angle
// phi0 + 2*pi*k/vertices, radius (size/2) * (1 + 0.9*concavity*U(-1,1)). With concavity 0 it
// is the regular polygon. phi0 is drawn uniformly when not given.
Ring star_polygon(Rng& rng, Vec2 center, double size, int vertices, double concavity);
Ring star_polygon(Rng& rng, Vec2 center, double size, int vertices, double concavity, double phi0);

struct StarSettings {
  double size = 0.4;     // P_s
  int min_vertices = 5;  // P_v ~ U_int(5, 25)
  int max_vertices = 25;
  double concavity = 0.2;  // P_c
};

// A star polygon with P_v drawn from StarSettings.
Ring random_star_polygon(Rng& rng, Vec2 center, const StarSettings& s = {});

struct CavitySettings {
  int min_count = 1;  // n_cav ~ U_int(1, 2)
  int max_count = 2;
  double min_scale = 0.1;  // k_cav ~ U(0.1, 0.25)
  double max_scale = 0.25;
  double clearance = 1e-3;  // minimum gap to the outer ring and between cavities
  int max_tries = 2000;     // rejection-sampling budget per cavity
};

// Cavities for E5: n_cav star polygons of size k_cav * P_s placed uniformly at random strictly
// inside outer and disjoint from each other. Throws InputError when the budget runs out.
std::vector<Ring> random_cavities(Rng& rng, const Ring& outer, double object_size,
                                  const StarSettings& star = {}, const CavitySettings& s = {});

struct RectUnionSettings {
  double size = 0.4;  // P_s (scaled by 2 for N in {15, 20} by the caller)
  int min_count = 2;  // 2-5 rectangles
  int max_count = 5;
  double first_min = 0.4;  // first rectangle: width and height U(0.4, 1.0) * P_s
  double first_max = 1.0;
  double other_min = 0.3;  // further ones: U(0.3, 0.8) * P_s, centred in the current union
  double other_max = 0.8;
};

// A connected union of 2-5 axis-aligned rectangles, the first centred at center.
std::vector<Rect> random_rectangle_union(Rng& rng, Vec2 center, const RectUnionSettings& s = {});

// A uniform point of the footprint by rejection from its bounding box.
Vec2 uniform_point_in(const Footprint& f, Rng& rng, int max_tries = 1000000);

}  // namespace formbench
