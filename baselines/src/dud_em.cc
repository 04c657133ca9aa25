#include "formbench/baselines/dud_em.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "formbench/baselines/raster.h"
#include "formbench/lib/error.h"

namespace formbench::baselines {

DudEmSettings default_dud_em_settings() { return DudEmSettings{}; }

namespace {

void validate(const DudEmSettings& s) {
  require(s.pixels_per_robot >= 1 && s.min_footprint_pixels >= 1,
          "DUD+EM: pixel counts must be at least 1");
  require(s.grid_margin >= 0 && std::isfinite(s.grid_margin), "DUD+EM: grid_margin must be >= 0");
  require(s.attraction_gain > 0 && s.repulsion_gain >= 0 && s.max_speed > 0 && s.dt > 0,
          "DUD+EM: gains, max_speed and dt must be positive");
  require(s.filter > 0 && s.filter <= 1, "DUD+EM: filter must lie in (0, 1]");
  require(s.stall_tolerance >= 0 && s.stall_steps >= 1 && s.max_dud_steps >= 0,
          "DUD+EM: invalid stall or step settings");
  require(s.max_em_iterations >= 0 && s.em_tolerance >= 0, "DUD+EM: invalid EM settings");
}

// Unit vector of v, or zero for a zero vector.
Vec2 unit(Vec2 v) {
  const double n = norm(v);
  return n > 0 ? v / n : Vec2{};
}

// Negative gradient direction of the distance transform at p by central differences around
// p's pixel (one-sided at the grid's edge), normalised: the EDT's gradient has unit length, and
// normalising removes the pixel-scale ripples of its finite differences.
Vec2 descent_direction(const Raster& r, const std::vector<double>& dist, Vec2 p) {
  int i, j;
  r.locate(p, &i, &j);
  const int il = std::max(i - 1, 0), ir = std::min(i + 1, r.nx - 1);
  const int jd = std::max(j - 1, 0), ju = std::min(j + 1, r.ny - 1);
  const double gx = ir > il ? (dist[r.index(ir, j)] - dist[r.index(il, j)]) / (ir - il) : 0.0;
  const double gy = ju > jd ? (dist[r.index(i, ju)] - dist[r.index(i, jd)]) / (ju - jd) : 0.0;
  return unit(Vec2{-gx, -gy});
}

// The inside pixel centre nearest to p (brute force; called a handful of times).
Vec2 nearest_inside_center(const std::vector<Vec2>& centers, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  Vec2 q = centers.front();
  for (const Vec2& c : centers) {
    const double d = squared_norm(c - p);
    if (d < best) best = d, q = c;
  }
  return q;
}

// One discrete Lloyd assignment: nearest robot of every pixel (ties to the lower index), the
// per-robot sums and counts, and the energy sum pixel^2 |x - p_a(x)|^2.
double assign(const std::vector<Vec2>& centers, const std::vector<Vec2>& p, double pixel_area,
              std::vector<int>* owner, std::vector<Vec2>* sum, std::vector<int>* count) {
  const int n = static_cast<int>(p.size());
  sum->assign(n, Vec2{});
  count->assign(n, 0);
  owner->resize(centers.size());
  double energy = 0;
  for (size_t k = 0; k < centers.size(); ++k) {
    const Vec2 x = centers[k];
    int best_i = 0;
    double best = squared_norm(x - p[0]);
    for (int i = 1; i < n; ++i) {
      const double d = squared_norm(x - p[i]);
      if (d < best) best = d, best_i = i;
    }
    (*owner)[k] = best_i;
    (*sum)[best_i] += x;
    ++(*count)[best_i];
    energy += best;
  }
  return energy * pixel_area;
}

}  // namespace

DudEmResult dud_em(const Footprint& footprint, const std::vector<Vec2>& starts,
                   const DudEmSettings& s, Rng& rng) {
  validate(s);
  const int n = static_cast<int>(starts.size());
  require(n >= 1, "DUD+EM needs at least one robot");
  for (const Vec2& p : starts) require(is_finite(p), "DUD+EM: a start position is not finite");

  DudEmResult res;
  const double area = footprint.area();
  const int target_pixels = std::max(s.pixels_per_robot * n, s.min_footprint_pixels);
  const double h = std::sqrt(area / target_pixels);
  Box region = footprint.bounding_box();
  for (const Vec2& p : starts) {
    region.min = {std::min(region.min.x, p.x), std::min(region.min.y, p.y)};
    region.max = {std::max(region.max.x, p.x), std::max(region.max.y, p.y)};
  }
  const double pad = s.grid_margin + 2 * h;
  region.min -= Vec2{pad, pad};
  region.max += Vec2{pad, pad};
  require(std::ceil(region.width() / h) * std::ceil(region.height() / h) <= 4e7,
          "DUD+EM: the start positions lie too far from the footprint for its raster (" +
              std::to_string(region.width()) + " x " + std::to_string(region.height()) + " m at " +
              std::to_string(h) + " m pixels)");
  const Raster raster = rasterize_footprint(footprint, region, h);
  const std::vector<Vec2> centers = raster.inside_centers();
  require(!centers.empty(), "DUD+EM: the footprint covers no pixel centre; refine the raster");
  const std::vector<double> dist = distance_transform(raster);
  res.pixel = h;
  res.footprint_pixels = static_cast<int>(centers.size());
  const double r_rep = 2.0 * std::sqrt(area / (M_PI * n));
  res.repulsion_range = r_rep;

  // Grid box that robots are kept in (the field is defined there).
  const Vec2 lo = raster.origin + Vec2{0.5 * h, 0.5 * h};
  const Vec2 hi = raster.origin + Vec2{(raster.nx - 0.5) * h, (raster.ny - 0.5) * h};
  auto clamp_to_grid = [&](Vec2 p) {
    return Vec2{std::clamp(p.x, lo.x, hi.x), std::clamp(p.y, lo.y, hi.y)};
  };

  // Seeded tie-breaking directions for robots that sit exactly on top of each other.
  std::vector<Vec2> tie(n);
  for (int i = 0; i < n; ++i) {
    const double a = rng.uniform(0.0, 2.0 * M_PI);
    tie[i] = {std::cos(a), std::sin(a)};
  }

  // ---------------- DUD phase ----------------
  std::vector<Vec2> p(n), v(n), cmd(n);
  for (int i = 0; i < n; ++i) p[i] = clamp_to_grid(starts[i]);
  std::vector<bool> in(n);
  int stalled_for = 0;
  const double max_step = s.max_speed * s.dt;
  const double min_d = 1e-9 * r_rep;
  for (int step = 0; step < s.max_dud_steps; ++step) {
    for (int i = 0; i < n; ++i) in[i] = raster.inside_at(p[i]);
    for (int i = 0; i < n; ++i) {
      Vec2 c{};
      if (!in[i]) c += descent_direction(raster, dist, p[i]) * s.attraction_gain;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const Vec2 dp = p[i] - p[j];
        const double d = norm(dp);
        if (d >= r_rep) continue;
        const Vec2 dir = d > min_d ? dp / d : unit(tie[i] - tie[j]);
        c += dir * (s.repulsion_gain * (r_rep - std::max(d, min_d)) / std::max(d, min_d));
      }
      const double speed = norm(c);
      if (speed > s.max_speed) c *= s.max_speed / speed;
      cmd[i] = c;
    }
    double max_move = 0;
    for (int i = 0; i < n; ++i) {
      v[i] = v[i] * (1.0 - s.filter) + cmd[i] * s.filter;
      Vec2 d = v[i] * s.dt;
      const double dn = norm(d);
      if (dn > max_step) d *= max_step / dn;
      Vec2 q = clamp_to_grid(p[i] + d);
      if (s.inside_wall && in[i] && !raster.inside_at(q)) {
        // Slide along the wall axis-wise, else stay.
        const Vec2 qx = clamp_to_grid(p[i] + Vec2{d.x, 0});
        const Vec2 qy = clamp_to_grid(p[i] + Vec2{0, d.y});
        if (std::abs(d.x) >= std::abs(d.y) && raster.inside_at(qx))
          q = qx;
        else if (raster.inside_at(qy))
          q = qy;
        else if (raster.inside_at(qx))
          q = qx;
        else
          q = p[i];
      }
      max_move = std::max(max_move, distance(q, p[i]));
      p[i] = q;
    }
    res.dud_steps = step + 1;
    bool all_in = true;
    for (int i = 0; i < n; ++i) all_in = all_in && raster.inside_at(p[i]);
    stalled_for = (all_in && max_move < s.stall_tolerance * h) ? stalled_for + 1 : 0;
    if (stalled_for >= s.stall_steps) {
      res.dud_stalled = true;
      break;
    }
  }
  // Every robot must start the EM phase at a point of the footprint: robots DUD did not bring
  // in go to the nearest inside pixel centre; robots in an inside pixel but (by less than a
  // pixel) outside the exact polygon go to their pixel's centre.
  for (int i = 0; i < n; ++i) {
    if (!raster.inside_at(p[i])) {
      p[i] = nearest_inside_center(centers, p[i]);
      ++res.unfinished;
    } else if (!footprint.contains(p[i])) {
      int a, b;
      raster.locate(p[i], &a, &b);
      p[i] = raster.center(a, b);
    }
  }
  res.dud_positions = p;

