// A footprint rasterised on a square-pixel grid and its Euclidean distance transform: the
// "distance transform image" that drives DUD+EM's attraction field (paper §IV-C, Bi et al.
// 2018) and whose inside pixels are the uniform density of its EM (Lloyd) phase.
#pragma once

#include <cstdint>
#include <vector>

#include "formbench/lib/geometry.h"

namespace formbench::baselines {

// A grid of nx x ny square pixels of side `pixel`, pixel (i, j) covering
// [origin.x + i*pixel, origin.x + (i+1)*pixel] x [origin.y + j*pixel, origin.y + (j+1)*pixel].
// Pixels are stored row-major: index(i, j) = j*nx + i.
struct Raster {
  Vec2 origin;
  double pixel = 0;
  int nx = 0;
  int ny = 0;
  // 1 when the pixel's centre lies in the footprint (Footprint::contains, boundary included).
  std::vector<std::uint8_t> inside;

  int index(int i, int j) const { return j * nx + i; }
  // The centre of pixel (i, j).
  Vec2 center(int i, int j) const {
    return {origin.x + (i + 0.5) * pixel, origin.y + (j + 0.5) * pixel};
  }
  // The column and row of the pixel containing p, clamped to the grid.
  void locate(Vec2 p, int* i, int* j) const;
  // True when p falls in an inside pixel (false outside the grid).
  bool inside_at(Vec2 p) const;
  // The centres of all inside pixels, row-major order.
  std::vector<Vec2> inside_centers() const;
  // The number of inside pixels.
  int inside_count() const;
};

// Rasterises footprint over the box region (which is enlarged to a whole number of pixels of
// side pixel). Requires pixel > 0 and a region of at most 4e7 pixels; throws InputError
// otherwise. Pixel centres are classified with the exact polygon test, so every inside pixel
// centre is a point of the footprint.
Raster rasterize_footprint(const Footprint& footprint, Box region, double pixel);

// Exact Euclidean distance transform of the raster: for every pixel, the distance (in world
// units) from its centre to the nearest inside pixel centre; 0 on inside pixels. Computed by
// the separable lower-envelope algorithm of Felzenszwalb and Huttenlocher (2012) in
// O(nx*ny). Pixels of a raster without inside pixels get +infinity.
std::vector<double> distance_transform(const Raster& raster);

}  // namespace formbench::baselines
