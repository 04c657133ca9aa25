// BranchAndBound::run(): the loop that ties the search's parts together (search.h lists them).
#include "search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "branching.h"
#include "certification.h"
#include "cluster_cuts.h"
#include "cuts.h"
#include "debug_solution.h"
#include "heuristics.h"
#include "lattice.h"
#include "node_lp.h"
#include "node_queue.h"
#include "packing.h"
#include "parallel.h"
#include "propagation.h"
#include "search_api.h"
#include "symmetry.h"

namespace formbench::milp::detail {

std::vector<Decision> SearchState::path(long id) const {
  std::vector<Decision> d;
  for (long k = id; records[k].parent >= 0; k = records[k].parent)
    for (auto it = records[k].decisions.rbegin(); it != records[k].decisions.rend(); ++it)
      d.push_back(*it);
  std::reverse(d.begin(), d.end());
  return d;
}

long SearchState::add_record(long parent, std::vector<Decision> decisions) {
  const int depth = parent < 0 ? 0 : records[parent].depth + 1;
  records.push_back({parent, std::move(decisions), depth});
  open.emplace_back();
  return static_cast<long>(records.size()) - 1;
}

namespace {

// A node taken out of the open set to be branched on, and its branching (compute_branching).
struct NodeTask {
  long id = -1;
  std::vector<Decision> dec;
  std::unique_ptr<OpenNode> node;
  Tightening tightening;  // its reduced-cost bound tightenings
  BranchChoice choice;
  // Per child, its safe bound when it closes whatever the batch's other nodes find (infeasible,
  // or its bound at the incumbent the batch started with), computed with the branching; NaN:
  // left to admit().
  std::vector<double> child_safe;
};

class BranchAndBound {
 public:
  BranchAndBound(const Instance& inst, const Settings& s, const Clock& clock)
      : st_(inst, s, clock),
        pool_(static_cast<int>(s.threads)),
        dive_(static_cast<size_t>(s.parallel_nodes), -1),
        slot_rows_(static_cast<size_t>(s.parallel_nodes)) {
    st_.model = make_model(inst, static_cast<int>(s.spacing_facets));
    st_.pool = &pool_;
  }
  FormationResult run();

 private:
  // The root LP: hull cuts, then the symmetry rows and the cluster cuts (root_basis_ kept).
  LpStatus solve_root(LpResult* lp, int* rows);
  // safe: the node's safe bound when it closes, if already known (NaN: computed here).
  bool admit(long id, const std::vector<Decision>& dec, LpResult& lp, LpStatus status, int rows,
             double safe = std::nan(""));
  // close_leaf, or the safe bound already computed (not NaN) folded in.
  void close(const std::vector<Decision>& dec, const Eigen::VectorXd& dual, bool infeasible,
             double safe);
  // The tree search: batches of up to Settings::parallel_nodes nodes, each node's branching
  // computed at once on the threads (compute_branching reads the search's state and changes
  // none of it), then folded in, in slot order (apply_branching). A batch is a function of the
  // state before it, so the search is the same with any number of threads; with one node per
  // batch it is the sequential best-first search with a dive.
  SolveStatus tree_search();
  // The next node of batch slot `slot` (its dive's node, else the best-bound one), pruning
  // the nodes that the incumbent closes and re-solving those that miss its cluster rows on
  // the way. False when there is none (the queue is empty), when a new incumbent's rows must
  // come first (slot > 0), or at a limit (*limit set: *stop says which).
  bool take_node(int slot, NodeTask* task, bool* limit, SolveStatus* stop);
  // The node's tightening and branching (children's LPs solved); no shared state changes.
  void compute_branching(NodeTask* task, IntervalRowsCache* interval_rows) const;
  // Folds the task in: the safe bounds of the tightening, the pseudocosts, the children
  // (queued; the best one is the slot's next dive node). False when the time ran out within
  // the node (it stays open, nothing is queued).
  bool apply_branching(int slot, NodeTask* task);
  // The result of a search that stopped with status stop and open-node bound bound.
  FormationResult finish(SolveStatus stop, double bound);
  // The optimal-face search's LP budget: Settings::face_search_nodes, a quarter of it when
  // cluster rows stay in the root LP (see the definition).
  long face_search_budget() const;
  // The guided dive from the root towards a new incumbent (Settings::guided_dive).
  void improve_incumbent(const char* source);
  // The neighbourhood search (heuristics.h) from the lattice start's formation, before the tree
  // (the face search's formations cost the root bound: nothing to improve). Not from the tree's
  // formations: on the E1-E5 scenes, where the tree finds the first one, it made the quick set's
  // certified runs slower (median time ratio 1.16 on scene N = 15, 20 and star N = 20; those
  // scenes are below its minimum N now).
  void improve_by_neighbourhoods();
  // Cluster rows for the incumbent's contact groups (cluster_cuts.h), at the root's duals,
  // inserted into every stored basis and dual; the root re-solved with them (an open node is
  // re-solved when popped, run(), if its point violates one of them).
  void incumbent_cluster_cuts();

