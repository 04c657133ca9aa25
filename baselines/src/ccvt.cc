#include "formbench/baselines/ccvt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "formbench/lib/error.h"

namespace formbench::baselines {

CcvtSettings default_ccvt_settings() { return CcvtSettings{}; }

namespace {

void validate(const CcvtSettings& s) {
  require(s.samples_per_robot >= 1, "CCVT: samples_per_robot must be at least 1");
  require(s.min_total_samples >= 0, "CCVT: min_total_samples must be non-negative");
  require(s.candidate_factor >= 1, "CCVT: candidate_factor must be at least 1");
  require(s.max_sweeps >= 1 && s.max_newton_iterations >= 1, "CCVT: iteration limits must be >= 1");
  require(s.tilt_tolerance > 0, "CCVT: tilt_tolerance must be positive");
}

// Stratified uniform candidates of the footprint: one uniform point per cell of a grid of
// about `target` cells over the footprint, kept when inside; cells visited in serpentine
// order, so consecutive candidates are neighbours (systematic resampling then stratifies).
std::vector<Vec2> stratified_candidates(const Footprint& f, int target, Rng& rng) {
  const Box b = f.bounding_box();
  const double g = std::sqrt(f.area() / target);
  const int nx = std::max(1, static_cast<int>(std::ceil(b.width() / g)));
  const int ny = std::max(1, static_cast<int>(std::ceil(b.height() / g)));
  std::vector<Vec2> out;
  out.reserve(static_cast<size_t>(target) + target / 4);
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nx; ++k) {
      const int i = (j % 2 == 0) ? k : nx - 1 - k;
      const Vec2 p{b.min.x + (i + rng.uniform()) * g, b.min.y + (j + rng.uniform()) * g};
      if (f.contains(p)) out.push_back(p);
    }
  }
  return out;
}

// Fits lambda so that sum_k b_k exp(lambda . y_k) y_k = 0 (the tilted mean of y is 0) by
// Newton's method on the convex log-partition F(lambda) = log sum_k b_k exp(lambda . y_k),
// with backtracking. Returns false when it does not converge (0 not inside the hull of y).
bool fit_tilt(const std::vector<Vec2>& y, const std::vector<double>& base, double tol, int max_iter,
              Vec2* lambda, std::vector<double>* weights) {
  const size_t n = y.size();
  weights->resize(n);
  auto evaluate = [&](Vec2 lam, Vec2* grad, double hess[3]) {
    double mx = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < n; ++k)
      if (base[k] > 0) mx = std::max(mx, dot(lam, y[k]));
    // Long double sums: with tens of thousands of terms, double sums leave the tilted mean
    // with errors of ~1e-11 of the object size, above the tolerance.
    long double z = 0, mxs = 0, mys = 0;
    for (size_t k = 0; k < n; ++k) {
      const double w = base[k] > 0 ? base[k] * std::exp(dot(lam, y[k]) - mx) : 0.0;
      (*weights)[k] = w;
      z += w;
      mxs += static_cast<long double>(w) * y[k].x;
      mys += static_cast<long double>(w) * y[k].y;
    }
    const Vec2 m{static_cast<double>(mxs / z), static_cast<double>(mys / z)};
    if (grad) *grad = m;
    if (hess) {
      long double sxx = 0, sxy = 0, syy = 0;
      for (size_t k = 0; k < n; ++k) {
        const Vec2 d = y[k] - m;
        const double w = (*weights)[k];
        sxx += w * d.x * d.x;
        sxy += w * d.x * d.y;
        syy += w * d.y * d.y;
      }
      hess[0] = static_cast<double>(sxx / z);
      hess[1] = static_cast<double>(sxy / z);
      hess[2] = static_cast<double>(syy / z);
    }
    return static_cast<double>(std::log(z)) + mx;
  };
  Vec2 lam{};
  for (int it = 0; it < max_iter; ++it) {
    Vec2 g;
    double hs[3];
    const double f0 = evaluate(lam, &g, hs);
    if (norm(g) <= tol) {
      *lambda = lam;
      return true;
    }
    const double det = hs[0] * hs[2] - hs[1] * hs[1];
    if (!(det > 0)) return false;
    const Vec2 step{-(hs[2] * g.x - hs[1] * g.y) / det, -(-hs[1] * g.x + hs[0] * g.y) / det};
    // Backtracking while F can still resolve the decrease; close to the root the predicted
    // decrease g.step falls below F's rounding and the full Newton step (quadratically
    // convergent there) is taken.
    double t = 1.0;
    if (norm(g) > 1e-6) {
      bool accepted = false;
      for (int ls = 0; ls < 60 && !accepted; ++ls) {
        const double f1 = evaluate(lam + step * t, nullptr, nullptr);
        accepted = std::isfinite(f1) && f1 <= f0 + 1e-4 * t * dot(g, step);
        if (!accepted) t *= 0.5;
      }
      if (!accepted) return false;
    }
    lam += step * t;
  }
  Vec2 g;
  evaluate(lam, &g, nullptr);
  *lambda = lam;
  return norm(g) <= tol;
}

