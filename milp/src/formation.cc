#include "formbench/milp/formation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <queue>
#include <tuple>

#include "exact.h"
#include "formbench/lib/error.h"
#include "model.h"

namespace formbench::milp {

using detail::col_a;
using detail::col_b;
using detail::Decision;
using detail::LpData;
using detail::Model;

Settings default_settings() { return Settings{}; }

const std::vector<OptionInfo>& settings_table() {
  static const std::vector<OptionInfo> table = {
      {"time-limit", "wall-clock limit of the branch-and-bound, seconds", 0.0, 1e9, 60.0,
       &Settings::time_limit_s},
      {"node-limit", "limit on branch-and-bound nodes", 1.0, 1e15, 1e7, &Settings::node_limit},
      {"absolute-gap", "stop when objective - bound <= this (metres)", 0.0, 1e9, 1e-8,
       &Settings::absolute_gap},
      {"relative-gap", "stop when objective - bound <= this * |objective|", 0.0, 1.0, 0.0,
       &Settings::relative_gap},
      {"spacing-facets",
       "K of the K-facet spacing polygon (4: L-infinity; larger: Euclidean-safe), an integer", 3.0,
       64.0, 4.0, &Settings::spacing_facets},
      {"strong-branching", "spacing pairs tried by strong branching at each node (1: none)", 1.0,
       100.0, 4.0, &Settings::strong_branching_candidates},
      {"feasibility-tolerance", "violation (metres) below which an LP point is accepted", 1e-12,
       1e-4, 1e-9, &Settings::feasibility_tolerance},
  };
  return table;
}

void validate_settings(const Settings& s) {
  for (const OptionInfo& o : settings_table()) {
    const double v = s.*(o.member);
    require(std::isfinite(v) && v >= o.min_value && v <= o.max_value,
            std::string("option --") + o.name + " must lie in [" + std::to_string(o.min_value) +
                ", " + std::to_string(o.max_value) + "]");
  }
  require(s.strong_branching_candidates == std::floor(s.strong_branching_candidates),
          "option --strong-branching must be an integer");
  require(s.spacing_facets == std::floor(s.spacing_facets),
          "option --spacing-facets must be an integer");
}

std::string status_name(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kTimeLimit:
      return "time_limit";
    case SolveStatus::kNodeLimit:
      return "node_limit";
    case SolveStatus::kNumericalTrouble:
      return "numerical_trouble";
  }
  return "unknown";
}

namespace detail {

Model make_model(const Instance& inst, int k_facets) {
  Model m;
  m.facets = spacing_normals(k_facets);
  m.n = static_cast<int>(inst.robots.size());
  m.spacing = inst.spacing;
  m.com = inst.com;
  m.start = inst.robots;
  m.bbox = inst.footprint.bounding_box();
  if (inst.footprint.is_rectangle_union()) {
    for (const Rect& r : inst.footprint.rectangles())
      m.regions.push_back({Box{{r.xmin, r.ymin}, {r.xmax, r.ymax}}, {}});
  } else {
    for (const Ring& piece : inst.footprint.convex_decomposition()) {
      Box b{piece[0], piece[0]};
      for (const Vec2& v : piece) {
        b.min.x = std::min(b.min.x, v.x);
        b.min.y = std::min(b.min.y, v.y);
        b.max.x = std::max(b.max.x, v.x);
        b.max.y = std::max(b.max.y, v.y);
      }
      m.regions.push_back({b, piece});
    }
    if (!inst.footprint.holes().empty()) {
      for (const Ring& piece : Footprint(inst.footprint.outer()).convex_decomposition()) {
        Box b{piece[0], piece[0]};
        for (const Vec2& v : piece) {
          b.min = {std::min(b.min.x, v.x), std::min(b.min.y, v.y)};
          b.max = {std::max(b.max.x, v.x), std::max(b.max.y, v.y)};
        }
        m.outer_pieces.push_back({b, piece});
      }
      for (const Ring& hole : inst.footprint.holes())
        for (const Ring& piece : Footprint(hole).convex_decomposition())
          m.hole_pieces.push_back(piece);
    }
  }
  for (const Vec2& p : m.start)
    m.anchor.push_back(
        {std::clamp(p.x, m.bbox.min.x, m.bbox.max.x), std::clamp(p.y, m.bbox.min.y, m.bbox.max.y)});
  return m;
}

}  // namespace detail

