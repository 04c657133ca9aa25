// An LP solved over the rationals: the last step of the incumbent's exact re-solve (exact.cc).
//
// The re-solve first solves a basis of the floating-point dual simplex exactly. On rigid
// formations (dense packings, where chains of robots spaced exactly s run between walls of F)
// that can fail whatever the tolerance: the basis's exact point lies a rounding outside a bound,
// primal tolerance 0 makes the floating-point LP "infeasible", and every margin empties the
// polytope. QSopt_ex's esolver (Debian qsopt-ex; Applegate, Cook, Dash & Espinoza 2007) then
// solves the same LP exactly, in a child process: its optimum is a rational point of the
// incumbent's decisions. (The library itself cannot be linked: QSexactStart replaces GMP's
// memory functions for the whole process, under every other thread's rationals.) The point is
// checked by the exact checker like every other, so a wrong answer cannot certify anything.
#pragma once

#include <vector>

#include <gmpxx.h>

#include "model.h"

namespace formbench::milp::detail {

// The exact optimum of lp (every column boxed) into *x; false when lp is infeasible, esolver is
// missing or fails, or it runs past time_limit_s (it is killed then). Thread-safe.
bool solve_exact_lp(const LpData<mpq_class>& lp, std::vector<mpq_class>* x,
                    double time_limit_s = 60);

}  // namespace formbench::milp::detail