  SearchState st_;
  WorkerPool pool_;
  NodeQueue queue_;
  std::vector<long> dive_;  // per batch slot, its next node (-1: none)
  // Per batch slot, the interval rows of its node's safe bounds (the tightening's closed parts,
  // the children that close): one cache per slot, as the slots run at once.
  std::vector<IntervalRowsCache> slot_rows_;
  Basis root_basis_;
  int root_rows_ = 0;
  // The root LP after its cuts (incumbent_cluster_cuts keeps them up to date).
  double root_bound_ = -HUGE_VAL;
  Eigen::VectorXd root_x_, root_dual_;
  bool new_incumbent_ = false;
  ClusterBoundCache formation_cache_;
};

// Cluster rows stay in the root LP only when they raised its bound (add_cluster_cuts): the LP
// without them then has no formation on its optimal face (its pile-ups are what the rows
// charge for), and the face search rarely finds one on the new face, and then early. Over
// seeds 1-20 of rect N = 50, 100, 200, star N = 15, 20 and scene N = 10, 15, 20 (main
// 825f14a), with rows kept it found one on 24 instances, in 6 to 187 LPs (187: scene N = 10
// seed 18; 111: rect N = 100 seed 14), and none on 51, 33 of which spent more than 250 LPs on
// it: up to 0.13 s at scene N = 20 and 1.2 s at rect N = 200 (1000 LPs there). Without kept
// rows it found one in up to 583 LPs (rect N = 200 seed 7).
long BranchAndBound::face_search_budget() const {
  const long budget = static_cast<long>(st_.s.face_search_nodes);
  return st_.model.cluster_cuts.empty() ? budget : std::max(1L, budget / 4);
}

void BranchAndBound::improve_incumbent(const char* source) {
  if (st_.s.guided_dive == 0 || root_basis_.empty()) return;
  const double before = st_.incumbent.value;
  const HeuristicStats h = guided_dive(st_, root_basis_, root_rows_, 5);
  if (std::getenv("FORMBENCH_MILP_TRACE"))
    std::fprintf(stderr, "guided dive after %s: %ld LPs, %.12g -> %.12g, %.3f s\n", source, h.nodes,
                 before, st_.incumbent.value, st_.clock.elapsed());
}

void BranchAndBound::improve_by_neighbourhoods() {
  if (st_.s.neighbourhood_lps <= 0 || root_basis_.empty() || st_.incumbent.value == HUGE_VAL ||
      root_bound_ >= st_.incumbent.value - st_.prune_tolerance())
    return;
  const double before = st_.incumbent.value;
  const HeuristicStats h = neighbourhood_search(st_, root_basis_, root_rows_, root_x_, root_dual_,
                                                static_cast<long>(st_.s.neighbourhood_lps));
  st_.nodes += h.nodes;
  if (std::getenv("FORMBENCH_MILP_TRACE"))
    std::fprintf(stderr, "neighbourhood search: %ld LPs, %.12g -> %.12g, %.3f s\n", h.nodes, before,
                 st_.incumbent.value, st_.clock.elapsed());
}

void BranchAndBound::incumbent_cluster_cuts() {
  new_incumbent_ = false;
  if (st_.incumbent.value == HUGE_VAL || st_.s.incumbent_cluster_cuts == 0 ||
      st_.s.cluster_cut_nodes <= 0 || root_dual_.size() < 2)
    return;
  // The root's bound meets the incumbent: the tree closes without any row.
  if (root_bound_ >= st_.incumbent.value - st_.prune_tolerance()) return;
  const int old_rows = root_rows_;  // the model's rows without decisions: the root's
  ClusterCutStats stats;
  const double before = root_bound_;
  const int added = add_formation_cluster_cuts(
      st_, st_.incumbent.x, Vec2{root_dual_[0], root_dual_[1]}, root_x_,
      static_cast<long>(st_.s.cluster_cut_nodes), 10, &formation_cache_, &stats);
  if (added == 0) {
    if (std::getenv("FORMBENCH_MILP_TRACE") && stats.lps > 0)
      std::fprintf(stderr, "incumbent %.10g: no cluster row, %ld LPs, %.3f s\n",
                   st_.incumbent.value, stats.lps, st_.clock.elapsed());
    return;
  }
  // The new rows follow the model's other cut rows, before any decision row: in every stored
  // basis their logicals enter basic (a basis of the larger LP), in every stored dual with 0.
  const int cols = 4 * st_.model.n;
  auto widen = [&](Basis* b) { b->insert(b->begin() + cols + old_rows, added, VarStatus::kBasic); };
  for (auto& on : st_.open) {
    if (!on || on->dual.size() < static_cast<Eigen::Index>(old_rows)) continue;
    widen(&on->basis);
    on->rows += added;
    Eigen::VectorXd d(on->dual.size() + added);
    d << on->dual.head(old_rows), Eigen::VectorXd::Zero(added),
        on->dual.tail(on->dual.size() - old_rows);
    on->dual = std::move(d);
  }
  widen(&st_.incumbent.basis);
  st_.incumbent.rows += added;
  widen(&root_basis_);
  root_rows_ += added;
  LpResult lp;
  int rows = 0;
  if (solve_node_lp(st_.model, {}, &root_basis_, root_rows_, st_.s.lp, &lp, &rows,
                    &st_.lp_iterations) == LpStatus::kOptimal) {
    root_bound_ = lp.objective;
    root_basis_ = lp.basis;
    root_x_ = lp.x;
    root_dual_ = lp.row_dual;
    if (st_.open[0] && st_.records.size() == 1) {  // before the tree: the root node itself
      OpenNode& root = *st_.open[0];
      root.bound = lp.objective;
      root.basis = std::move(lp.basis);
      root.rows = rows;
      root.x = std::move(lp.x);
      root.dual = std::move(lp.row_dual);
    }
  }
  if (std::getenv("FORMBENCH_MILP_TRACE"))
    std::fprintf(stderr, "incumbent %.10g: %d cluster rows, %ld LPs, root %.12g -> %.12g, %.3f s\n",
                 st_.incumbent.value, added, stats.lps, before, root_bound_, st_.clock.elapsed());
}

void BranchAndBound::close(const std::vector<Decision>& dec, const Eigen::VectorXd& dual,
                           bool infeasible, double safe) {
  if (std::isnan(safe))
    close_leaf(st_, dec, dual, infeasible);
  else
    st_.safe_bound = std::min(st_.safe_bound, safe);
}

// Registers an evaluated node: prunes it, takes it as incumbent, or keeps it open. Returns
// true when the node stays open.
bool BranchAndBound::admit(long id, const std::vector<Decision>& dec, LpResult& lp, LpStatus status,
                           int rows, double safe) {
  if (status == LpStatus::kInfeasible) {
    debug_prune(st_, dec, true, HUGE_VAL);
    close(dec, lp.row_dual, true, safe);
    return false;
  }
  if (status != LpStatus::kOptimal) {
    st_.trouble = true;
    return false;
  }
  if (lp.objective >= st_.incumbent.value - st_.prune_tolerance()) {
    debug_prune(st_, dec, false, lp.objective);
    close(dec, lp.row_dual, false, safe);
    return false;
  }
  const std::vector<Vec2> q = targets_of(st_.model, lp.x);
  const Branching b = find_violation(st_.model, dec, q, st_.s.feasibility_tolerance);
  if (b.i < 0) {
    st_.incumbent = {lp.objective, dec, lp.x, lp.basis, rows};
    new_incumbent_ = true;
    close_leaf(st_, dec, lp.row_dual, false);
    improve_incumbent("tree");
    return false;
  }
  auto node = std::make_unique<OpenNode>();
  node->bound = lp.objective;
  node->basis = std::move(lp.basis);
  node->rows = rows;
  node->x = std::move(lp.x);
  node->dual = std::move(lp.row_dual);
  node->violations = b.count;
  node->cluster_cuts = st_.model.cluster_cuts.size();
  st_.open[id] = std::move(node);
  return true;
}

// A child's own decisions (its node record's): the child's decision, then the node's
// tightenings.
std::vector<Decision> own_decisions(const NodeTask& task, const Decision& child) {
  std::vector<Decision> own = {child};
  own.insert(own.end(), task.tightening.bounds.begin(), task.tightening.bounds.end());
  return own;
}

// A child's decisions: the node's path, then the child's own.
std::vector<Decision> child_decisions(const NodeTask& task, const std::vector<Decision>& own) {
  std::vector<Decision> d = task.dec;
  d.insert(d.end(), own.begin(), own.end());
  return d;
}

void BranchAndBound::compute_branching(NodeTask* task, IntervalRowsCache* interval_rows) const {
  const OpenNode& node = *task->node;
  const std::vector<Vec2> q = targets_of(st_.model, node.x);
  const Branching first = find_violation(st_.model, task->dec, q, st_.s.feasibility_tolerance);
  // The node's LP, built once for the tightening and the branching: column bounds add no rows.
  LpData<double> lp = build_lp<double>(st_.model, task->dec);
  task->tightening = reduced_cost_tightening(st_, task->dec, node, lp, interval_rows);
  std::vector<Decision> base = task->dec;  // with the tightenings
  base.insert(base.end(), task->tightening.bounds.begin(), task->tightening.bounds.end());
  if (!task->tightening.bounds.empty()) rebuild_columns(st_.model, base, &lp);
  task->choice = choose_branching(st_, base, lp, node, q, first);
  // The safe bounds of the children that close in any case (the incumbent only falls), with
  // the decisions apply_branching gives them.
  task->child_safe.assign(task->choice.children.size(), std::nan(""));
  if (!st_.s.certify || task->choice.stopped) return;
  for (size_t k = 0; k < task->choice.children.size(); ++k) {
    const ChildLp& c = task->choice.children[k];
    const bool infeasible = c.status == LpStatus::kInfeasible;
    if (!infeasible && !(c.status == LpStatus::kOptimal &&
                         c.lp.objective >= st_.incumbent.value - st_.prune_tolerance()))
      continue;
    const std::vector<Decision> cdec = child_decisions(*task, own_decisions(*task, c.decision));
    task->child_safe[k] = infeasible
                              ? safe_infeasibility(st_.model, cdec, c.lp.row_dual, interval_rows)
                              : safe_bound(st_.model, cdec, c.lp.row_dual, interval_rows);
  }
}

bool BranchAndBound::apply_branching(int slot, NodeTask* task) {
  keep_closed_parts(st_, task->dec, task->tightening);
  st_.lp_iterations += task->choice.lp_iterations;
  record_observations(st_, task->choice);
  if (task->choice.stopped) {
    st_.open[task->id] = std::move(task->node);  // still open: its bound counts
    return false;
  }
  long best_child = -1;
  BasisFactor* best_factor = nullptr;
  for (size_t k = 0; k < task->choice.children.size(); ++k) {
    ChildLp& c = task->choice.children[k];
    std::vector<Decision> own = own_decisions(*task, c.decision);
    const std::vector<Decision> cdec = child_decisions(*task, own);
    const long cid = st_.add_record(task->id, std::move(own));
    ++st_.nodes;
    if (!admit(cid, cdec, c.lp, c.status, c.rows, task->child_safe[k])) continue;
    const OpenNode& on = *st_.open[cid];
    if (best_child < 0 || on.bound < st_.open[best_child]->bound - 1e-12 ||
        (on.bound <= st_.open[best_child]->bound + 1e-12 &&
         on.violations < st_.open[best_child]->violations)) {
      best_child = cid;
      best_factor = &c.factor;
    }
    queue_.push(on.bound, cid);
  }
  if (best_child >= 0 && best_factor->rows > 0)
    st_.open[best_child]->factor = std::make_unique<BasisFactor>(std::move(*best_factor));
  dive_[slot] = best_child;
  return true;
}

bool BranchAndBound::take_node(int slot, NodeTask* task, bool* limit, SolveStatus* stop) {
  for (;;) {
    if (new_incumbent_) {
      if (slot > 0) return false;  // its rows first: they change every open node's LP
      incumbent_cluster_cuts();
    }
    long id = dive_[slot];
    dive_[slot] = -1;
    if (id < 0) {
      if (queue_.empty()) return false;
      id = queue_.pop();
    }
    if (!st_.open[id]) continue;  // taken by a dive already
    std::vector<Decision> dec = st_.path(id);
    if (st_.open[id]->bound >= st_.incumbent.value - st_.prune_tolerance()) {
      debug_prune(st_, dec, false, st_.open[id]->bound);
      close_leaf(st_, dec, st_.open[id]->dual, false);
      st_.open[id].reset();
      continue;
    }
    if (st_.out_of_time() || static_cast<double>(st_.nodes) >= st_.s.node_limit) {
      *limit = true;
      *stop = st_.out_of_time() ? SolveStatus::kTimeLimit : SolveStatus::kNodeLimit;
      return false;
    }
    std::unique_ptr<OpenNode> node = std::move(st_.open[id]);
    if (node->cluster_cuts < st_.model.cluster_cuts.size() &&
        cluster_rows_hold(st_.model, node->cluster_cuts, node->x,
                          st_.s.lp.primal_feasibility_tolerance)) {
      // Solved before the incumbent's cluster rows came, and its point meets them: its stored
      // basis (widened with their logicals basic) is optimal for the LP with them, the point
      // and the bound stay. (A factor it kept is of the LP without them: choose_branching
      // takes a factor only when its rows and basis are the node's.)
      node->cluster_cuts = st_.model.cluster_cuts.size();
    }
    if (node->cluster_cuts < st_.model.cluster_cuts.size()) {
      // Solved before the incumbent's cluster rows came and its point violates one: its LP
      // again with them (warm, one LP), then queued by its new bound or pruned.
      LpResult lp;
      int rows = 0;
      const LpStatus status = solve_node_lp(st_.model, dec, &node->basis, node->rows, st_.s.lp, &lp,
                                            &rows, &st_.lp_iterations);
      if (status == LpStatus::kOptimal || status == LpStatus::kInfeasible) {
        if (admit(id, dec, lp, status, rows)) queue_.push(st_.open[id]->bound, id);
        continue;
      }
      // A failed re-solve: the node is branched on with its old LP (its bound is still valid).
    }
    task->id = id;
    task->dec = std::move(dec);
    task->node = std::move(node);
    return true;
  }
}

SolveStatus BranchAndBound::tree_search() {
  std::vector<NodeTask> batch;
  for (;;) {
    batch.clear();
    bool limit = false;
    SolveStatus stop = SolveStatus::kOptimal;
    for (int slot = 0; slot < static_cast<int>(dive_.size()); ++slot) {
      NodeTask task;
      if (!take_node(slot, &task, &limit, &stop)) break;
      batch.push_back(std::move(task));
    }
    if (batch.empty()) return stop;
    pool_.run(static_cast<int>(batch.size()),
              [&](int k) { compute_branching(&batch[k], &slot_rows_[k]); });
    bool stopped = false;
    for (size_t k = 0; k < batch.size(); ++k)
      if (!apply_branching(static_cast<int>(k), &batch[k])) stopped = true;
    if (stopped) return SolveStatus::kTimeLimit;
    if (limit) return stop;
  }
}

LpStatus BranchAndBound::solve_root(LpResult* lp, int* rows) {
  LpStatus status = solve_root_with_cuts(st_, lp, rows);
  if (status == LpStatus::kOptimal && st_.s.symmetry != 0) {
    // Symmetry-breaking rows, their classes chosen from the root point; the root again with
    // them (they go before the hull cuts, so from scratch).
    const std::vector<Vec2> q = targets_of(st_.model, lp->x);
    st_.model.order_rows = symmetry_orders(st_.model, &q);
    if (std::getenv("FORMBENCH_MILP_TRACE"))
      std::fprintf(stderr, "symmetry: %zu order rows\n", st_.model.order_rows.size());
    if (!st_.model.order_rows.empty()) {
      debug_start(st_);  // the debug solution in the classes' order
      status = solve_root_with_cuts(st_, lp, rows);
    }
  }
  if (status == LpStatus::kOptimal && st_.s.cluster_cut_nodes > 0) {
    ClusterCutStats c;
    const double before = lp->objective;
    status = add_cluster_cuts(st_, lp, rows, static_cast<long>(st_.s.cluster_cut_nodes), &c);
    if (std::getenv("FORMBENCH_MILP_TRACE"))
      std::fprintf(
          stderr, "cluster cuts: %d in %d rounds (%d kept), %ld LPs, root %.12g -> %.12g, %.3f s\n",
          c.cuts, c.rounds, c.kept, c.lps, before, lp->objective, st_.clock.elapsed());
  }
  if (status == LpStatus::kOptimal) {
    root_basis_ = lp->basis;
    root_rows_ = *rows;
    root_bound_ = lp->objective;
    root_x_ = lp->x;
    root_dual_ = lp->row_dual;
  }
  return status;
}

FormationResult BranchAndBound::run() {
  debug_start(st_);
  st_.add_record(-1, {});
  st_.nodes = 1;
  std::string why;
  if (st_.s.packing_bound != 0 && packing_infeasible(st_.model, &why)) {
    if (std::getenv("FORMBENCH_MILP_TRACE"))
      std::fprintf(stderr, "packing bound: infeasible, %s\n", why.c_str());
    return finish(SolveStatus::kOptimal, HUGE_VAL);  // no leaf: the exact proof is the bound
  }
  {
    LpResult lp;
    int rows = 0;
    const LpStatus status = solve_root(&lp, &rows);
    if (admit(0, {}, lp, status, rows)) queue_.push(st_.open[0]->bound, 0);
  }
  if (st_.open[0] && st_.s.face_search_nodes > 0) {
    const HeuristicStats h = optimal_face_search(st_, *st_.open[0], face_search_budget());
    st_.nodes += h.nodes;
    if (std::getenv("FORMBENCH_MILP_TRACE"))
      std::fprintf(stderr, "face search: %ld LPs, %s, root bound %.12g, %.3f s\n", h.nodes,
                   h.found ? "found" : "none", st_.open[0]->bound, st_.clock.elapsed());
  }
  if (st_.open[0] && st_.incumbent.value == HUGE_VAL && st_.s.lattice_start != 0) {
    const LatticeStats l = lattice_start(st_);
    if (std::getenv("FORMBENCH_MILP_TRACE"))
      std::fprintf(stderr, "lattice start: %ld LPs, %s, objective %.12g, %.3f s\n", l.lps,
                   l.found ? "found" : "none", st_.incumbent.value, st_.clock.elapsed());
    if (l.found) improve_incumbent("lattice start");
  }
  if (st_.incumbent.value < HUGE_VAL) {
    improve_by_neighbourhoods();
    incumbent_cluster_cuts();
  }
  const SolveStatus stop = tree_search();
  double bound = st_.incumbent.value;
  for (const auto& on : st_.open)
    if (on) bound = std::min(bound, on->bound);
  return finish(stop, bound);
}

FormationResult BranchAndBound::finish(SolveStatus stop, double bound) {
  FormationResult res = finish_result(st_, stop, bound);
  debug_finish(st_, res.status, res.objective);
  res.debug_violations = st_.debug_violations;
  res.debug_message = st_.debug_message;
  return res;
}

}  // namespace

FormationResult run_search(const Instance& inst, const Settings& s, const Clock& clock) {
  BranchAndBound bb(inst, s, clock);
  return bb.run();
}

}  // namespace formbench::milp::detail
