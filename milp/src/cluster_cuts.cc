#include "cluster_cuts.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <tuple>
#include <utility>

#include "branching.h"
#include "exact.h"
#include "node_lp.h"
#include "symmetry.h"

namespace formbench::milp::detail {

namespace {

// The model of cluster robots alone: the same footprint, every slanted hull edge a row of
// every robot, the order rows among them (a class's members in C keep their chain order, the
// order being transitive), no centroid rows, objective sum |p - q|_1 - lambda . q.
Model cluster_model(const Model& m, const std::vector<int>& robots, Vec2 lambda) {
  Model s;
  s.n = static_cast<int>(robots.size());
  s.spacing = m.spacing;
  s.com = m.com;
  s.bbox = m.bbox;
  s.regions = m.regions;
  s.outer_pieces = m.outer_pieces;
  s.hole_pieces = m.hole_pieces;
  s.facets = m.facets;
  s.hull = m.hull;
  std::vector<int> local(m.n, -1);
  for (int k = 0; k < s.n; ++k) {
    local[robots[k]] = k;
    s.start.push_back(m.start[robots[k]]);
    s.anchor.push_back(m.anchor[robots[k]]);
  }
  const size_t h = s.hull.size();
  if (h >= 3)
    for (int k = 0; k < s.n; ++k)
      for (size_t e = 0; e < h; ++e) {
        const Vec2 a = s.hull[e], b = s.hull[(e + 1) % h];
        if (a.x != b.x && a.y != b.y) s.hull_cuts.push_back({k, static_cast<int>(e)});
      }
  for (const OrderChain& chain : order_chains(m)) {
    int prev = -1;
    for (int i : chain.robots) {
      if (local[i] < 0) continue;
      if (prev >= 0) s.order_rows.push_back({prev, local[i], chain.c});
      prev = local[i];
    }
  }
  s.centroid_rows = false;
  s.lambda = lambda;
  return s;
}

struct SubNode {
  std::vector<Decision> dec;
  Basis basis;
  int rows = 0;
  double bound = 0;
  Eigen::VectorXd dual;
  Branching b;
};

}  // namespace

double cluster_bound(const Model& m, const std::vector<int>& robots, Vec2 lambda, long node_limit,
                     const LpSettings& lps, const std::function<bool()>& out_of_time,
                     long* lp_count, std::vector<Vec2>* best, double give_up_at, bool* gave_up,
                     bool* limited, int width, WorkerPool* pool) {
  const Model sm = cluster_model(m, robots, lambda);
  // The interval rows (a robot's hull rows, the order rows, each decision's rows) built once,
  // for every closed leaf's safe bound.
  IntervalRowsCache interval_rows;
  const double tol = 1e-9;
  double lower = HUGE_VAL, upper = HUGE_VAL;
  bool failed = false;
  long iterations = 0;
  std::vector<SubNode> nodes;
  using Entry = std::pair<double, size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  // A closed leaf's safe bound; an LP proven infeasible closes at +infinity, an unproven one
  // gets the bound of the zero dual (every column is boxed).
  auto closed = [&](const std::vector<Decision>& dec, const LpResult& r, LpStatus status,
                    int rows) {
    double b;
    if (status == LpStatus::kInfeasible) {
      b = safe_infeasibility(sm, dec, r.row_dual, &interval_rows);
      if (b != HUGE_VAL) b = safe_bound(sm, dec, Eigen::VectorXd::Zero(rows), &interval_rows);
    } else {
      b = safe_bound(sm, dec, r.row_dual, &interval_rows);
    }
    lower = std::min(lower, b);
  };
  auto admit = [&](std::vector<Decision> dec, LpResult& r, LpStatus status, int rows) {
    ++*lp_count;
    if (status == LpStatus::kInfeasible) return closed(dec, r, status, rows);
    if (status != LpStatus::kOptimal) {
      failed = true;
      return;
    }
    if (r.objective >= upper - tol) return closed(dec, r, status, rows);
    const Branching b = find_violation(sm, dec, targets_of(sm, r.x), tol);
    if (b.i < 0) {
      upper = r.objective;
      if (best) *best = targets_of(sm, r.x);
      return closed(dec, r, status, rows);
    }
    nodes.push_back(
        {std::move(dec), std::move(r.basis), rows, r.objective, std::move(r.row_dual), b});
    queue.push({nodes.back().bound, nodes.size() - 1});
  };
  {
    LpResult r;
    int rows = 0;
    const LpStatus status = solve_node_lp(sm, {}, nullptr, 0, lps, &r, &rows, &iterations);
    admit({}, r, status, rows);
  }
  long used = 1;
  // Batches of up to `width` nodes, best bound first: the nodes' children are solved at once
  // (on pool's threads when given; each node's own LP built and its basis factored once, not
  // once per child: the children's problems extend its, ChildProblems, and start from the
  // factor), then admitted node by node. A node is expanded whole or not at all (then its own
  // bound counts, below). width 1: one node at a time.
  struct Expansion {
    SubNode node;
    std::vector<Decision> children;
    std::vector<std::vector<Decision>> decisions;  // per child: the node's, then its own
    std::vector<LpResult> r;
    std::vector<LpStatus> status;
    std::vector<int> rows;
    long iterations = 0;
  };
  std::vector<Expansion> batch;
  auto expand = [&](int k) {
    Expansion& e = batch[static_cast<size_t>(k)];
    const ChildProblems problems(sm, build_lp<double>(sm, e.node.dec), e.node.dec.size());
    BasisFactor f;
    const BasisFactor* factor = factor_node(problems, e.node.basis, lps, &f) ? &f : nullptr;
    const size_t n = e.children.size();
    e.decisions.resize(n);
    e.r.resize(n);
    e.status.resize(n);
    e.rows.resize(n);
    for (size_t c = 0; c < n; ++c) {
      e.decisions[c] = e.node.dec;
      e.decisions[c].push_back(e.children[c]);
      e.status[c] = solve_child_lp(problems, e.decisions[c], &e.node.basis, e.node.rows, lps,
                                   &e.r[c], &e.rows[c], &e.iterations, factor);
    }
  };
  bool budget = false;  // the best open node does not fit in the LP budget
  while (!budget && !queue.empty() && !failed && used < node_limit && !out_of_time() &&
         upper > give_up_at) {
    batch.clear();
    long planned = used;
    while (batch.size() < static_cast<size_t>(std::max(width, 1)) && !queue.empty()) {
      const size_t id = queue.top().second;
      std::vector<Decision> children = children_of(sm, nodes[id].b);
      if (planned + static_cast<long>(children.size()) > node_limit) {
        budget = true;
        break;
      }
      queue.pop();
      SubNode node = std::move(nodes[id]);
      if (node.bound >= upper - tol) {
        lower = std::min(lower, safe_bound(sm, node.dec, node.dual, &interval_rows));
        if (out_of_time()) break;
        continue;
      }
      planned += static_cast<long>(children.size());
      batch.push_back({std::move(node), std::move(children), {}, {}, {}, {}, 0});
    }
    if (pool && batch.size() > 1)
      pool->run(static_cast<int>(batch.size()), expand);
    else
      for (size_t k = 0; k < batch.size(); ++k) expand(static_cast<int>(k));
    for (Expansion& e : batch) {
      iterations += e.iterations;
      for (size_t c = 0; c < e.children.size(); ++c) {
        ++used;
        admit(std::move(e.decisions[c]), e.r[c], e.status[c], e.rows[c]);
      }
    }
  }
  if (gave_up) *gave_up = upper <= give_up_at;
  if (limited) *limited = !failed && upper > give_up_at && !queue.empty();
  if (failed) return -HUGE_VAL;
  while (!queue.empty()) {  // node limit: the open nodes' own bounds
    const SubNode& node = nodes[queue.top().second];
    queue.pop();
    lower = std::min(lower, safe_bound(sm, node.dec, node.dual, &interval_rows));
  }
  return lower;
}

namespace {

// The clusters of the LP point q: connected groups of the pairs closer than the spacing, at
// most max_size robots each (breadth first from the robot with the most conflicts), and
// robots outside F alone.
std::vector<std::vector<int>> clusters(const Model& m, const std::vector<Vec2>& q, double tol,
                                       size_t max_size) {
  std::vector<std::vector<int>> adj(m.n);
  for (const PairViolation& p : violated_pairs(m, {}, q, tol)) {
    adj[p.i].push_back(p.j);
    adj[p.j].push_back(p.i);
  }
  std::vector<char> seen(m.n, 0);
  std::vector<std::vector<int>> out;
  std::vector<int> order(m.n);
  for (int i = 0; i < m.n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return adj[a].size() > adj[b].size(); });
  for (int i : order) {
    if (seen[i]) continue;
    if (adj[i].empty()) {
      if (least_region_violation(m.regions, q[i], tol) > tol) out.push_back({i});
      seen[i] = 1;
      continue;
    }
    std::vector<int> comp = {i};
    seen[i] = 1;
    for (size_t h = 0; h < comp.size() && comp.size() < max_size; ++h)
      for (int j : adj[comp[h]])
        if (!seen[j] && comp.size() < max_size) {
          seen[j] = 1;
          comp.push_back(j);
        }
    std::sort(comp.begin(), comp.end());
    out.push_back(std::move(comp));
  }
  return out;
}

// The left side of cluster C's row at the LP point x, from the columns (a + b may exceed
// |X - m| once a cut is in: the LP can meet a cut by paying for it without moving anything).
double cluster_value(const Model& m, const std::vector<int>& robots, Vec2 lambda,
                     const Eigen::VectorXd& x) {
  double v = 0;
  for (int i : robots)
    for (int c = 0; c < 2; ++c) {
      const double l = c == 0 ? lambda.x : lambda.y;
      const double p = c == 0 ? m.start[i].x : m.start[i].y;
      const double a = c == 0 ? m.anchor[i].x : m.anchor[i].y;
      v += (1.0 - l) * x[col_a(i, c)] + (1.0 + l) * x[col_b(i, c)] + std::fabs(p - a) - l * a;
    }
  return v;
}

// z_C(lambda) through a cache: the rounds meet the same clusters at the same duals again (the
// duals rarely move), and the search is the cost. The searches a loop over clusters will ask
// for can be run beforehand on the search's threads (prefetch): each is a function of its
// cluster, lambda, budget and Settings::parallel_nodes alone (cluster_model holds no cut rows),
// so get() answers the same either way.
class ClusterBounds {
 public:
  using Entry = ClusterBoundCache::Entry;
  // A search get() may be asked for: give_up_at and scale as get()'s.
  struct Request {
    std::vector<int> robots;
    Vec2 lambda;
    double give_up_at = -HUGE_VAL;
    long scale = 1;
  };
  ClusterBounds(SearchState& st, long node_limit, ClusterBoundCache* cache, ClusterCutStats* stats)
      : st_(st), node_limit_(node_limit), cache_(*cache), stats_(stats) {}
  // give_up_at: the search may stop at a placement of that value or less (then the entry is
  // not kept: its z is weaker than the budget gives).
  // scale: the search's budget in multiples of node_limit.
  Entry get(const std::vector<int>& robots, Vec2 lambda, double give_up_at = -HUGE_VAL,
            long scale = 1) {
    const Request r{robots, lambda, give_up_at, scale};
    auto [it, fresh] = cache_.entries.try_emplace(cache_key(r));
    if (!fresh) return it->second;
    Search done;
    const auto p = prefetched_.find(prefetch_key(r));
    if (p != prefetched_.end()) {
      done = std::move(p->second);
      prefetched_.erase(p);
    } else {
      done = search(r);
    }
    it->second = done.entry;
    stats_->lps += done.lps;
    Entry e = it->second;
    if (done.gave_up) cache_.entries.erase(it);
    return e;
  }
  // The entry get(r) would return when it is known without a search (cached or prefetched).
  const Entry* known(const Request& r) const {
    const auto it = cache_.entries.find(cache_key(r));
    if (it != cache_.entries.end()) return &it->second;
    const auto p = prefetched_.find(prefetch_key(r));
    return p != prefetched_.end() ? &p->second.entry : nullptr;
  }
  // Runs the requests that get() would search, on the search's threads, for get() to take.
  // Only with one node per batch: with more, each search expands its batches on the threads
  // itself, which pays more here (a round's or an incumbent's cost is mostly one cluster's
  // search; scene N = 20 seed 7 at W = 2, T = 2: 0.154 s with the searches prefetched, 0.127 s
  // with them batched).
  void prefetch(const std::vector<Request>& requests) {
    if (!st_.pool || st_.pool->threads() < 2 || st_.s.parallel_nodes > 1) return;
    std::vector<const Request*> todo;
    std::set<PrefetchKey> seen;
    for (const Request& r : requests)
      if (!known(r) && seen.insert(prefetch_key(r)).second) todo.push_back(&r);
    if (todo.size() < 2) return;  // get() searches it as soon
    std::vector<Search> out(todo.size());
    st_.pool->run(static_cast<int>(todo.size()), [&](int k) { out[k] = search(*todo[k], true); });
    for (size_t k = 0; k < todo.size(); ++k)
      prefetched_.emplace(prefetch_key(*todo[k]), std::move(out[k]));
  }

