// Runs the external CBC solver (Debian coinor-cbc, `cbc` on PATH) on the exported big-M MILP,
// for the differential tests and the formbench-vs-CBC benchmark. Not used by the solver.
#pragma once

#include <string>

#include "formbench/lib/instance.h"

namespace formbench::milp {

struct CbcResult {
  bool ran = false;      // the cbc process ran and wrote a solution file
  std::string status;    // "optimal", "infeasible", "time_limit", or CBC's first word
  double objective = 0;  // when a solution was found (NaN when none was: killed at the wall
                         // limit, or stopped with only the continuous solution)
  double time_s = 0;     // wall clock of the whole cbc process
  std::string message;   // why it did not run, when !ran
};

// Writes the instance's MILP (with K = spacing_facets) as MPS to a temporary file, runs
// `cbc FILE -ratioGap 0 -allowableGap 1e-9 -sec T EXTRA -solve -solu OUT`, parses OUT and
// removes both files. time_limit_s bounds CBC's own search, and the process is killed at
// 1.5 time_limit_s + 5 s of wall clock (status time_limit, objective NaN); extra_options are passed
// verbatim (e.g. "-preprocess off": CBC 2.10.8's default preprocessing was seen to return a
// suboptimal point as "optimal" on one of these instances, see milp/README.md).
CbcResult solve_with_cbc(const Instance& instance, double time_limit_s = 600,
                         const std::string& extra_options = "", int spacing_facets = 4);

}  // namespace formbench::milp
