#include "branching.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

// Robot i's region disjunction when q_i lies outside F (i < 0 otherwise). With holes, the
// small disjunctions first: outer pieces, then the edges of a hole piece q_i is strictly
// inside; the pieces of F only when neither applies. hole_fixed: robot i's row of flags.
Branching region_branching(const Model& m, const std::vector<Vec2>& q, int i, bool outer_fixed,
                           const char* hole_fixed, double tol);

// How far q lies outside box b (0 inside).
double box_violation(const Box& b, Vec2 q) {
  return std::max({b.min.x - q.x, q.x - b.max.x, b.min.y - q.y, q.y - b.max.y, 0.0});
}

// The larger of v (r's box violation) and how far q lies outside r's ring edges.
double ring_violation(const Region& r, Vec2 q, double v) {
  const size_t k = r.ring.size();
  const bool cached = r.edge_length.size() == k;
  for (size_t e = 0; e < k; ++e) {
    const Vec2 a = r.ring[e], b = r.ring[(e + 1) % k];
    const Vec2 ed = b - a;
    const double len = cached ? r.edge_length[e] : norm(ed);
    if (len == 0) continue;
    v = std::max(v, -cross(ed, q - a) / len);
  }
  return v;
}

}  // namespace

double region_violation(const Region& r, Vec2 q) {
  return ring_violation(r, q, box_violation(r.box, q));
}