 private:
  using CacheKey = std::tuple<std::vector<int>, double, double, long>;
  using PrefetchKey = std::tuple<std::vector<int>, double, double, long, double>;
  struct Search {
    Entry entry;
    long lps = 0;
    bool gave_up = false;
  };
  CacheKey cache_key(const Request& r) const {
    return {r.robots, r.lambda.x, r.lambda.y, node_limit_ * r.scale};
  }
  PrefetchKey prefetch_key(const Request& r) const {
    return {r.robots, r.lambda.x, r.lambda.y, node_limit_ * r.scale, r.give_up_at};
  }
  // The cluster's own search (reads st_ only: safe on any thread), with Settings::parallel_nodes
  // nodes at once, on the search's threads unless it runs on one of them already (prefetch:
  // the pool runs one loop at a time).
  Search search(const Request& r, bool on_pool = false) const {
    Search s;
    s.entry.z = cluster_bound(
        st_.model, r.robots, r.lambda, node_limit_ * r.scale, st_.s.lp,
        [this] { return st_.out_of_time(); }, &s.lps, &s.entry.best, r.give_up_at, &s.gave_up,
        &s.entry.limited, static_cast<int>(st_.s.parallel_nodes), on_pool ? nullptr : st_.pool);
    return s;
  }

  SearchState& st_;
  long node_limit_;
  ClusterBoundCache& cache_;
  ClusterCutStats* stats_;
  std::map<PrefetchKey, Search> prefetched_;
};

// Whether a row with right-hand side z cuts off a point whose left side is value.
bool row_violated(double z, double value) { return z > value + 1e-7 * (1 + std::fabs(z)); }

// The row of cluster c at the centroid duals when the LP point x violates it, else the row at
// half of them: at the duals a move along the centroid shift costs nothing (its unit cost is the
// dual), so a cluster of robots that start close together (rect, star) spreads for free along
// the shift and its row is no cut; at half the duals every move costs, and the row is the
// spreading's cost that the shift does not pay for (rect N = 100: 14 -> 16 of 20 proven). Any
// lambda gives a valid row. *guide: the cluster's cheapest placement at the duals; *limited
// (when given): whether the search at the duals stopped at its LP budget. Returns false when
// neither row is violated.
bool violated_row(ClusterBounds& zc, const Model& m, const std::vector<int>& c, Vec2 lambda,
                  const Eigen::VectorXd& x, ClusterCut* cut, std::vector<Vec2>* guide,
                  bool give_up = false, bool* limited = nullptr) {
  // The row at lam (x's value of its left side: the search's give-up point when give_up).
  auto row_at = [&](Vec2 lam) {
    const double at_x = cluster_value(m, c, lam, x);
    const ClusterBounds::Entry e = zc.get(c, lam, give_up ? at_x : -HUGE_VAL);
    *cut = {c, lam, e.z};
    return std::make_tuple(row_violated(e.z, at_x), e.best, e.limited);
  };
  const auto [cuts, best, limited_at_lambda] = row_at(lambda);
  *guide = best;
  if (limited) *limited = limited_at_lambda;
  if (cuts) return true;
  if (lambda.x == 0 && lambda.y == 0) return false;
  return std::get<0>(row_at(lambda * 0.5));
}

// The searches violated_row(zc, m, c, lambda, x, ..., give_up) asks for over the groups, run
// beforehand on the search's threads (ClusterBounds::prefetch): at lambda, then at half of it
// for the groups whose row at lambda is not violated; with retry_limited, the search at 10
// times the budget for the groups of retry_limited[k] whose search at lambda stopped at its
// budget and neither row is violated (add_formation_cluster_cuts' second search).
void prefetch_rows(ClusterBounds& zc, const Model& m, const std::vector<std::vector<int>>& groups,
                   Vec2 lambda, const Eigen::VectorXd& x, bool give_up,
                   const std::vector<char>* retry_limited = nullptr) {
  using Request = ClusterBounds::Request;
  auto request = [&](const std::vector<int>& c, Vec2 lam, long scale = 1) {
    return Request{c, lam, give_up ? cluster_value(m, c, lam, x) : -HUGE_VAL, scale};
  };
  std::vector<Request> at, half, retry;
  for (const std::vector<int>& c : groups) at.push_back(request(c, lambda));
  zc.prefetch(at);
  const bool halve = !(lambda.x == 0 && lambda.y == 0);
  std::vector<char> open(groups.size(), 0);  // neither row known to be violated
  for (size_t k = 0; k < groups.size(); ++k) {
    const ClusterBounds::Entry* e = zc.known(at[k]);
    if (!e || row_violated(e->z, cluster_value(m, groups[k], lambda, x))) continue;
    open[k] = 1;
    if (halve) half.push_back(request(groups[k], lambda * 0.5));
  }
  zc.prefetch(half);
  if (!retry_limited) return;
  for (size_t k = 0, h = 0; k < groups.size(); ++k) {
    if (!open[k]) continue;
    const Request& hr = halve ? half[h++] : at[k];
    const ClusterBounds::Entry* eh = zc.known(hr);
    const ClusterBounds::Entry* e = zc.known(at[k]);
    if (!(*retry_limited)[k] || !e->limited || !eh ||
        (halve && row_violated(eh->z, cluster_value(m, groups[k], lambda * 0.5, x))))
      continue;
    retry.push_back(request(groups[k], lambda, 10));
  }
  zc.prefetch(retry);
}

// The contact groups of a formation q (see add_formation_cluster_cuts).
std::vector<std::vector<int>> contact_groups(const Model& m, const std::vector<Vec2>& q,
                                             size_t max_size) {
  std::vector<int> comp(m.n, -1);
  std::vector<std::vector<int>> out;
  for (int i = 0; i < m.n; ++i) {
    if (comp[i] >= 0) continue;
    std::vector<int> g = {i};
    comp[i] = i;
    for (size_t h = 0; h < g.size(); ++h)
      for (int j = 0; j < m.n; ++j)
        if (comp[j] < 0 && std::max(std::fabs(q[g[h]].x - q[j].x), std::fabs(q[g[h]].y - q[j].y)) <=
                               m.spacing + 1e-7) {
          comp[j] = i;
          g.push_back(j);
        }
    std::sort(g.begin(), g.end());
    if (g.size() >= 2 && g.size() <= max_size) out.push_back(std::move(g));
  }
  return out;
}

}  // namespace

