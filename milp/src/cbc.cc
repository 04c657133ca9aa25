#include "formbench/milp/cbc.h"

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "formbench/lib/scratch_dir.h"
#include "formbench/milp/export.h"

namespace formbench::milp {

CbcResult solve_with_cbc(const Instance& instance, double time_limit_s,
                         const std::string& extra_options, int spacing_facets) {
  CbcResult res;
  const ScratchDir dir("formbench_cbc_");
  if (!dir.ok()) {
    res.message = "cannot create a temporary directory";
    return res;
  }
  const std::string mps = dir.file("model.mps"), sol = dir.file("model.sol");
  {
    std::ofstream f(mps);
    write_milp_mps(f, instance, spacing_facets);
  }
  std::ostringstream cmd;
  // CBC's -sec is not a wall-clock bound (its root work ignores it; 190 s were seen with
  // -sec 10): a hard stop at 1.5 T + 5 s, reported as a time limit without a solution.
  const long wall = static_cast<long>(1.5 * time_limit_s + 5);
  cmd << "timeout -s KILL " << wall << " cbc " << mps << " -ratioGap 0 -allowableGap 1e-9 -sec "
      << time_limit_s << " " << extra_options << " -solve -solu " << sol << " > "
      << dir.file("log.txt") << " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system(cmd.str().c_str());
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(sol);
  std::string first;
  if (rc == 0 && std::getline(in, first)) {
    res.ran = true;
    std::istringstream ls(first);
    std::string word;
    ls >> word;
    if (word == "Optimal")
      res.status = "optimal";
    else if (word == "Infeasible" || first.find("infeasible") != std::string::npos)
      res.status = "infeasible";
    else if (word == "Stopped")
      res.status = "time_limit";
    else
      res.status = word;
    const size_t pos = first.find("objective value");
    if (pos != std::string::npos) res.objective = std::atof(first.c_str() + pos + 15);
    // "Stopped on time (no integer solution - continuous used)": the value is the LP
    // relaxation's, not a formation's.
    if (first.find("no integer solution") != std::string::npos) res.objective = NAN;
  } else if (WIFEXITED(rc) && WEXITSTATUS(rc) == 137) {
    res.ran = true;
    res.status = "time_limit";
    res.objective = NAN;
    res.message = "killed at the wall-clock limit of " + std::to_string(wall) + " s";
  } else {
    res.message = "cbc did not run (exit " + std::to_string(rc) + ")";
  }
  return res;
}

}  // namespace formbench::milp
