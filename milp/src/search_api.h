// Entry point of the branch-and-bound (search.cc), called by closest_balanced_formation.
#pragma once

#include "formbench/milp/formation.h"
#include "search.h"

namespace formbench::milp::detail {

// Solves a validated instance; clock started when the call did (the time limit covers
// everything from there, model building and certification included).
FormationResult run_search(const Instance& inst, const Settings& s, const Clock& clock);

}  // namespace formbench::milp::detail
