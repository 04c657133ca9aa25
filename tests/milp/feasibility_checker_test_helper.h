// Test helper: an independent feasibility check of a formation, written apart from the solver
// (it uses only lib's Footprint queries and plain arithmetic), and the load model's verdict.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"

namespace formbench::milp::testing {

// Empty when targets lie in the footprint (distance <= tol), their mean is the CoM (within
// tol) and every pair is L-infinity apart by spacing - tol; else the first problem.
inline std::string feasibility_problem(const Instance& inst, const std::vector<Vec2>& t,
                                       double tol = 1e-9) {
  if (t.size() != inst.robots.size()) return "wrong number of targets";
  Vec2 mean;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!is_finite(t[i])) return "target " + std::to_string(i) + " is not finite";
    if (inst.footprint.distance(t[i]) > tol)
      return "target " + std::to_string(i) + " is outside by " +
             std::to_string(inst.footprint.distance(t[i]));
    mean += t[i] / static_cast<double>(t.size());
  }
  if (std::fabs(mean.x - inst.com.x) > tol || std::fabs(mean.y - inst.com.y) > tol)
    return "centroid misses the CoM";
  for (size_t i = 0; i < t.size(); ++i)
    for (size_t j = i + 1; j < t.size(); ++j)
      if (std::max(std::fabs(t[i].x - t[j].x), std::fabs(t[i].y - t[j].y)) < inst.spacing - tol)
        return "targets " + std::to_string(i) + "," + std::to_string(j) + " too close";
  return "";
}

// sum_i |p_i - q_i|_1, computed here rather than trusted from the solver.
inline double l1_cost(const Instance& inst, const std::vector<Vec2>& t) {
  double c = 0;
  for (size_t i = 0; i < t.size(); ++i)
    c += std::fabs(inst.robots[i].x - t[i].x) + std::fabs(inst.robots[i].y - t[i].y);
  return c;
}

// S_load of the targets under the instance's footprint and CoM (2 for a balanced formation).
inline double s_load_of(const Instance& inst, const std::vector<Vec2>& t) {
  return evaluate_loads(inst.footprint, inst.com, t).s_load;
}

}  // namespace formbench::milp::testing
