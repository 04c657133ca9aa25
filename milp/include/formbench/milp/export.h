// The formation MILP of formation.h written as a standard big-M MILP, so that CBC, GLPK or
// HiGHS can solve the same problem for comparison (SPEC §3).
#pragma once

#include <iosfwd>
#include <string>

#include "formbench/lib/instance.h"

namespace formbench::milp {

// The big-M MILP: continuous X_i, Y_i in F's bounding box and deviations u_i >= |x_i - X_i|,
// v_i >= |y_i - Y_i| (minimise sum u + v); the centroid rows sum X = N c_x, sum Y = N c_y;
// binaries z_i_k (sum_k z_i_k = 1) switching on region k's box sides and slanted edges; and
// binaries w_i_j_d (sum_d >= 1) switching on one of the spacing half-planes (four for
// spacing_facets = 4, the L-infinity case; K facet normals otherwise, see Settings). Every M is
// the tightest the bounding box allows, so the LP relaxations are as strong as big-M permits.
// Numbers are printed with 17 significant digits (round-trip exact for doubles).
// The writers stream the model row by row (column by column for MPS) and hold O(N) memory; the
// string forms are for small instances (tests).
void write_milp_lp(std::ostream& out, const Instance& instance,
                   int spacing_facets = 4);  // CPLEX LP format
void write_milp_mps(std::ostream& out, const Instance& instance,
                    int spacing_facets = 4);  // MPS, no spaces in names
std::string milp_as_lp(const Instance& instance, int spacing_facets = 4);
std::string milp_as_mps(const Instance& instance, int spacing_facets = 4);

}  // namespace formbench::milp