namespace {

LpProblem to_dense(const LpData<double>& d) {
  LpProblem p;
  const int rows = static_cast<int>(d.rows.size());
  p.a = Eigen::MatrixXd::Zero(rows, d.cols);
  for (int r = 0; r < rows; ++r)
    for (const auto& [c, v] : d.rows[r]) p.a(r, c) += v;
  p.cost = Eigen::VectorXd::Ones(d.cols);
  p.col_lower = Eigen::Map<const Eigen::VectorXd>(d.col_lo.data(), d.cols);
  p.col_upper = Eigen::Map<const Eigen::VectorXd>(d.col_hi.data(), d.cols);
  p.row_lower.resize(rows);
  p.row_upper.resize(rows);
  for (int r = 0; r < rows; ++r) {
    p.row_lower[r] = d.row_lo_inf[r] ? -HUGE_VAL : d.row_lo[r];
    p.row_upper[r] = d.row_hi_inf[r] ? HUGE_VAL : d.row_hi[r];
  }
  return p;
}

std::vector<Vec2> targets_of(const Model& m, const Eigen::VectorXd& x) {
  std::vector<Vec2> t(m.n);
  for (int i = 0; i < m.n; ++i)
    t[i] = {m.anchor[i].x + x[col_a(i, 0)] - x[col_b(i, 0)],
            m.anchor[i].y + x[col_a(i, 1)] - x[col_b(i, 1)]};
  return t;
}

// How far q lies outside region k (0 inside): box sides and slanted edges, in metres.
double region_violation(const detail::Region& r, Vec2 q) {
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

// Signed distance of q inside the convex ring (positive strictly inside, by the tightest edge).
double inside_depth(const Ring& ring, Vec2 q) {
  double depth = HUGE_VAL;
  for (size_t e = 0; e < ring.size(); ++e) {
    const Vec2 a = ring[e], b = ring[(e + 1) % ring.size()];
    depth = std::min(depth, cross(b - a, q - a) / norm(b - a));
  }
  return depth;
}

bool decision_holds(const Model& m, const Decision& d, const std::vector<Vec2>& q, double tol) {
  if (d.kind == Decision::kRegion) return region_violation(m.regions[d.k], q[d.i]) <= tol;
  if (d.kind == Decision::kOuter) return region_violation(m.outer_pieces[d.k], q[d.i]) <= tol;
  if (d.kind == Decision::kHoleEdge) {
    const Ring& r = m.hole_pieces[d.k];
    const Vec2 a = r[d.j], b = r[(d.j + 1) % r.size()];
    return cross(b - a, q[d.i] - a) / norm(b - a) <= tol;
  }
  return dot(m.facets[d.k], q[d.i] - q[d.j]) >= m.spacing - tol;
}

// The violation the branch-and-bound branches on, or none.
struct Branching {
  double amount = 0;
  Decision::Kind kind = Decision::kRegion;
  int i = -1, j = -1;
  int k = -1;     // kHoleEdge: the hole piece
  int count = 0;  // number of violated constraints (for tie-breaking dives)
};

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
    else
      hole_fixed[d.i * nh + d.k] = 1;
  }
  Branching b;
  for (int i = 0; i < m.n; ++i) {
    if (region_fixed[i]) continue;
    double v = HUGE_VAL;
    for (const detail::Region& r : m.regions) v = std::min(v, region_violation(r, q[i]));
    if (v > tol) {
      ++b.count;
      // Regions first: a robot outside F makes its spacing rows meaningless.
      if (b.kind == Decision::kSpacing || b.i < 0 || v > b.amount) {
        b.amount = v;
        b.kind = Decision::kRegion;
        b.i = i;
        // With holes, prefer the small disjunctions: outer pieces, then the edges of a hole
        // piece q_i is strictly inside; the pieces of F only when neither applies.
        if (!m.outer_pieces.empty()) {
          double vo = HUGE_VAL;
          for (const detail::Region& r : m.outer_pieces)
            vo = std::min(vo, region_violation(r, q[i]));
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
      double apart = -HUGE_VAL;
      for (const Vec2& nk : m.facets) apart = std::max(apart, dot(nk, q[i] - q[j]));
      const double v = m.spacing - apart;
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

// Node bookkeeping: every node keeps its parent and own decision (the path is rebuilt on
// demand); open nodes also keep their LP solution and basis for branching and warm starts.
struct NodeRecord {
  long parent;
  Decision decision;
  int depth;
};
struct OpenNode {
  double bound;
  Basis basis;
  int rows;
  Eigen::VectorXd x;
  Eigen::VectorXd dual;
  int violations;
};

class BranchAndBound {
 public:
  BranchAndBound(const Instance& inst, const Settings& s) : inst_(inst), s_(s) {
    model_ = detail::make_model(inst, static_cast<int>(s.spacing_facets));
  }

  FormationResult run();

 private:
  std::vector<Decision> path(long id) const {
    std::vector<Decision> d;
    for (long k = id; records_[k].parent >= 0; k = records_[k].parent)
      d.push_back(records_[k].decision);
    std::reverse(d.begin(), d.end());
    return d;
  }
  double prune_tolerance() const {
    return std::max(s_.absolute_gap, s_.relative_gap * std::fabs(incumbent_));
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

  // Solves the LP of decisions, warm-started from a parent's basis. On success *out holds the
  // node's data; returns the LP status (kInfeasible also for empty boxes).
  LpStatus evaluate(const std::vector<Decision>& dec, const Basis* parent, int parent_rows,
                    LpResult* out, int* rows) {
    const LpData<double> data = detail::build_lp<double>(model_, dec);
    *rows = static_cast<int>(data.rows.size());
    if (data.empty) {
      out->status = LpStatus::kInfeasible;
      out->row_dual.resize(0);
      return LpStatus::kInfeasible;
    }
    const LpProblem p = to_dense(data);
    Basis warm;
    if (parent) warm = extend_basis(*parent, data.cols, parent_rows, *rows);
    *out = solve_lp(p, parent ? &warm : nullptr, s_.lp);
    if (out->status == LpStatus::kNumericalTrouble || out->status == LpStatus::kIterationLimit) {
      lp_iterations_ += out->iterations;
      *out = solve_lp(p, nullptr, s_.lp);  // cold retry
    }
    lp_iterations_ += out->iterations;
    if (out->status == LpStatus::kOptimal) out->objective += data.offset;
    return out->status;
  }

  // A leaf is closed (pruned, infeasible or an incumbent): fold its safe bound in.
  void close_leaf(const std::vector<Decision>& dec, const Eigen::VectorXd& dual, bool infeasible) {
    if (!s_.certify) return;
    const double b = infeasible ? detail::safe_infeasibility(model_, dec, dual)
                                : detail::safe_bound(model_, dec, dual);
    safe_bound_ = std::min(safe_bound_, b);
  }

  bool debug_contains(const std::vector<Decision>& dec) const {
    if (!s_.debug_solution) return false;
    for (const Decision& d : dec)
      if (!decision_holds(model_, d, *s_.debug_solution, 1e-7)) return false;
    return true;
  }
  void debug_prune(const std::vector<Decision>& dec, bool infeasible, double bound) {
    if (!s_.debug_solution || !debug_contains(dec)) return;
    const double tol = 1e-7;
    if (infeasible || (bound > debug_objective_ + tol && incumbent_ > debug_objective_ + tol)) {
      if (debug_violations_ == 0)
        debug_message_ = std::string(infeasible ? "infeasible" : "bound") +
                         " prune cut off the debug solution at depth " +
                         std::to_string(dec.size()) + " (bound " + std::to_string(bound) + ")";
      ++debug_violations_;
    }
  }

  const Instance& inst_;
  const Settings& s_;
  Model model_;
  std::vector<NodeRecord> records_;
  std::vector<std::unique_ptr<OpenNode>> open_;
  double incumbent_ = HUGE_VAL;
  std::vector<Decision> incumbent_path_;
  Eigen::VectorXd incumbent_x_;
  Basis incumbent_basis_;
  int incumbent_rows_ = 0;
  double safe_bound_ = HUGE_VAL;
  long lp_iterations_ = 0;
  long debug_violations_ = 0;
  std::string debug_message_;
  double debug_objective_ = HUGE_VAL;
  std::chrono::steady_clock::time_point t0_;
};

FormationResult BranchAndBound::run() {
  t0_ = std::chrono::steady_clock::now();
  FormationResult res;
  const double tol = s_.feasibility_tolerance;
  if (s_.debug_solution) {
    debug_objective_ = 0;
    for (int i = 0; i < model_.n; ++i)
      debug_objective_ += std::fabs(model_.start[i].x - (*s_.debug_solution)[i].x) +
                          std::fabs(model_.start[i].y - (*s_.debug_solution)[i].y);
  }
  using Entry = std::pair<double, long>;  // (bound, id): best bound first, then oldest
  auto worse = [](const Entry& a, const Entry& b) {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> heap(worse);
  bool trouble = false;

  // Registers an evaluated node: prunes it, takes it as incumbent, or keeps it open.
  // Returns true when the node stays open.
  auto admit = [&](long id, const std::vector<Decision>& dec, LpResult& lp, LpStatus st,
                   int rows) -> bool {
    if (st == LpStatus::kInfeasible) {
      debug_prune(dec, true, HUGE_VAL);
      close_leaf(dec, lp.row_dual, true);
      return false;
    }
    if (st != LpStatus::kOptimal) {
      trouble = true;
      return false;
    }
    if (lp.objective >= incumbent_ - prune_tolerance()) {
      debug_prune(dec, false, lp.objective);
      close_leaf(dec, lp.row_dual, false);
      return false;
    }
    const std::vector<Vec2> q = targets_of(model_, lp.x);
    const Branching b = find_violation(model_, dec, q, tol);
    if (b.i < 0) {
      incumbent_ = lp.objective;
      incumbent_path_ = dec;
      incumbent_x_ = lp.x;
      incumbent_basis_ = lp.basis;
      incumbent_rows_ = rows;
      close_leaf(dec, lp.row_dual, false);
      return false;
    }
    auto node = std::make_unique<OpenNode>();
    node->bound = lp.objective;
    node->basis = std::move(lp.basis);
    node->rows = rows;
    node->x = std::move(lp.x);
    node->dual = std::move(lp.row_dual);
    node->violations = b.count;
    open_[id] = std::move(node);
    return true;
  };

  records_.push_back({-1, {Decision::kRegion, 0, 0, 0}, 0});
  open_.emplace_back();
  {
    LpResult lp;
    int rows = 0;
    const LpStatus st = evaluate({}, nullptr, 0, &lp, &rows);
    if (admit(0, {}, lp, st, rows)) heap.push({open_[0]->bound, 0});
  }
  long nodes = 1;
  long dive = -1;  // the node the current dive continues with
  SolveStatus stop = SolveStatus::kOptimal;
  while (dive >= 0 || !heap.empty()) {
    long id;
    if (dive >= 0) {
      id = dive;
      dive = -1;
    } else {
      id = heap.top().second;
      heap.pop();
    }
    if (!open_[id]) continue;  // taken by a dive already
    std::unique_ptr<OpenNode> node = std::move(open_[id]);
    const std::vector<Decision> dec = path(id);
    if (node->bound >= incumbent_ - prune_tolerance()) {
      debug_prune(dec, false, node->bound);
      close_leaf(dec, node->dual, false);
      continue;
    }
    if (elapsed() > s_.time_limit_s) {
      stop = SolveStatus::kTimeLimit;
      open_[id] = std::move(node);
      heap.push({open_[id]->bound, id});
      break;
    }
    if (static_cast<double>(nodes) >= s_.node_limit) {
      stop = SolveStatus::kNodeLimit;
      open_[id] = std::move(node);
      heap.push({open_[id]->bound, id});
      break;
    }
    const std::vector<Vec2> q = targets_of(model_, node->x);
    Branching b = find_violation(model_, dec, q, tol);
    if (b.kind == Decision::kSpacing && s_.strong_branching_candidates > 1) {
      // Strong branching over the most violated pairs: the pair whose weakest child has the
      // highest bound (ties: the most violated). Their LPs are a few warm pivots each.
      std::vector<std::tuple<double, int, int>> cand;
      std::vector<char> fixed(model_.n * model_.n, 0);
      for (const Decision& d : dec)
        if (d.kind == Decision::kSpacing) fixed[d.i * model_.n + d.j] = 1;
      for (int i = 0; i < model_.n; ++i)
        for (int j = i + 1; j < model_.n; ++j) {
          if (fixed[i * model_.n + j]) continue;
          double apart = -HUGE_VAL;
          for (const Vec2& nk : model_.facets) apart = std::max(apart, dot(nk, q[i] - q[j]));
          if (model_.spacing - apart > tol) cand.push_back({model_.spacing - apart, i, j});
        }
      std::sort(cand.begin(), cand.end(),
                [](const auto& a, const auto& c) { return std::get<0>(a) > std::get<0>(c); });
      const size_t limit =
          std::min<size_t>(cand.size(), static_cast<size_t>(s_.strong_branching_candidates));
      double best_score = -HUGE_VAL;
      for (size_t c = 0; c < limit; ++c) {
        double score = HUGE_VAL;
        for (int k = 0; k < static_cast<int>(model_.facets.size()); ++k) {
          std::vector<Decision> cdec = dec;
          cdec.push_back({Decision::kSpacing, std::get<1>(cand[c]), std::get<2>(cand[c]), k});
          LpResult lp;
          int rows = 0;
          if (evaluate(cdec, &node->basis, node->rows, &lp, &rows) == LpStatus::kOptimal)
            score = std::min(score, lp.objective);
        }
        if (score > best_score) {
          best_score = score;
          b.i = std::get<1>(cand[c]);
          b.j = std::get<2>(cand[c]);
        }
      }
    }
    std::vector<Decision> children;
    if (b.kind == Decision::kRegion) {
      for (int k = 0; k < static_cast<int>(model_.regions.size()); ++k)
        children.push_back({Decision::kRegion, b.i, -1, k});
    } else if (b.kind == Decision::kOuter) {
      for (int k = 0; k < static_cast<int>(model_.outer_pieces.size()); ++k)
        children.push_back({Decision::kOuter, b.i, -1, k});
    } else if (b.kind == Decision::kHoleEdge) {
      for (int e = 0; e < static_cast<int>(model_.hole_pieces[b.k].size()); ++e)
        children.push_back({Decision::kHoleEdge, b.i, e, b.k});
    } else {
      for (int k = 0; k < static_cast<int>(model_.facets.size()); ++k)
        children.push_back({Decision::kSpacing, b.i, b.j, k});
    }
    long best_child = -1;
    for (const Decision& c : children) {
      std::vector<Decision> cdec = dec;
      cdec.push_back(c);
      const long cid = static_cast<long>(records_.size());
      records_.push_back({id, c, records_[id].depth + 1});
      open_.emplace_back();
      ++nodes;
      LpResult lp;
      int rows = 0;
      const LpStatus st = evaluate(cdec, &node->basis, node->rows, &lp, &rows);
      if (!admit(cid, cdec, lp, st, rows)) continue;
      const OpenNode& on = *open_[cid];
      if (best_child < 0 || on.bound < open_[best_child]->bound - 1e-12 ||
          (on.bound <= open_[best_child]->bound + 1e-12 &&
           on.violations < open_[best_child]->violations))
        best_child = cid;
      heap.push({on.bound, cid});
    }
    dive = best_child;
  }

  // Final status and bound.
  double bound = incumbent_;
  for (const auto& on : open_)
    if (on) bound = std::min(bound, on->bound);
  if (stop == SolveStatus::kOptimal && trouble) stop = SolveStatus::kNumericalTrouble;
  res.nodes = nodes;
  res.lp_iterations = lp_iterations_;
  if (incumbent_ == HUGE_VAL && stop == SolveStatus::kOptimal) {
    res.status = SolveStatus::kInfeasible;
    res.bound = HUGE_VAL;
    res.safe_bound = s_.certify ? safe_bound_ : -HUGE_VAL;
    res.certified = s_.certify && safe_bound_ == HUGE_VAL;
    res.gap = 0;
  } else {
    res.status = stop;
    res.bound = bound;
    if (incumbent_ < HUGE_VAL) {
      detail::ExactSolution ex;
      if (s_.certify) {
        ex = detail::certify_incumbent(model_, inst_, incumbent_path_, incumbent_basis_,
                                       incumbent_rows_, incumbent_x_, tol, s_.lp);
        if (ex.lp_iterations > 0) lp_iterations_ += ex.lp_iterations;
      }
      if (ex.feasible) {
        res.targets = ex.targets;
        res.exact_targets = ex.exact_targets;
        res.objective = ex.objective;
        res.exact_feasible = true;
      } else {
        res.targets = targets_of(model_, incumbent_x_);
        res.objective = incumbent_;
      }
      res.lp_iterations = lp_iterations_;
      if (s_.certify) {
        // Open nodes (after a limit) have only floating-point bounds: no safe bound then.
        res.safe_bound = stop == SolveStatus::kOptimal ? safe_bound_ : -HUGE_VAL;
        const double closes = std::max(s_.absolute_gap, s_.relative_gap * std::fabs(res.objective));
        res.certified = stop == SolveStatus::kOptimal && res.exact_feasible &&
                        res.objective - res.safe_bound <= closes + 1e-12;
        if (res.certified) res.bound = std::min(res.bound, res.safe_bound);
      }
      res.gap = std::max(0.0, res.objective - res.bound) / std::max(std::fabs(res.objective), 1e-9);
    }
  }
  if (s_.debug_solution && res.status == SolveStatus::kOptimal &&
      res.objective > debug_objective_ + 1e-7) {
    if (debug_violations_ == 0) debug_message_ = "final objective above the debug solution's";
    ++debug_violations_;
  }
  res.debug_violations = debug_violations_;
  res.debug_message = debug_message_;
  res.time_s = elapsed();
  return res;
}

}  // namespace

FormationResult closest_balanced_formation(const Instance& instance, const Settings& settings) {
  FormationResult res;
  try {
    validate_settings(settings);
    require(!instance.robots.empty(), "the instance has no robots");
    require(std::isfinite(instance.spacing) && instance.spacing >= 0,
            "spacing must be finite and non-negative");
    if (settings.debug_solution)
      require(settings.debug_solution->size() == instance.robots.size(),
              "the debug solution must have one target per robot");
  } catch (const InputError& e) {
    res.call_ok = false;
    res.call_error = e.what();
    return res;
  }
  BranchAndBound bb(instance, settings);
  return bb.run();
}

}  // namespace formbench::milp