double least_region_violation(const std::vector<Region>& regions, Vec2 q, double tol) {
  double v = HUGE_VAL;
  for (const Region& r : regions) {
    // region_violation is at least the box's: a region whose box alone is no closer cannot
    // lower v (a 20,000-vertex star has thousands of pieces, each tested for every robot).
    const double box = box_violation(r.box, q);
    if (box >= v) continue;
    v = std::min(v, ring_violation(r, q, box));
    if (v <= tol) break;  // inside F: the amount is not used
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

namespace {

Branching region_branching(const Model& m, const std::vector<Vec2>& q, int i, bool outer_fixed,
                           const char* hole_fixed, double tol) {
  Branching b;
  const double v = least_region_violation(m.regions, q[i], tol);
  if (!(v > tol)) return b;
  b.amount = v;
  b.kind = Decision::kRegion;
  b.i = i;
  if (m.outer_pieces.empty()) return b;
  const double vo = least_region_violation(m.outer_pieces, q[i], tol);
  if (vo > tol && !outer_fixed) {
    b.kind = Decision::kOuter;
    return b;
  }
  for (size_t h = 0; h < m.hole_pieces.size(); ++h)
    if (!hole_fixed[h] && inside_depth(m.hole_pieces[h], q[i]) > tol) {
      b.kind = Decision::kHoleEdge;
      b.k = static_cast<int>(h);
      break;
    }
  return b;
}

}  // namespace

namespace {

// How far apart along x two robots can be and still violate the spacing by more than tol: the
// x-extent of the spacing polygon {d : n_k . d <= s for every k} (at a vertex: two facets'
// lines meet), widened so that a pair farther apart is apart by the floating-point test as
// well. HUGE_VAL when the normals leave an angular gap of pi (an unbounded polygon).
double spacing_reach_x(const Model& m, double tol) {
  const std::vector<Vec2>& f = m.facets;
  if (f.empty()) return HUGE_VAL;
  std::vector<double> angle;
  for (const Vec2& n : f) angle.push_back(std::atan2(n.y, n.x));
  std::sort(angle.begin(), angle.end());
  double gap = angle.front() + 2 * M_PI - angle.back();
  for (size_t k = 1; k < angle.size(); ++k) gap = std::max(gap, angle[k] - angle[k - 1]);
  if (gap >= M_PI - 1e-9) return HUGE_VAL;
  const double s = m.spacing, slack = 1e-9 * (std::fabs(s) + 1);
  double reach = 0;
  for (size_t a = 0; a < f.size(); ++a)
    for (size_t b = a + 1; b < f.size(); ++b) {
      const double det = cross(f[a], f[b]);
      if (std::fabs(det) < 1e-12) continue;
      const Vec2 d{s * (f[b].y - f[a].y) / det, s * (f[a].x - f[b].x) / det};  // both tight
      bool vertex = true;
      for (const Vec2& n : f) vertex = vertex && dot(n, d) <= s + slack;
      if (vertex) reach = std::max(reach, std::fabs(d.x));
    }
  // A negative tol asks for pairs up to (s - tol) apart: the polygon scaled by (s - tol) / s.
  const double scale = tol < 0 && s > 0 ? (s - tol) / s : 1.0;
  return reach * scale * (1 + 1e-6) + slack + std::fabs(tol);
}

}  // namespace

std::vector<PairViolation> close_pairs(const Model& m, const std::vector<Decision>& dec,
                                       const std::vector<Vec2>& q, double tol) {
  std::vector<int64_t> fixed;
  for (const Decision& d : dec)
    if (d.kind == Decision::kSpacing) fixed.push_back(static_cast<int64_t>(d.i) * m.n + d.j);
  std::sort(fixed.begin(), fixed.end());
  std::vector<PairViolation> out;
  auto test = [&](int i, int j) {
    if (std::binary_search(fixed.begin(), fixed.end(), static_cast<int64_t>(i) * m.n + j)) return;
    const double v = pair_violation(m, q[i], q[j]);
    if (v > tol) out.push_back({v, i, j});
  };
  const double reach = spacing_reach_x(m, tol);
  bool finite = true;
  for (const Vec2& p : q) finite = finite && std::isfinite(p.x);
  if (reach == HUGE_VAL || !finite) {  // every pair (a NaN or infinite x cannot be sorted by)
    for (int i = 0; i < m.n; ++i)
      for (int j = i + 1; j < m.n; ++j) test(i, j);
    return out;
  }
  std::vector<int> order(m.n);
  for (int i = 0; i < m.n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return q[a].x < q[b].x || (q[a].x == q[b].x && a < b); });
  for (size_t a = 0; a < order.size(); ++a)
    for (size_t b = a + 1; b < order.size() && q[order[b]].x - q[order[a]].x < reach; ++b)
      test(std::min(order[a], order[b]), std::max(order[a], order[b]));
  std::sort(out.begin(), out.end(), [](const PairViolation& a, const PairViolation& b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  });
  return out;
}

Branching find_violation(const Model& m, const std::vector<Decision>& dec,
                         const std::vector<Vec2>& q, double tol) {
  const size_t nh = m.hole_pieces.size();
  std::vector<char> region_fixed(m.n, 0), outer_fixed(m.n, 0), hole_fixed(m.n * nh, 0);
  for (const Decision& d : dec) {
    if (d.kind == Decision::kRegion)
      region_fixed[d.i] = 1;
    else if (d.kind == Decision::kOuter)
      outer_fixed[d.i] = 1;
    else if (d.kind == Decision::kHoleEdge)
      hole_fixed[d.i * nh + d.k] = 1;
  }
  Branching b;
  for (int i = 0; i < m.n; ++i) {
    if (region_fixed[i]) continue;
    const Branching r = region_branching(m, q, i, outer_fixed[i], hole_fixed.data() + i * nh, tol);
    if (r.i < 0) continue;
    ++b.count;
    if (b.kind == Decision::kSpacing || b.i < 0 || r.amount > b.amount) {
      const int count = b.count;
      b = r;
      b.count = count;
    }
  }
  for (const PairViolation& p : close_pairs(m, dec, q, tol)) {
    ++b.count;
    if (b.i >= 0 && b.kind != Decision::kSpacing) continue;
    if (b.i < 0 || p.amount > b.amount) {
      b.amount = p.amount;
      b.kind = Decision::kSpacing;
      b.i = p.i;
      b.j = p.j;
    }
  }
  return b;
}

std::vector<PairViolation> violated_pairs(const Model& m, const std::vector<Decision>& dec,
                                          const std::vector<Vec2>& q, double tol) {
  std::vector<PairViolation> cand = close_pairs(m, dec, q, tol);
  std::sort(cand.begin(), cand.end(),
            [](const PairViolation& a, const PairViolation& c) { return a.amount > c.amount; });
  return cand;
}

namespace {

// Up to limit region candidates (most violated robots first) and limit spacing candidates
// (most violated pairs first) of the node with decisions dec at point q.
std::vector<Branching> candidates(const Model& m, const std::vector<Decision>& dec,
                                  const std::vector<Vec2>& q, double tol, size_t limit) {
  const size_t nh = m.hole_pieces.size();
  std::vector<char> region_fixed(m.n, 0), outer_fixed(m.n, 0), hole_fixed(m.n * nh, 0);
  for (const Decision& d : dec) {
    if (d.kind == Decision::kRegion)
      region_fixed[d.i] = 1;
    else if (d.kind == Decision::kOuter)
      outer_fixed[d.i] = 1;
    else if (d.kind == Decision::kHoleEdge)
      hole_fixed[d.i * nh + d.k] = 1;
  }
  std::vector<Branching> regions;
  for (int i = 0; i < m.n; ++i) {
    if (region_fixed[i]) continue;
    const Branching r = region_branching(m, q, i, outer_fixed[i], hole_fixed.data() + i * nh, tol);
    if (r.i >= 0) regions.push_back(r);
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const Branching& a, const Branching& c) { return a.amount > c.amount; });
  if (regions.size() > limit) regions.resize(limit);
  const std::vector<PairViolation> pairs = violated_pairs(m, dec, q, tol);
  for (size_t c = 0; c < pairs.size() && c < limit; ++c) {
    Branching b;
    b.amount = pairs[c].amount;
    b.kind = Decision::kSpacing;
    b.i = pairs[c].i;
    b.j = pairs[c].j;
    regions.push_back(b);
  }
  return regions;
}

}  // namespace

