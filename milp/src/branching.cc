#include "branching.h"

#include <algorithm>
#include <cmath>

#include "node_lp.h"

namespace formbench::milp::detail {
namespace {

// Signed distance of q inside the convex ring (positive strictly inside, by the tightest edge).
double inside_depth(const Ring& ring, Vec2 q) {
  double depth = HUGE_VAL;
  for (size_t e = 0; e < ring.size(); ++e) {
    const Vec2 a = ring[e], b = ring[(e + 1) % ring.size()];
    depth = std::min(depth, cross(b - a, q - a) / norm(b - a));
  }
  return depth;
}

double pair_violation(const Model& m, Vec2 qi, Vec2 qj) {
  double apart = -HUGE_VAL;
  for (const Vec2& nk : m.facets) apart = std::max(apart, dot(nk, qi - qj));
  return m.spacing - apart;
}

}  // namespace

double region_violation(const Region& r, Vec2 q) {
  double v =
      std::max({r.box.min.x - q.x, q.x - r.box.max.x, r.box.min.y - q.y, q.y - r.box.max.y, 0.0});
  const size_t k = r.ring.size();
  for (size_t e = 0; e < k; ++e) {
    const Vec2 a = r.ring[e], b = r.ring[(e + 1) % k];
    const Vec2 ed = b - a;
    const double len = norm(ed);
    if (len == 0) continue;
    v = std::max(v, -cross(ed, q - a) / len);
  }
  return v;
}

bool decision_holds(const Model& m, const Decision& d, const std::vector<Vec2>& q, double tol) {
  if (d.kind == Decision::kColumnBound) {
    // The formation's cheapest columns: a = max(0, X - m), b = max(0, m - X).
    const int i = d.i / 4, c = (d.i % 4) / 2;
    const double dev = (c == 0 ? q[i].x - m.anchor[i].x : q[i].y - m.anchor[i].y);
    const double v = d.i % 2 == 0 ? std::max(0.0, dev) : std::max(0.0, -dev);
    return d.j == 0 ? v <= d.v + tol : v >= d.v - tol;
  }
  if (d.kind == Decision::kRegion) return region_violation(m.regions[d.k], q[d.i]) <= tol;
  if (d.kind == Decision::kOuter) return region_violation(m.outer_pieces[d.k], q[d.i]) <= tol;
  if (d.kind == Decision::kHoleEdge) {
    const Ring& r = m.hole_pieces[d.k];
    const Vec2 a = r[d.j], b = r[(d.j + 1) % r.size()];
    return cross(b - a, q[d.i] - a) / norm(b - a) <= tol;
  }
  return dot(m.facets[d.k], q[d.i] - q[d.j]) >= m.spacing - tol;
}

Branching find_violation(const Model& m, const std::vector<Decision>& dec,
                         const std::vector<Vec2>& q, double tol) {
  const size_t nh = m.hole_pieces.size();
  std::vector<char> region_fixed(m.n, 0), pair_fixed(m.n * m.n, 0), outer_fixed(m.n, 0),
      hole_fixed(m.n * nh, 0);
  for (const Decision& d : dec) {
    if (d.kind == Decision::kRegion)
      region_fixed[d.i] = 1;
    else if (d.kind == Decision::kSpacing)
      pair_fixed[d.i * m.n + d.j] = 1;
    else if (d.kind == Decision::kOuter)
      outer_fixed[d.i] = 1;
    else if (d.kind == Decision::kHoleEdge)
      hole_fixed[d.i * nh + d.k] = 1;
  }
  Branching b;
  for (int i = 0; i < m.n; ++i) {
    if (region_fixed[i]) continue;
    double v = HUGE_VAL;
    for (const Region& r : m.regions) v = std::min(v, region_violation(r, q[i]));
    if (v > tol) {
      ++b.count;
      if (b.kind == Decision::kSpacing || b.i < 0 || v > b.amount) {
        b.amount = v;
        b.kind = Decision::kRegion;
        b.i = i;
        // With holes, prefer the small disjunctions: outer pieces, then the edges of a hole
        // piece q_i is strictly inside; the pieces of F only when neither applies.
        if (!m.outer_pieces.empty()) {
          double vo = HUGE_VAL;
          for (const Region& r : m.outer_pieces) vo = std::min(vo, region_violation(r, q[i]));
          if (vo > tol && !outer_fixed[i]) {
            b.kind = Decision::kOuter;
          } else {
            for (size_t h = 0; h < nh; ++h)
              if (!hole_fixed[i * nh + h] && inside_depth(m.hole_pieces[h], q[i]) > tol) {
                b.kind = Decision::kHoleEdge;
                b.k = static_cast<int>(h);
                break;
              }
          }
        }
      }
    }
  }
  for (int i = 0; i < m.n; ++i)
    for (int j = i + 1; j < m.n; ++j) {
      if (pair_fixed[i * m.n + j]) continue;
      const double v = pair_violation(m, q[i], q[j]);
      if (v <= tol) continue;
      ++b.count;
      if (b.i >= 0 && b.kind != Decision::kSpacing) continue;
      if (b.i < 0 || v > b.amount) {
        b.amount = v;
        b.kind = Decision::kSpacing;
        b.i = i;
        b.j = j;
      }
    }
  return b;
}

std::vector<PairViolation> violated_pairs(const Model& m, const std::vector<Decision>& dec,
                                          const std::vector<Vec2>& q, double tol) {
  std::vector<char> fixed(m.n * m.n, 0);
  for (const Decision& d : dec)
    if (d.kind == Decision::kSpacing) fixed[d.i * m.n + d.j] = 1;
  std::vector<PairViolation> cand;
  for (int i = 0; i < m.n; ++i)
    for (int j = i + 1; j < m.n; ++j) {
      if (fixed[i * m.n + j]) continue;
      const double v = pair_violation(m, q[i], q[j]);
      if (v > tol) cand.push_back({v, i, j});
    }
  std::sort(cand.begin(), cand.end(),
            [](const PairViolation& a, const PairViolation& c) { return a.amount > c.amount; });
  return cand;
}

void strong_branching(SearchState& st, const std::vector<Decision>& dec, const OpenNode& node,
                      const std::vector<Vec2>& q, Branching* b) {
  const std::vector<PairViolation> cand =
      violated_pairs(st.model, dec, q, st.s.feasibility_tolerance);
  const size_t limit =
      std::min<size_t>(cand.size(), static_cast<size_t>(st.s.strong_branching_candidates));
  double best_score = -HUGE_VAL;
  for (size_t c = 0; c < limit; ++c) {
    double score = HUGE_VAL;
    for (int k = 0; k < static_cast<int>(st.model.facets.size()); ++k) {
      std::vector<Decision> cdec = dec;
      cdec.push_back({Decision::kSpacing, cand[c].i, cand[c].j, k});
      LpResult lp;
      int rows = 0;
      if (solve_node_lp(st.model, cdec, &node.basis, node.rows, st.s.lp, &lp, &rows,
                        &st.lp_iterations) == LpStatus::kOptimal)
        score = std::min(score, lp.objective);
    }
    if (score > best_score) {
      best_score = score;
      b->i = cand[c].i;
      b->j = cand[c].j;
    }
  }
}

std::vector<Decision> children_of(const Model& m, const Branching& b) {
  std::vector<Decision> children;
  if (b.kind == Decision::kRegion) {
    for (int k = 0; k < static_cast<int>(m.regions.size()); ++k)
      children.push_back({Decision::kRegion, b.i, -1, k});
  } else if (b.kind == Decision::kOuter) {
    for (int k = 0; k < static_cast<int>(m.outer_pieces.size()); ++k)
      children.push_back({Decision::kOuter, b.i, -1, k});
  } else if (b.kind == Decision::kHoleEdge) {
    for (int e = 0; e < static_cast<int>(m.hole_pieces[b.k].size()); ++e)
      children.push_back({Decision::kHoleEdge, b.i, e, b.k});
  } else {
    for (int k = 0; k < static_cast<int>(m.facets.size()); ++k)
      children.push_back({Decision::kSpacing, b.i, b.j, k});
  }
  return children;
}

}  // namespace formbench::milp::detail
