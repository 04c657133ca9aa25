#include "formbench/milp/formation.h"

#include <algorithm>
#include <cmath>

#include <gmpxx.h>

#include "formbench/lib/error.h"
#include "model.h"
#include "search_api.h"

namespace formbench::milp {

using detail::Decision;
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
      {"strong-branching",
       "region and spacing candidates (each) tried by strong branching at each node (1: none)", 1.0,
       100.0, 8.0, &Settings::strong_branching_candidates},
      {"branching-reliability",
       "strong-branching candidates solved at this many nodes are scored by their pseudocosts "
       "(0: strong branching always), an integer",
       0.0, 1e6, 4.0, &Settings::branching_reliability},
      {"face-search-nodes",
       "LP solves of the optimal-face search before the tree search (a quarter of it when "
       "cluster rows raised the root bound; 0: none), an integer",
       0.0, 1e7, 1000.0, &Settings::face_search_nodes},
      {"neighbourhood-lps",
       "LP solves of the neighbourhood search from the lattice start's formation, N >= 48 (0: "
       "none), an integer",
       0.0, 1e7, 3000.0, &Settings::neighbourhood_lps},
      {"reduced-cost-tightening",
       "1: reduced-cost bound tightening at every node with an incumbent, 0: none", 0.0, 1.0, 1.0,
       &Settings::reduced_cost_tightening},
      {"hull-cuts", "1: root cuts q_i in conv(F), 0: none", 0.0, 1.0, 1.0, &Settings::hull_cuts},
      {"packing-bound",
       "1: infeasible when F's strips cannot hold N robots with centroid c, 0: off", 0.0, 1.0, 1.0,
       &Settings::packing_bound},
      {"lattice-start",
       "1: a first formation from grid points when the face search has none, 0: off", 0.0, 1.0, 1.0,
       &Settings::lattice_start},
      {"guided-dive", "1: dive from the root towards every new incumbent (improvement), 0: off",
       0.0, 1.0, 0.0, &Settings::guided_dive},
      {"symmetry",
       "1: order the targets of robots starting on one side outside F's box by their starts, 0: "
       "off",
       0.0, 1.0, 1.0, &Settings::symmetry},
      {"cluster-cut-nodes",
       "LPs of each root cluster's search for its Lagrangian cut (0: no cluster cuts), an integer",
       0.0, 1e7, 2000.0, &Settings::cluster_cut_nodes},
      {"incumbent-cluster-cuts",
       "1: cluster cuts for the contact groups of every new incumbent (needs cluster cuts), 0: off",
       0.0, 1.0, 1.0, &Settings::incumbent_cluster_cuts},
      {"feasibility-tolerance", "violation (metres) below which an LP point is accepted", 1e-12,
       1e-4, 1e-9, &Settings::feasibility_tolerance},
      {"parallel-nodes",
       "open nodes the tree search branches on at once, each slot with its own dive (1: one at "
       "a time), an integer",
       1.0, 64.0, 1.0, &Settings::parallel_nodes},
      {"threads",
       "threads that branch on a batch's nodes (the same answer and tree with any number; "
       "--parallel-nodes sets the batch), an integer",
       1.0, 256.0, 1.0, &Settings::threads},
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
  require(s.branching_reliability == std::floor(s.branching_reliability),
          "option --branching-reliability must be an integer");
  require(s.face_search_nodes == std::floor(s.face_search_nodes),
          "option --face-search-nodes must be an integer");
  require(s.neighbourhood_lps == std::floor(s.neighbourhood_lps),
          "option --neighbourhood-lps must be an integer");
  require(s.cluster_cut_nodes == std::floor(s.cluster_cut_nodes),
          "option --cluster-cut-nodes must be an integer");
  require(s.reduced_cost_tightening == std::floor(s.reduced_cost_tightening) &&
              s.hull_cuts == std::floor(s.hull_cuts) &&
              s.packing_bound == std::floor(s.packing_bound) &&
              s.lattice_start == std::floor(s.lattice_start) &&
              s.guided_dive == std::floor(s.guided_dive) && s.symmetry == std::floor(s.symmetry) &&
              s.incumbent_cluster_cuts == std::floor(s.incumbent_cluster_cuts),
          "options --reduced-cost-tightening, --hull-cuts, --packing-bound, --lattice-start, "
          "--guided-dive, --symmetry and --incumbent-cluster-cuts must be 0 or 1");
  require(s.spacing_facets == std::floor(s.spacing_facets),
          "option --spacing-facets must be an integer");
  require(s.parallel_nodes == std::floor(s.parallel_nodes) && s.threads == std::floor(s.threads),
          "options --parallel-nodes and --threads must be integers");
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

// Convex hull by Andrew's monotone chain with orientation tests in rationals (exact for double
// input), counter-clockwise, collinear vertices dropped: every input point lies exactly on the
// inner side of (or on) every edge.
Ring exact_convex_hull(Ring pts) {
  std::sort(pts.begin(), pts.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(
      std::unique(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }),
      pts.end());
  if (pts.size() < 3) return pts;
  auto turns_left = [](Vec2 o, Vec2 a, Vec2 b) {
    const mpq_class ox(o.x), oy(o.y);
    return (mpq_class(a.x) - ox) * (mpq_class(b.y) - oy) -
               (mpq_class(a.y) - oy) * (mpq_class(b.x) - ox) >
           0;
  };
  Ring hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && !turns_left(hull[k - 2], hull[k - 1], pts[i])) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && !turns_left(hull[k - 2], hull[k - 1], pts[i - 1])) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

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
      m.regions.push_back({Box{{r.xmin, r.ymin}, {r.xmax, r.ymax}}, {}, {}});
  } else {
    for (const Ring& piece : inst.footprint.convex_decomposition()) {
      Box b{piece[0], piece[0]};
      for (const Vec2& v : piece) {
        b.min.x = std::min(b.min.x, v.x);
        b.min.y = std::min(b.min.y, v.y);
        b.max.x = std::max(b.max.x, v.x);
        b.max.y = std::max(b.max.y, v.y);
      }
      m.regions.push_back(with_edge_lengths({b, piece, {}}));
    }
    if (!inst.footprint.holes().empty()) {
      for (const Ring& piece : Footprint(inst.footprint.outer()).convex_decomposition()) {
        Box b{piece[0], piece[0]};
        for (const Vec2& v : piece) {
          b.min = {std::min(b.min.x, v.x), std::min(b.min.y, v.y)};
          b.max = {std::max(b.max.x, v.x), std::max(b.max.y, v.y)};
        }
        m.outer_pieces.push_back(with_edge_lengths({b, piece, {}}));
      }
      for (const Ring& hole : inst.footprint.holes())
        for (const Ring& piece : Footprint(hole).convex_decomposition())
          m.hole_pieces.push_back(piece);
    }
  }
  m.hull = exact_convex_hull(inst.footprint.outer());
  for (const Vec2& p : m.start)
    m.anchor.push_back(
        {std::clamp(p.x, m.bbox.min.x, m.bbox.max.x), std::clamp(p.y, m.bbox.min.y, m.bbox.max.y)});
  return m;
}

}  // namespace detail

FormationResult closest_balanced_formation(const Instance& instance, const Settings& settings) {
  const detail::Clock clock;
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
  FormationResult out = detail::run_search(instance, settings, clock);
  out.time_s = clock.elapsed();
  return out;
}

}  // namespace formbench::milp
