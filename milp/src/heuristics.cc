#include "heuristics.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "branching.h"
#include "node_lp.h"

namespace formbench::milp::detail {

std::vector<double> reduced_costs(const Model& m, const std::vector<Decision>& dec,
                                  const Eigen::VectorXd& dual) {
  return reduced_costs(build_lp<double>(m, dec), dual);
}

std::vector<double> reduced_costs(const LpData<double>& lp, const Eigen::VectorXd& dual) {
  std::vector<double> d = lp.col_cost;
  for (size_t r = 0; r < lp.rows.size() && static_cast<Eigen::Index>(r) < dual.size(); ++r)
    for (const auto& [c, v] : lp.rows[r]) d[c] -= dual[static_cast<Eigen::Index>(r)] * v;
  return d;
}

namespace {

// How far the formation q is from satisfying child decision c (0 when it does).
double child_violation(const Model& m, const Decision& c, const std::vector<Vec2>& q) {
  if (c.kind == Decision::kSpacing) return m.spacing - dot(m.facets[c.k], q[c.i] - q[c.j]);
  if (c.kind == Decision::kRegion) return region_violation(m.regions[c.k], q[c.i]);
  if (c.kind == Decision::kOuter) return region_violation(m.outer_pieces[c.k], q[c.i]);
  const Ring& r = m.hole_pieces[c.k];
  const Vec2 a = r[c.j], b = r[(c.j + 1) % r.size()];
  return std::max(0.0, cross(b - a, q[c.i] - a) / norm(b - a));
}

class FaceSearch {
 public:
  // face_bound: LP points above it are not searched (the root bound for the optimal face,
  // HUGE_VAL for none); guide: disjuncts it satisfies first (may be empty); time_share: the
  // search stops once this share of the time limit has passed.
  FaceSearch(SearchState& st, double face_bound, long budget, const std::vector<Vec2>& guide,
             double time_share)
      : st_(st), face_bound_(face_bound), budget_(budget), guide_(guide), time_share_(time_share) {}

  // parent_factor: the parent's factored basis (children start from it without refactoring).
  bool dfs(std::vector<Decision>& dec, const Basis& parent, int parent_rows,
           const BasisFactor* parent_factor) {
    // At most time_share of the time limit (the face search: half): at N = 200 its LPs average
    // 10-15 ms (rect seed 7: 519 in 5.6 s; seed 3: 630 in 9.6 s; presumably the rows it
    // accumulates with depth, not profiled), and a search that finds nothing must leave the
    // lattice start and the tree their time (rect N = 200 seeds 3, 17: 9.6 s of 10, no
    // formation at all).
    if (stats.nodes >= budget_ || st_.clock.elapsed() > time_share_ * st_.s.time_limit_s)
      return false;
    ++stats.nodes;
    LpResult lp;
    int rows = 0;
    const LpData<double> node_lp = build_lp<double>(st_.model, dec);  // its solve and its factor
    BasisFactor f;  // the solve's final B^-1, for the children
    if (solve_node_lp(node_lp, &parent, parent_rows, st_.s.lp, &lp, &rows, &st_.lp_iterations,
                      parent_factor, &f) != LpStatus::kOptimal)
      return false;
    // Face points all cost the root bound; anything above it is a numerical stray.
    if (face_bound_ < HUGE_VAL &&
        lp.objective > face_bound_ + 1e-9 * std::max(1.0, std::fabs(face_bound_)))
      return false;
    if (lp.objective >= st_.incumbent.value - st_.prune_tolerance()) return false;
    const std::vector<Vec2> q = targets_of(st_.model, lp.x);
    const Branching b = find_violation(st_.model, dec, q, st_.s.feasibility_tolerance);
    if (b.i < 0) {
      st_.incumbent = {lp.objective, dec, lp.x, lp.basis, rows};
      stats.found = true;
      return true;
    }
    std::vector<Decision> children = children_of(st_.model, b);
    std::vector<double> viol(children.size());
    for (size_t c = 0; c < children.size(); ++c) {
      viol[c] = child_violation(st_.model, children[c], q);
      // The guide's disjuncts first (by its violation, then the point's).
      if (!guide_.empty())
        viol[c] += 1e3 * std::max(0.0, child_violation(st_.model, children[c], guide_));
    }
    std::vector<size_t> order(children.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t c) { return viol[a] < viol[c]; });
    const BasisFactor* factor =
        f.rows > 0 || factor_node(node_lp, lp.basis, st_.s.lp, &f) ? &f : nullptr;
    for (size_t c : order) {
      dec.push_back(children[c]);
      const bool found = dfs(dec, lp.basis, rows, factor);
      dec.pop_back();
      if (found) return true;
      if (stats.nodes >= budget_) return false;
    }
    return false;
  }

  HeuristicStats stats;

