// The branch-and-bound's shared state. The search is split into parts that each read and
// change this state through a narrow interface, as HiGHS's mip/ or SCIP's plugins:
//   node_lp.h       the LP of a node (build, warm-started solve, targets)
//   node_queue.h    open nodes: best bound first, with the dive's next node in front
//   branching.h     what a node violates, which disjunction to split, the children
//   heuristics.h    primal heuristics (the optimal-face depth-first search)
//   propagation.h   reduced-cost bound tightening at the root and at every node
//   certification.h safe bounds of closed leaves and the exact final answer
//   debug_solution.h the debug-solution mode's checks
//   parallel.h      the threads that branch on a batch of nodes at once
// search.cc ties them together in BranchAndBound::run(), a short loop.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "exact.h"
#include "formbench/milp/formation.h"
#include "model.h"
#include "parallel.h"

namespace formbench::milp::detail {

// Every node keeps its parent and own decisions (the path is rebuilt on demand); open nodes
// also keep their LP solution and basis for branching and warm starts.
struct NodeRecord {
  long parent;
  std::vector<Decision> decisions;  // the branching decision, then any bound tightenings
  int depth;
};

struct OpenNode {
  double bound;
  Basis basis;
  int rows;
  Eigen::VectorXd x;
  Eigen::VectorXd dual;
  int violations;
  size_t cluster_cuts = 0;  // the model's cluster rows when the LP was solved
  // The final basis of its LP factored as the solve left it, for its children (kept for the
  // node the search dives into next; the others would hold an m x m matrix each).
  std::unique_ptr<BasisFactor> factor;
};

// The incumbent: the best formation found, as the leaf's decisions and LP data.
struct Incumbent {
  double value = HUGE_VAL;
  std::vector<Decision> path;
  Eigen::VectorXd x;
  Basis basis;
  int rows = 0;
};

// Wall clock of one call, started when the call starts (model building included).
class Clock {
 public:
  Clock() : t0_(std::chrono::steady_clock::now()) {}
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

// The children's bound rises of one branching candidate (a robot's region split, a pair's
// spacing split) over the nodes where its children were solved, per unit of its violation.
struct Pseudocost {
  struct Child {
    double rise_sum = 0;  // sum of (bound rise / violation) over its feasible solves
    int feasible = 0, infeasible = 0;
  };
  int observations = 0;
  std::vector<Child> child;
};

struct SearchState {
  SearchState(const Instance& inst, const Settings& s, const Clock& clock)
      : inst(inst), s(s), clock(clock) {}
  const Instance& inst;
  const Settings& s;
  const Clock& clock;
  // The threads of the search (parallel.h); null: one. Loops run on it compute only what the
  // sequential search would, each iteration on its own data (tree_search's batches, the
  // cluster bounds' searches).
  WorkerPool* pool = nullptr;
  Model model;
  std::vector<NodeRecord> records;
  std::vector<std::unique_ptr<OpenNode>> open;
  Incumbent incumbent;
  double safe_bound = HUGE_VAL;     // minimum of the closed leaves' safe bounds
  IntervalRowsCache interval_rows;  // the closed leaves' interval rows, kept (exact.h)
  long nodes = 0;
  long lp_iterations = 0;
  bool trouble = false;  // some node LP failed numerically
  long debug_violations = 0;
  std::string debug_message;
  double debug_objective = HUGE_VAL;
  // The debug solution with its targets permuted to satisfy the model's order rows (symmetry.h),
  // which some optimum of the same or lower cost does.
  std::vector<Vec2> debug_point;
  // Where the root's clusters place their robots best (cluster_cuts.h; empty without cuts): the
  // optimal-face search tries first the disjuncts this point satisfies.
  std::vector<Vec2> guide;
  // What strong branching has seen of each candidate (branching.h): key -> per child, the
  // bound rises per unit of violation and how often the child was infeasible.
  std::unordered_map<std::uint64_t, Pseudocost> pseudocosts;

  double prune_tolerance() const {
    return std::max(s.absolute_gap, s.relative_gap * std::fabs(incumbent.value));
  }
  bool out_of_time() const { return clock.elapsed() > s.time_limit_s; }
  // The decisions from the root to node id.
  std::vector<Decision> path(long id) const;
  // Appends a node record with its decisions; returns its id.
  long add_record(long parent, std::vector<Decision> decisions);
};

}  // namespace formbench::milp::detail
