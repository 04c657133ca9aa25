#include "lattice.h"

#include <algorithm>
#include <cmath>

#include "branching.h"
#include "heuristics.h"
#include "node_lp.h"
#include "symmetry.h"

namespace formbench::milp::detail {

std::vector<int> min_cost_assignment(const std::vector<double>& cost, int rows, int cols) {
  // Shortest augmenting paths with potentials (the Hungarian method), O(rows^2 cols).
  std::vector<double> u(rows + 1, 0), v(cols + 1, 0), minv(cols + 1);
  std::vector<int> owner(cols + 1, 0), way(cols + 1, 0);
  std::vector<char> used(cols + 1);
  for (int i = 1; i <= rows; ++i) {
    owner[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), HUGE_VAL);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = owner[j0];
      double delta = HUGE_VAL;
      int j1 = 0;
      for (int j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double cur = cost[(i0 - 1) * cols + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[owner[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (owner[j0] != 0);
    do {
      const int j1 = way[j0];
      owner[j0] = owner[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col(rows, -1);
  for (int j = 1; j <= cols; ++j)
    if (owner[j] > 0) col[owner[j] - 1] = j - 1;
  return col;
}

namespace {

// Grid points of pitch s in F, anchored at corner (cx, cy) of the bounding box (0: min, 1: max).
std::vector<Vec2> grid_points(const Model& m, int cx, int cy) {
  std::vector<Vec2> pts;
  const double s = m.spacing;
  const double w = m.bbox.max.x - m.bbox.min.x, h = m.bbox.max.y - m.bbox.min.y;
  const long nx = static_cast<long>(std::floor(w / s)) + 1,
             ny = static_cast<long>(std::floor(h / s)) + 1;
  if (nx * ny > 200000) return pts;
  for (long a = 0; a < nx; ++a)
    for (long b = 0; b < ny; ++b) {
      const Vec2 p{cx == 0 ? m.bbox.min.x + a * s : m.bbox.max.x - a * s,
                   cy == 0 ? m.bbox.min.y + b * s : m.bbox.max.y - b * s};
      for (const Region& r : m.regions)
        if (region_violation(r, p) <= 0) {
          pts.push_back(p);
          break;
        }
    }
  return pts;
}

// Robots to grid points: L1 distance minus lambda . g, lambda bisected per coordinate so that
// the chosen points' centroid approaches c. Returns the point of each robot.
std::vector<Vec2> assign_points(const Model& m, const std::vector<Vec2>& pts) {
  const int n = m.n, g = static_cast<int>(pts.size());
  std::vector<double> base(static_cast<size_t>(n) * g), cost(base.size());
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < g; ++k)
      base[i * g + k] = std::fabs(m.start[i].x - pts[k].x) + std::fabs(m.start[i].y - pts[k].y);
  double lambda[2] = {0, 0};
  std::vector<int> col;
  auto solve = [&]() {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < g; ++k)
        cost[i * g + k] = base[i * g + k] - lambda[0] * pts[k].x - lambda[1] * pts[k].y;
    col = min_cost_assignment(cost, n, g);
    Vec2 c{0, 0};
    for (int i = 0; i < n; ++i) c = c + pts[col[i]] * (1.0 / n);
    return c;
  };
  for (int round = 0; round < 2; ++round)
    for (int axis = 0; axis < 2; ++axis) {
      double lo = -3, hi = 3;
      const double target = axis == 0 ? m.com.x : m.com.y;
      for (int it = 0; it < 12; ++it) {
        lambda[axis] = 0.5 * (lo + hi);
        const Vec2 c = solve();
        const double got = axis == 0 ? c.x : c.y;
        if (std::fabs(got - target) < 0.1 * m.spacing / n) break;
        (got < target ? lo : hi) = lambda[axis];
      }
    }
  solve();
  std::vector<Vec2> q(n);
  for (int i = 0; i < n; ++i) q[i] = pts[col[i]];
  canonical_order(m, &q);  // the order rows hold, the cost does not rise
  return q;
}

// The LP repair of step 3 from grid points g (one per robot); true when it ends feasible.
bool repair(SearchState& st, const std::vector<Vec2>& g, LatticeStats* stats) {
  const Model& m = st.model;
  std::vector<Decision> dec;
  for (int i = 0; i < m.n; ++i) {
    const int k = roomiest_region(m, g[i], 0);
    if (k < 0) return false;
    dec.push_back({Decision::kRegion, i, -1, k});
  }
  Basis basis;
  int rows = 0;
  for (int round = 0; round < 60 && !st.out_of_time(); ++round) {
    LpResult lp;
    int new_rows = 0;
    ++stats->lps;
    const LpStatus status = solve_node_lp(m, dec, round == 0 ? nullptr : &basis, rows, st.s.lp, &lp,
                                          &new_rows, &st.lp_iterations);
    if (status != LpStatus::kOptimal) return false;
    rows = new_rows;
    basis = lp.basis;
    const std::vector<Vec2> q = targets_of(m, lp.x);
    const std::vector<PairViolation> pv = violated_pairs(m, dec, q, st.s.feasibility_tolerance);
    if (pv.empty()) {
      if (find_violation(m, dec, q, st.s.feasibility_tolerance).i >= 0) return false;
      if (lp.objective < st.incumbent.value)
        st.incumbent = {lp.objective, dec, lp.x, lp.basis, rows};
      return true;
    }
    for (const PairViolation& p : pv) {
      const int k = widest_facet(m, g[p.i], g[p.j], m.spacing * (1 - 1e-9));
      if (k < 0) return false;
      dec.push_back({Decision::kSpacing, p.i, p.j, k});
    }
  }
  return false;
}

}  // namespace

LatticeStats lattice_start(SearchState& st) {
  LatticeStats stats;
  const Model& m = st.model;
  if (m.facets.size() != 4 || !(m.spacing > 0) || m.n < 2) return stats;
  for (int corner = 0; corner < 4 && !stats.found && !st.out_of_time(); ++corner) {
    const std::vector<Vec2> pts = grid_points(m, corner % 2, corner / 2);
    if (static_cast<int>(pts.size()) < m.n) continue;
    stats.found = repair(st, assign_points(m, pts), &stats);
  }
  return stats;
}

}  // namespace formbench::milp::detail