std::vector<ChildLp> solve_children(const SearchState& st, const std::vector<Decision>& base,
                                    const ChildProblems& problems, const OpenNode& node,
                                    const Branching& b, long* iterations, const BasisFactor* factor,
                                    bool* stopped) {
  std::vector<ChildLp> out;
  for (const Decision& c : children_of(st.model, b)) {
    if (stopped && st.out_of_time()) {
      *stopped = true;
      return out;
    }
    ChildLp ch;
    ch.decision = c;
    std::vector<Decision> cdec = base;
    cdec.push_back(c);
    ch.status = solve_child_lp(problems, cdec, &node.basis, node.rows, st.s.lp, &ch.lp, &ch.rows,
                               iterations, factor, &ch.factor);
    out.push_back(std::move(ch));
  }
  return out;
}

namespace {

// The gap a child's bound rise is measured against: the incumbent's distance to the node's
// bound (at least 1e-9), or 1 % of the bound (at least 1e-6) without an incumbent.
double subtree_gap(const SearchState& st, const OpenNode& node) {
  const double inc = st.incumbent.value;
  return inc < HUGE_VAL ? std::max(inc - node.bound, 1e-9)
                        : std::max(1e-2 * std::fabs(node.bound), 1e-6);
}

// The subtrees an open child whose bound rises by delta is expected to leave (capped at 1e6).
double open_subtrees(double gap, double delta) {
  return std::min(1e6, gap / std::max(delta, 1e-6 * gap));
}

}  // namespace

double estimated_subtrees(const SearchState& st, const OpenNode& node,
                          const std::vector<ChildLp>& children) {
  const double inc = st.incumbent.value;
  const double gap = subtree_gap(st, node);
  double cost = 0;
  for (const ChildLp& c : children) {
    if (c.status == LpStatus::kInfeasible) continue;
    if (c.status != LpStatus::kOptimal) {
      cost += 1e6;
      continue;
    }
    if (inc < HUGE_VAL && c.lp.objective >= inc - st.prune_tolerance()) continue;
    cost += open_subtrees(gap, std::max(c.lp.objective - node.bound, 0.0));
  }
  return cost;
}

