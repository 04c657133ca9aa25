// Symmetry of robots that start on one side outside F's bounding box.
//
// A robot whose start lies left of the box (x_i <= box.min.x) pays X_i - x_i for its x at every
// target of the box: linear, with the same slope for all such robots. Permuting the targets of
// these robots among themselves keeps the sum of their x costs, keeps every constraint (the set
// of targets is the same), and the y costs sum |Y_pi(i) - y_i| are least for the sorted matching
// (a 1-D L1 assignment). So some optimal formation has, within that class, Y ordered as the
// starts' y are: Y_i <= Y_j whenever (y_i, i) < (y_j, j). The same holds right of the box (order
// Y by y), below and above it (order X by x). Each robot is put in one class (a corner robot
// qualifies for two: it goes where more robots of the class have their root target closer than
// the spacing to its own, ties to the larger class), so the permutations do not interact and
// all the orders hold at once in some optimal formation.
//
// The order rows are rows of every node LP (Model::order_rows): the search then covers only the
// ordered formations. Its bound is still a bound on the optimum (the minimum over the ordered
// formations is the minimum over all), and a spacing pair of one class loses the disjunct that
// contradicts its order, so the k! relabellings of k robots piled at one point of F are not
// searched k! times. Valid for any spacing polygon (the argument never looks at the spacing).
#pragma once

#include <vector>

#include "model.h"

namespace formbench::milp::detail {

// The order rows of model m (consecutive robots of each class, the class's coordinate); root:
// the root LP's targets, to choose the class of corner robots (null: the larger class).
std::vector<OrderRow> symmetry_orders(const Model& m, const std::vector<Vec2>* root = nullptr);

// The classes of m.order_rows: each one's robots in order (consecutive rows lo -> hi of one
// coordinate c form a chain).
struct OrderChain {
  std::vector<int> robots;
  int c;
};
std::vector<OrderChain> order_chains(const Model& m);

// Permutes targets q within every class of m.order_rows so that they satisfy the order rows;
// by the argument above the cost sum_i |p_i - q_i|_1 does not rise. (For the debug solution and
// the lattice start's assignment.)
void canonical_order(const Model& m, std::vector<Vec2>* q);

}  // namespace formbench::milp::detail