  // ---------------- EM phase (discrete Lloyd) ----------------
  const double pixel_area = h * h;
  std::vector<int> owner, count;
  std::vector<Vec2> sum, next(n);
  for (int it = 0; it < s.max_em_iterations; ++it) {
    const double energy = assign(centers, p, pixel_area, &owner, &sum, &count);
    res.em_energy.push_back(energy);
    if (s.record_em_history) res.em_history.push_back(p);
    // Projection of an outside centroid: the nearest of the cell's own pixel centres and the
    // robot's current position. Both are points of the footprint, and the cell energy is
    // E(c) + n|q - c|^2, so choosing among a set that contains the current position never
    // increases the energy: Lloyd's monotonicity survives the projection.
    std::vector<int> needs(n, 0);
    for (int i = 0; i < n; ++i) {
      next[i] = p[i];
      if (count[i] == 0) continue;
      const Vec2 c = sum[i] / count[i];
      if (footprint.contains(c)) {
        next[i] = c;
      } else {
        needs[i] = 1;
        ++res.em_projected;
      }
    }
    std::vector<double> best(n, std::numeric_limits<double>::infinity());
    for (int i = 0; i < n; ++i)
      if (needs[i]) best[i] = squared_norm(p[i] - sum[i] / count[i]);
    for (size_t k = 0; k < centers.size(); ++k) {
      const int i = owner[k];
      if (!needs[i]) continue;
      const double d = squared_norm(centers[k] - sum[i] / count[i]);
      if (d < best[i]) best[i] = d, next[i] = centers[k];
    }
    double max_move = 0;
    for (int i = 0; i < n; ++i) max_move = std::max(max_move, distance(next[i], p[i]));
    p = next;
    res.em_iterations = it + 1;
    if (max_move < s.em_tolerance * h) {
      res.em_converged = true;
      break;
    }
  }
  res.em_energy.push_back(assign(centers, p, pixel_area, &owner, &sum, &count));
  if (s.record_em_history) res.em_history.push_back(p);
  res.positions = p;
  if (s.record_em_history) res.em_density_points = centers;
  return res;
}

}  // namespace formbench::baselines