namespace {

// One key per candidate: kind, robot and the pair's other robot (or the hole piece).
std::uint64_t pseudocost_key(const Branching& b) {
  const int second = b.kind == Decision::kSpacing ? b.j : (b.kind == Decision::kHoleEdge ? b.k : 0);
  return (static_cast<std::uint64_t>(b.i) << 35) | (static_cast<std::uint64_t>(second) << 3) |
         static_cast<std::uint64_t>(b.kind);
}

// The children's bound rises over node of candidate b (violation b.amount), for its pseudocost.
void observe(const OpenNode& node, const Branching& b, const std::vector<ChildLp>& children,
             BranchChoice* choice) {
  if (b.amount <= 0) return;
  PseudocostObservation o{pseudocost_key(b), {}};
  for (const ChildLp& c : children) {
    if (c.status == LpStatus::kInfeasible)
      o.children.push_back({true, 0.0});
    else if (c.status == LpStatus::kOptimal)
      o.children.push_back({false, std::max(c.lp.objective - node.bound, 0.0) / b.amount});
    else
      o.children.push_back({false, std::nan("")});  // neither: not counted
  }
  choice->observations.push_back(std::move(o));
}

// estimated_subtrees from b's pseudocost (its mean rises times b.amount); false when b has fewer
// than reliable observations.
bool estimated_from_pseudocost(const SearchState& st, const OpenNode& node, const Branching& b,
                               int reliable, double* cost) {
  const auto it = st.pseudocosts.find(pseudocost_key(b));
  if (it == st.pseudocosts.end() || it->second.observations < reliable) return false;
  const double inc = st.incumbent.value;
  const double gap = subtree_gap(st, node);
  double sum = 0;
  for (const Pseudocost::Child& c : it->second.child) {
    if (c.feasible == 0) continue;  // never seen open: counts as closing
    const double open = static_cast<double>(c.feasible) / (c.feasible + c.infeasible);
    const double delta = c.rise_sum / c.feasible * b.amount;
    if (inc < HUGE_VAL && node.bound + delta >= inc - st.prune_tolerance()) continue;
    sum += open * open_subtrees(gap, delta);
  }
  *cost = sum;
  return true;
}

}  // namespace

void record_observations(SearchState& st, const BranchChoice& choice) {
  for (const PseudocostObservation& o : choice.observations) {
    Pseudocost& pc = st.pseudocosts[o.key];
    if (pc.child.size() != o.children.size())
      pc = {0, std::vector<Pseudocost::Child>(o.children.size())};
    for (size_t c = 0; c < o.children.size(); ++c) {
      const auto [infeasible, rise] = o.children[c];
      if (infeasible) {
        ++pc.child[c].infeasible;
      } else if (!std::isnan(rise)) {
        pc.child[c].rise_sum += rise;
        ++pc.child[c].feasible;
      }
    }
    ++pc.observations;
  }
}

BranchChoice choose_branching(const SearchState& st, const std::vector<Decision>& base,
                              const LpData<double>& base_lp, const OpenNode& node,
                              const std::vector<Vec2>& q, const Branching& first) {
  BranchChoice best;
  best.b = first;
  // The node's LP (built once, BranchAndBound::branch): its factor and its children's problems
  // come from it.
  const ChildProblems problems(st.model, base_lp, base.size());
  // The node's own factor when its solve kept one (the dive child, BranchAndBound::branch; bound
  // tightenings change no row, so its B^-1 is the node problem's), else factored here.
  BasisFactor f;
  const BasisFactor* factor = nullptr;
  if (node.factor && node.factor->rows == problems.base().num_rows() &&
      node.factor->basis == node.basis)
    factor = node.factor.get();
  else if (factor_node(problems, node.basis, st.s.lp, &f))
    factor = &f;
  const size_t limit = static_cast<size_t>(st.s.strong_branching_candidates);
  if (limit <= 1) {
    best.children =
        solve_children(st, base, problems, node, first, &best.lp_iterations, factor, &best.stopped);
    return best;
  }
  const int reliable = static_cast<int>(st.s.branching_reliability);
  double best_cost = HUGE_VAL;
  for (const Branching& b : candidates(st.model, base, q, st.s.feasibility_tolerance, limit)) {
    double cost = 0;
    if (reliable > 0 && estimated_from_pseudocost(st, node, b, reliable, &cost)) {
      if (cost < best_cost) {
        best_cost = cost;
        best.b = b;
        best.children.clear();  // solved below
      }
    } else {
      std::vector<ChildLp> ch =
          solve_children(st, base, problems, node, b, &best.lp_iterations, factor, &best.stopped);
      if (best.stopped) return best;
      if (reliable > 0) observe(node, b, ch, &best);
      cost = estimated_subtrees(st, node, ch);
      if (cost < best_cost) {
        best_cost = cost;
        best.b = b;
        best.children = std::move(ch);
      }
    }
    if (cost == 0) break;  // every child closes
  }
  if (best.children.empty()) {
    best.children = solve_children(st, base, problems, node, best.b, &best.lp_iterations, factor,
                                   &best.stopped);
    if (best.stopped) return best;
    if (reliable > 0) observe(node, best.b, best.children, &best);
  }
  return best;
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
