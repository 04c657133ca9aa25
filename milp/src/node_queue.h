// Node selection: best bound first (ties: the oldest node), except that each of the search's
// batch slots dives into the best child of the node it just branched on (search.cc; the dive is
// the search's own primal heuristic: it repairs the violations one at a time by the cheapest
// disjunct). This is the best-first part; the dives are the search's.
#pragma once

#include <queue>
#include <utility>
#include <vector>

namespace formbench::milp::detail {

class NodeQueue {
 public:
  void push(double bound, long id) { heap_.push({bound, id}); }
  bool empty() const { return heap_.empty(); }
  // The best-bound node. Ids may be stale (already taken by a dive): the caller skips those.
  long pop() {
    const long id = heap_.top().second;
    heap_.pop();
    return id;
  }

 private:
  using Entry = std::pair<double, long>;  // (bound, id)
  struct Worse {
    bool operator()(const Entry& a, const Entry& b) const {
      return a.first > b.first || (a.first == b.first && a.second > b.second);
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, Worse> heap_;
};

}  // namespace formbench::milp::detail