 private:
  SearchState& st_;
  double face_bound_;
  long budget_;
  const std::vector<Vec2>& guide_;
  double time_share_;
};

// One guided pass from the root towards guide g; true when it ends at a cheaper formation.
bool guided_pass(SearchState& st, const std::vector<Vec2>& g, const Basis& root_basis,
                 int root_rows, HeuristicStats* stats) {
  const Model& m = st.model;
  const double tol = st.s.feasibility_tolerance;
  std::vector<Decision> dec;
  std::vector<char> fixed(m.n, 0);
  Basis basis = root_basis;
  int rows = root_rows;
  for (int round = 0; round < 100 && !st.out_of_time(); ++round) {
    LpResult lp;
    int new_rows = 0;
    ++stats->nodes;
    if (solve_node_lp(m, dec, &basis, rows, st.s.lp, &lp, &new_rows, &st.lp_iterations) !=
        LpStatus::kOptimal)
      return false;
    if (lp.objective >= st.incumbent.value - st.prune_tolerance()) return false;
    basis = std::move(lp.basis);
    rows = new_rows;
    const std::vector<Vec2> q = targets_of(m, lp.x);
    const size_t before = dec.size();
    for (int i = 0; i < m.n; ++i) {
      if (fixed[i]) continue;
      if (!(least_region_violation(m.regions, q[i], tol) > tol)) continue;
      const int k = roomiest_region(m, g[i], 1e-7);
      if (k < 0) return false;
      dec.push_back({Decision::kRegion, i, -1, k});
      fixed[i] = 1;
    }
    for (const PairViolation& p : violated_pairs(m, dec, q, tol)) {
      const int k = widest_facet(m, g[p.i], g[p.j], m.spacing - 1e-7);
      if (k < 0) return false;
      dec.push_back({Decision::kSpacing, p.i, p.j, k});
    }
    if (dec.size() == before) {
      st.incumbent = {lp.objective, dec, lp.x, basis, rows};
      return true;
    }
  }
  return false;
}

}  // namespace

int roomiest_region(const Model& m, Vec2 g, double tol) {
  int best = -1;
  double slack = -HUGE_VAL;
  for (int k = 0; k < static_cast<int>(m.regions.size()); ++k) {
    if (region_violation(m.regions[k], g) > tol) continue;
    const Box& b = m.regions[k].box;
    const double sl = std::min({g.x - b.min.x, b.max.x - g.x, g.y - b.min.y, b.max.y - g.y});
    if (sl > slack) {
      slack = sl;
      best = k;
    }
  }
  return best;
}

int widest_facet(const Model& m, Vec2 a, Vec2 b, double min_apart) {
  int best = -1;
  double apart = -HUGE_VAL;
  for (int k = 0; k < static_cast<int>(m.facets.size()); ++k) {
    const double d = dot(m.facets[k], a - b);
    if (d >= apart) {  // ties: the last such facet
      apart = d;
      best = k;
    }
  }
  return apart >= min_apart ? best : -1;
}

HeuristicStats guided_dive(SearchState& st, const Basis& root_basis, int root_rows, int passes) {
  HeuristicStats stats;
  for (int p = 0; p < passes && st.incumbent.value < HUGE_VAL; ++p) {
    const std::vector<Vec2> g = targets_of(st.model, st.incumbent.x);
    if (!guided_pass(st, g, root_basis, root_rows, &stats)) break;
    stats.found = true;
  }
  return stats;
}

namespace {

// A point inside the root's optimal face (decisions face: its column fixings): the mean of the
// root vertex and the vertices that cost + eps * r picks for a few seeded directions r, those
// that stay on the face. Vertices pile robots up at extreme points; the mean spreads them.
std::vector<Vec2> central_face_point(SearchState& st, const OpenNode& root,
                                     const std::vector<Decision>& face) {
  const Model& m = st.model;
  const LpData<double> data = build_lp<double>(m, face);
  std::vector<Vec2> sum = targets_of(m, root.x);
  if (data.empty) return sum;
  LpProblem p = to_problem(data);
  const Eigen::VectorXd cost = p.cost;
  int k = 1;
  std::uint64_t state = 0x9e3779b97f4a7c15ULL;
  for (int t = 0; t < 8 && !st.out_of_time(); ++t) {
    for (int c = 0; c < p.num_cols(); ++c) {
      state ^= state << 13, state ^= state >> 7, state ^= state << 17;
      p.cost[c] = cost[c] + 1e-3 * (static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5);
    }
    const LpResult r = solve_lp(p, &root.basis, st.s.lp);
    if (r.status != LpStatus::kOptimal) continue;
    const double z = cost.dot(r.x) + data.offset;
    if (z > root.bound + 1e-9 * std::max(1.0, std::fabs(root.bound))) continue;
    const std::vector<Vec2> q = targets_of(m, r.x);
    for (int i = 0; i < m.n; ++i) sum[i] = sum[i] + q[i];
    ++k;
  }
  for (Vec2& v : sum) v = v * (1.0 / k);
  return sum;
}

}  // namespace

