// Node selection: best bound first (ties: the oldest node), except that the search dives into
// the best child of the node it just branched on (the dive is the search's own primal
// heuristic: it repairs the violations one at a time by the cheapest disjunct).
#pragma once

#include <queue>
#include <utility>
#include <vector>

namespace formbench::milp::detail {

class NodeQueue {
 public:
  void push(double bound, long id) { heap_.push({bound, id}); }
  // The node the next pop() returns before the heap (-1: none).
  void set_dive(long id) { dive_ = id; }
  bool empty() const { return dive_ < 0 && heap_.empty(); }
  // The dive's node if set, else the best-bound node. Ids may be stale (already taken by a
  // dive): the caller skips those.
  long pop() {
    if (dive_ >= 0) {
      const long id = dive_;
      dive_ = -1;
      return id;
    }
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
  long dive_ = -1;
};

}  // namespace formbench::milp::detail