// p strictly inside the counter-clockwise convex ring (beyond rounding of its scale).
bool strictly_inside(const Ring& hull, Vec2 p) {
  if (hull.size() < 3) return false;
  double scale = 0;
  for (const Vec2& v : hull) scale = std::max({scale, std::abs(v.x), std::abs(v.y)});
  const double tol = 1e-12 * (1 + scale) * (1 + scale);
  for (size_t i = 0; i < hull.size(); ++i) {
    const Vec2 a = hull[i], b = hull[(i + 1) % hull.size()];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) <= tol) return false;
  }
  return true;
}

}  // namespace

CcvtResult equal_mass_cvt(const Footprint& footprint, Vec2 com,
                          const std::vector<DensityRegion>& regions, int n, const CcvtSettings& s,
                          Rng& rng) {
  validate(s);
  require(n >= 1, "CCVT needs at least one robot");
  require(is_finite(com), "CCVT: the CoM is not finite");
  // Any positive density on the footprint has its CoM strictly inside the footprint's convex
  // hull, and the exponential tilt reaches every such point (the tilted mean spans the hull's
  // interior). The CoM need not lie in the footprint itself: a uniform ring or U has its area
  // centroid in the hole or the gap.
  require(strictly_inside(footprint.convex_hull(), com),
          "CCVT: the CoM lies outside the footprint's convex hull (no mass on the footprint has "
          "this centre)");
  for (const DensityRegion& r : regions)
    require(std::isfinite(r.density) && r.density >= 0,
            "CCVT: a density region has an invalid density");

  const int m = std::max(s.samples_per_robot, (s.min_total_samples + n - 1) / n);
  const int total = m * n;
  const double ell = std::sqrt(footprint.area());
  CcvtResult res;
  res.capacity = m;

  // 1. The density: stratified candidates, base density, exponential tilt to the CoM.
  const std::vector<Vec2> cand = stratified_candidates(footprint, s.candidate_factor * total, rng);
  require(!cand.empty(), "CCVT: no candidate point fell inside the footprint");
  std::vector<double> base(cand.size(), 1.0);
  for (size_t k = 0; k < cand.size(); ++k)
    for (const DensityRegion& r : regions)
      if (ring_contains(r.ring, cand[k])) {
        base[k] = r.density;
        break;
      }
  std::vector<Vec2> y(cand.size());
  for (size_t k = 0; k < cand.size(); ++k) y[k] = (cand[k] - com) / ell;
  std::vector<double> w;
  Vec2 lambda;
  require(fit_tilt(y, base, s.tilt_tolerance, s.max_newton_iterations, &lambda, &w),
          "CCVT: no positive density over the footprint has the requested CoM (too close to the "
          "boundary?)");
  res.tilt = lambda;
  long double wsum_l = 0, wx = 0, wy = 0;
  for (size_t k = 0; k < cand.size(); ++k) {
    wsum_l += w[k];
    wx += static_cast<long double>(w[k]) * cand[k].x;
    wy += static_cast<long double>(w[k]) * cand[k].y;
  }
  res.density_com = {static_cast<double>(wx / wsum_l), static_cast<double>(wy / wsum_l)};
  const double wsum = static_cast<double>(wsum_l);

  // 2. M samples by systematic resampling along the serpentine order.
  res.samples.reserve(total);
  {
    const double u0 = rng.uniform();
    double cum = 0;
    size_t k = 0;
    for (int t = 0; t < total; ++t) {
      const double target = (u0 + t) * wsum / total;
      while (k + 1 < cand.size() && cum + w[k] <= target) cum += w[k++];
      res.samples.push_back(cand[k]);
    }
  }
  Vec2 ssum{};
  for (const Vec2& x : res.samples) ssum += x;
  res.sample_com = ssum / total;

  // 3. Balzer's capacity-constrained iteration. Sites start at n distinct random samples
  //    (random in the sample order, i.e. drawn from the density); samples are assigned at
  //    random with exactly m per site.
  std::vector<int> perm(total);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = total - 1; i > 0; --i) std::swap(perm[i], perm[rng.uniform_int(0, i)]);
  std::vector<Vec2> site(n);
  for (int i = 0; i < n; ++i) site[i] = res.samples[perm[i]];
  for (int i = total - 1; i > 0; --i) std::swap(perm[i], perm[rng.uniform_int(0, i)]);
  std::vector<std::vector<int>> members(n);
  for (int t = 0; t < total; ++t) members[t / m].push_back(perm[t]);

  // Swaps only when they lower the energy by more than rounding can fake, so the loop
  // terminates (each swap lowers sum |x - s|^2 by the swap's gain).
  const double min_gain = 1e-14 * ell * ell;
  std::vector<std::pair<double, int>> ka, kb;
  for (int sweep = 0; sweep < s.max_sweeps; ++sweep) {
    std::int64_t swaps = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        // key of a sample of i: how much closer it is to j than to i (Balzer's heap keys).
        double max_a = -std::numeric_limits<double>::infinity(), max_b = max_a;
        for (int a : members[i]) {
          const Vec2 x = res.samples[a];
          max_a = std::max(max_a, squared_norm(x - site[i]) - squared_norm(x - site[j]));
        }
        for (int b : members[j]) {
          const Vec2 x = res.samples[b];
          max_b = std::max(max_b, squared_norm(x - site[j]) - squared_norm(x - site[i]));
        }
        if (max_a + max_b <= min_gain) continue;
        ka.clear();
        kb.clear();
        for (int pos = 0; pos < m; ++pos) {
          const Vec2 x = res.samples[members[i][pos]];
          const double key = squared_norm(x - site[i]) - squared_norm(x - site[j]);
          if (key + max_b > min_gain) ka.push_back({key, pos});
        }
        for (int pos = 0; pos < m; ++pos) {
          const Vec2 x = res.samples[members[j][pos]];
          const double key = squared_norm(x - site[j]) - squared_norm(x - site[i]);
          if (key + max_a > min_gain) kb.push_back({key, pos});
        }
        std::sort(ka.begin(), ka.end(), [](auto& l, auto& r) {
          return l.first > r.first || (l.first == r.first && l.second < r.second);
        });
        std::sort(kb.begin(), kb.end(), [](auto& l, auto& r) {
          return l.first > r.first || (l.first == r.first && l.second < r.second);
        });
        for (size_t t = 0; t < ka.size() && t < kb.size(); ++t) {
          if (ka[t].first + kb[t].first <= min_gain) break;
          std::swap(members[i][ka[t].second], members[j][kb[t].second]);
          ++swaps;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      Vec2 c{};
      for (int a : members[i]) c += res.samples[a];
      site[i] = c / m;
    }
    res.sweeps = sweep + 1;
    res.swaps += swaps;
    if (swaps == 0) {
      res.stable = true;
      break;
    }
  }

  res.assignment.assign(total, -1);
  for (int i = 0; i < n; ++i)
    for (int a : members[i]) res.assignment[a] = i;
  res.positions = site;
  for (int i = 0; i < n; ++i) {
    if (footprint.contains(site[i])) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int a : members[i]) {
      const double d = squared_norm(res.samples[a] - site[i]);
      if (d < best) best = d, res.positions[i] = res.samples[a];
    }
    ++res.projected;
  }
  return res;
}

}  // namespace formbench::baselines
