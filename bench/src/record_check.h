// Validation of a stored run record (DIR/runs/NNNNNNNN.json) before --resume, merge or a report
// takes it into the tables.
#pragma once

#include <string>

#include "formbench/bench/study.h"

namespace formbench::bench {

// Refuses (InputError "<source>: <problem>") a record whose values are impossible or disagree
// with its own run: N outside [1, kMaxRobots], a formation of another size or not finite, load
// metrics other than lib's load model gives for that formation on the run's regenerated scene
// (num_inside, S_load in [0, 2], tau_s(N), max load difference, success flags), steps outside
// [0, max_steps], an unknown score status, a negative or non-finite L1 cost, L1 below the
// proven bound, an L1 cost that is not the L1 distance from the formation to the stored optimal
// formation, negative or non-finite times.
void check_record(const RunRecord& r, const std::string& source);

}  // namespace formbench::bench
