#include "formbench/baselines/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formbench/lib/error.h"

namespace formbench::baselines {

void Raster::locate(Vec2 p, int* i, int* j) const {
  const double fx = std::floor((p.x - origin.x) / pixel);
  const double fy = std::floor((p.y - origin.y) / pixel);
  *i = static_cast<int>(std::clamp(fx, 0.0, static_cast<double>(nx - 1)));
  *j = static_cast<int>(std::clamp(fy, 0.0, static_cast<double>(ny - 1)));
}

bool Raster::inside_at(Vec2 p) const {
  const double fx = std::floor((p.x - origin.x) / pixel);
  const double fy = std::floor((p.y - origin.y) / pixel);
  if (!(fx >= 0 && fy >= 0 && fx < nx && fy < ny)) return false;
  return inside[index(static_cast<int>(fx), static_cast<int>(fy))] != 0;
}

std::vector<Vec2> Raster::inside_centers() const {
  std::vector<Vec2> out;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (inside[index(i, j)]) out.push_back(center(i, j));
  return out;
}

int Raster::inside_count() const {
  return static_cast<int>(std::count(inside.begin(), inside.end(), std::uint8_t{1}));
}

Raster rasterize_footprint(const Footprint& footprint, Box region, double pixel) {
  require(std::isfinite(pixel) && pixel > 0, "raster pixel size must be positive");
  require(
      is_finite(region.min) && is_finite(region.max) && region.width() > 0 && region.height() > 0,
      "raster region must be a non-empty finite box");
  const double cells = std::ceil(region.width() / pixel) * std::ceil(region.height() / pixel);
  require(cells <= 4e7, "raster would exceed 4e7 pixels; use a coarser pixel size");
  Raster r;
  r.origin = region.min;
  r.pixel = pixel;
  r.nx = std::max(1, static_cast<int>(std::ceil(region.width() / pixel)));
  r.ny = std::max(1, static_cast<int>(std::ceil(region.height() / pixel)));
  r.inside.assign(static_cast<size_t>(r.nx) * r.ny, 0);
  // Only pixels whose centres fall in the footprint's bounding box can be inside.
  const Box b = footprint.bounding_box();
  int i0, j0, i1, j1;
  r.locate(b.min, &i0, &j0);
  r.locate(b.max, &i1, &j1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (footprint.contains(r.center(i, j))) r.inside[r.index(i, j)] = 1;
  return r;
}

namespace {

// 1-D squared distance transform of f (0 or +inf samples) in place, by the lower envelope of
// parabolas (Felzenszwalb and Huttenlocher 2012, Algorithm 1). v, z and d are scratch arrays.
void transform_1d(std::vector<double>& f, int n, std::vector<int>& v, std::vector<double>& z,
                  std::vector<double>& d) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    // z[0] = -inf, so the envelope never loses its first parabola.
    double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    while (s <= z[k]) {
      --k;
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) return;  // no finite sample: all stay +inf
  int idx = 0;
  for (int q = 0; q < n; ++q) {
    while (z[idx + 1] < q) ++idx;
    const double dq = q - v[idx];
    d[q] = dq * dq + f[v[idx]];
  }
  for (int q = 0; q < n; ++q) f[q] = d[q];
}

}  // namespace

std::vector<double> distance_transform(const Raster& r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int nmax = std::max(r.nx, r.ny);
  std::vector<double> g(static_cast<size_t>(r.nx) * r.ny);
  for (size_t k = 0; k < g.size(); ++k) g[k] = r.inside[k] ? 0.0 : kInf;
  std::vector<int> v(nmax + 1);
  std::vector<double> z(nmax + 2), d(nmax), line(nmax);
  // Columns, then rows; the separable passes give exact squared distances in pixel units.
  for (int i = 0; i < r.nx; ++i) {
    for (int j = 0; j < r.ny; ++j) line[j] = g[r.index(i, j)];
    transform_1d(line, r.ny, v, z, d);
    for (int j = 0; j < r.ny; ++j) g[r.index(i, j)] = line[j];
  }
  for (int j = 0; j < r.ny; ++j) {
    for (int i = 0; i < r.nx; ++i) line[i] = g[r.index(i, j)];
    transform_1d(line, r.nx, v, z, d);
    for (int i = 0; i < r.nx; ++i) g[r.index(i, j)] = line[i];
  }
  for (double& x : g) x = std::isfinite(x) ? std::sqrt(x) * r.pixel : kInf;
  return g;
}

}  // namespace formbench::baselines