bool cluster_rows_hold(const Model& m, size_t from, const Eigen::VectorXd& x, double tol) {
  for (size_t k = from; k < m.cluster_cuts.size(); ++k) {
    const ClusterCut& cut = m.cluster_cuts[k];
    if (cluster_value(m, cut.robots, cut.lambda, x) < cut.rhs - tol) return false;
  }
  return true;
}

int add_formation_cluster_cuts(SearchState& st, const Eigen::VectorXd& x_formation, Vec2 lambda,
                               const Eigen::VectorXd& x, long node_limit, size_t max_size,
                               ClusterBoundCache* cache, ClusterCutStats* stats) {
  Model& m = st.model;
  if (node_limit <= 0 || !m.centroid_rows || m.n < 2) return 0;
  ClusterBounds zc(st, node_limit, cache, stats);
  int added = 0;
  // The groups that may give a row: z_C <= the formation's value at lambda (and at half of
  // it), so no row can be violated when that is no more than x's.
  std::vector<std::vector<int>> groups;
  std::vector<char> may_cuts;
  for (std::vector<int>& c : contact_groups(m, targets_of(m, x_formation), max_size)) {
    const Vec2 half = lambda * 0.5;
    const double at_x = cluster_value(m, c, lambda, x);
    const double tol = 1e-7 * (1 + std::fabs(at_x));
    const bool may_cut = cluster_value(m, c, lambda, x_formation) > at_x + tol;
    if (!may_cut && cluster_value(m, c, half, x_formation) <= cluster_value(m, c, half, x) + tol)
      continue;
    groups.push_back(std::move(c));
    may_cuts.push_back(may_cut);
  }
  prefetch_rows(zc, m, groups, lambda, x, true, &may_cuts);
  for (size_t g = 0; g < groups.size(); ++g) {
    if (st.out_of_time()) break;
    const std::vector<int>& c = groups[g];
    const bool may_cut = may_cuts[g];
    const double at_x = cluster_value(m, c, lambda, x);
    ClusterCut cut;
    std::vector<Vec2> best;
    bool limited = false;
    if (violated_row(zc, m, c, lambda, x, &cut, &best, true, &limited)) {
      m.cluster_cuts.push_back(std::move(cut));
      ++added;
      continue;
    }
    // Once more at 10 times the budget, at lambda, when the budget is what stopped the search:
    // one that gave up (found a placement no dearer than x's, so z_C is no more than x's value)
    // or searched the whole tree would end the same way again, LP for LP.
    if (may_cut && limited) {
      const double z = zc.get(c, lambda, at_x, 10).z;
      if (row_violated(z, at_x)) {
        m.cluster_cuts.push_back({c, lambda, z});
        ++added;
      }
    }
  }
  stats->cuts += added;
  return added;
}

