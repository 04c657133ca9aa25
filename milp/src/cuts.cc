#include "cuts.h"

#include "node_lp.h"

namespace formbench::milp::detail {

LpStatus solve_root_with_cuts(SearchState& st, LpResult* lp, int* rows) {
  Model& m = st.model;
  LpStatus status = solve_node_lp(m, {}, nullptr, 0, st.s.lp, lp, rows, &st.lp_iterations);
  if (m.hull.size() < 3 || st.s.hull_cuts == 0) return status;
  const size_t k = m.hull.size();
  std::vector<char> added(m.n * k, 0);
  for (int round = 0; round < 50 && status == LpStatus::kOptimal && !st.out_of_time(); ++round) {
    const std::vector<Vec2> q = targets_of(m, lp->x);
    bool any = false;
    for (int i = 0; i < m.n; ++i) {
      // The most violated slanted hull edge of robot i (axis-aligned ones are box sides).
      int best = -1;
      double worst = 1e-9;
      for (size_t e = 0; e < k; ++e) {
        const Vec2 a = m.hull[e], b = m.hull[(e + 1) % k];
        if (a.x == b.x || a.y == b.y || added[i * k + e]) continue;
        const double v = -cross(b - a, q[i] - a) / norm(b - a);
        if (v > worst) {
          worst = v;
          best = static_cast<int>(e);
        }
      }
      if (best < 0) continue;
      added[i * k + best] = 1;
      m.hull_cuts.push_back({i, best});
      any = true;
    }
    if (!any) break;
    const Basis parent = lp->basis;
    const int parent_rows = *rows;
    status = solve_node_lp(m, {}, &parent, parent_rows, st.s.lp, lp, rows, &st.lp_iterations);
  }
  return status;
}

}  // namespace formbench::milp::detail