HeuristicStats optimal_face_search(SearchState& st, const OpenNode& root, long node_budget) {
  const std::vector<double> d = reduced_costs(st.model, {}, root.dual);
  std::vector<Decision> dec;
  const double tau = 1e-7;
  for (int c = 0; c < static_cast<int>(d.size()); ++c) {
    if (root.basis[c] == VarStatus::kBasic) continue;
    if (d[c] > tau) dec.push_back({Decision::kColumnBound, c, 0, 0, root.x[c]});
    if (d[c] < -tau) dec.push_back({Decision::kColumnBound, c, 1, 0, root.x[c]});
  }
  if (st.guide.empty()) st.guide = central_face_point(st, root, dec);
  FaceSearch search(st, root.bound, node_budget, st.guide, 0.5);
  search.dfs(dec, root.basis, root.rows, nullptr);
  return search.stats;
}

namespace {

// The robots of the neighbourhood around centre: the window robots nearest to it in q (L-inf,
// ties by index).
std::vector<char> window_around(const std::vector<Vec2>& q, int centre, int window) {
  const int n = static_cast<int>(q.size());
  auto dist = [&](int i) {
    return std::max(std::fabs(q[i].x - q[centre].x), std::fabs(q[i].y - q[centre].y));
  };
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::nth_element(idx.begin(), idx.begin() + (window - 1), idx.end(), [&](int a, int b) {
    const double da = dist(a), db = dist(b);
    return da < db || (da == db && a < b);
  });
  std::vector<char> free(n, 0);
  for (int t = 0; t < window; ++t) free[idx[t]] = 1;
  return free;
}

// The decisions that keep every robot outside free where the formation q has it: the region
// with the most slack, and for each pair closer than twice the spacing (close_pairs with a
// violation above -s; for K = 4, L-infinity distance below 2 s) the facet along which it is
// farthest apart. False when q leaves no such decision (it is outside F, or a pair is closer
// than the spacing).
bool keep_the_rest(const Model& m, const std::vector<Vec2>& q, const std::vector<char>& free,
                   std::vector<Decision>* dec) {
  for (int i = 0; i < m.n; ++i) {
    if (free[i]) continue;
    const int k = roomiest_region(m, q[i], 1e-7);
    if (k < 0) return false;
    dec->push_back({Decision::kRegion, i, -1, k});
  }
  for (const PairViolation& p : close_pairs(m, {}, q, -m.spacing)) {
    if (free[p.i] || free[p.j]) continue;
    const int k = widest_facet(m, q[p.i], q[p.j], m.spacing - 1e-7);
    if (k < 0) return false;
    dec->push_back({Decision::kSpacing, p.i, p.j, k});
  }
  return true;
}

}  // namespace

HeuristicStats neighbourhood_search(SearchState& st, const Basis& root_basis, int root_rows,
                                    const Eigen::VectorXd& root_x, const Eigen::VectorXd& root_dual,
                                    long lp_budget) {
  HeuristicStats stats;
  const Model& m = st.model;
  if (st.incumbent.value == HUGE_VAL || m.n < kNeighbourhoodMinRobots) return stats;
  const std::vector<double> d = reduced_costs(m, {}, root_dual);
  const std::vector<Vec2> no_guide;
  std::vector<char> tried(m.n, 0);
  // The incumbent's targets and each robot's share of incumbent - root bound at the root's
  // reduced costs (what it pays above the root point); both change only with the incumbent.
  std::vector<Vec2> q;
  std::vector<double> excess(m.n);
  auto take_incumbent = [&] {
    q = targets_of(m, st.incumbent.x);
    for (int i = 0; i < m.n; ++i) {
      excess[i] = 0;
      for (int c = 4 * i; c < 4 * i + 4; ++c) excess[i] += d[c] * (st.incumbent.x[c] - root_x[c]);
    }
  };
  take_incumbent();
  while (stats.nodes < lp_budget &&
         st.clock.elapsed() <= kNeighbourhoodTimeShare * st.s.time_limit_s) {
    // The centre: the robot, not tried since the last improvement, that pays most.
    int centre = -1;
    for (int i = 0; i < m.n; ++i)
      if (!tried[i] && (centre < 0 || excess[i] > excess[centre])) centre = i;
    if (centre < 0) break;  // every window tried: a local optimum
    tried[centre] = 1;
    const std::vector<char> free = window_around(q, centre, kNeighbourhoodWindow);
    std::vector<Decision> dec;
    if (!keep_the_rest(m, q, free, &dec)) continue;
    FaceSearch search(st, HUGE_VAL, std::min(kNeighbourhoodLps, lp_budget - stats.nodes), no_guide,
                      kNeighbourhoodTimeShare);
    search.dfs(dec, root_basis, root_rows, nullptr);
    stats.nodes += search.stats.nodes;
    if (search.stats.found) {
      stats.found = true;
      std::fill(tried.begin(), tried.end(), 0);
      take_incumbent();
    }
  }
  return stats;
}

}  // namespace formbench::milp::detail