LpStatus add_cluster_cuts(SearchState& st, LpResult* lp, int* rows, long node_limit,
                          ClusterCutStats* stats) {
  Model& m = st.model;
  LpStatus status = LpStatus::kOptimal;
  if (node_limit <= 0 || !m.centroid_rows || m.n < 2) return status;
  std::vector<Vec2> placed(m.n);
  std::vector<char> has(m.n, 0);
  const double root_bound = lp->objective;
  ClusterBoundCache cache;
  ClusterBounds zc(st, node_limit, &cache, stats);
  for (int round = 0; round < 10 && !st.out_of_time(); ++round) {
    if (lp->row_dual.size() < 2) break;
    const Vec2 lambda{lp->row_dual[0], lp->row_dual[1]};  // the centroid rows come first
    const std::vector<Vec2> q = targets_of(m, lp->x);
    int added = 0;
    const std::vector<std::vector<int>> round_clusters =
        clusters(m, q, st.s.feasibility_tolerance, 8);
    prefetch_rows(zc, m, round_clusters, lambda, lp->x, false);
    for (const std::vector<int>& c : round_clusters) {
      if (st.out_of_time()) break;
      ClusterCut cut;
      std::vector<Vec2> best;  // the guide: the placements at the duals
      const bool violated = violated_row(zc, m, c, lambda, lp->x, &cut, &best);
      for (size_t k = 0; k < best.size(); ++k) {
        placed[c[k]] = best[k];
        has[c[k]] = 1;
      }
      if (violated) {
        m.cluster_cuts.push_back(std::move(cut));
        ++added;
      }
    }
    ++stats->rounds;
    stats->cuts += added;
    if (added == 0) break;
    const Basis parent = lp->basis;
    const int parent_rows = *rows;
    status = solve_node_lp(m, {}, &parent, parent_rows, st.s.lp, lp, rows, &st.lp_iterations);
    if (status != LpStatus::kOptimal) break;
  }
  if (status == LpStatus::kOptimal && stats->cuts > 0) {
    st.guide = targets_of(m, lp->x);
    for (int i = 0; i < m.n; ++i)
      if (has[i]) st.guide[i] = placed[i];
    // Rows that did not raise the root bound at all leave the LP (the root's optimum is the
    // same without them): on rect N = 200 the LP meets dozens of them at no cost, paying a + b
    // without moving anything, and they only slowed every face-search LP (seed 7: 63 rows, the
    // face search 5.6 -> 2.6 s). Rows that raised it stay, those with a zero dual included:
    // they bind deeper in the tree (dropping them made scene N = 20 seed 13 1.8 -> 9.3 s).
    if (lp->objective <= root_bound + 1e-9 * std::max(1.0, std::fabs(root_bound))) {
      m.cluster_cuts.clear();
      status = solve_node_lp(m, {}, nullptr, 0, st.s.lp, lp, rows, &st.lp_iterations);
    }
    stats->kept = static_cast<int>(m.cluster_cuts.size());
  }
  return status;
}

}  // namespace formbench::milp::detail
