// Printing exact targets as doubles that a user can take as they are: the exact (rational)
// optimum often lies on an edge of F, and its nearest double can fall outside by an ulp. These
// helpers choose, for each exact point, a double point that lies in F both exactly (rational
// point in polygon) and by lib's floating-point Footprint::contains.
#pragma once

#include <gmpxx.h>

#include <string>

#include "formbench/lib/geometry.h"
#include "model.h"

namespace formbench::milp::detail {

// Parses a target coordinate as printed in `exact_targets` ("p/q" or an integer, exactly) or as
// a decimal double (the double's exact value); false when s is neither.
bool parse_rational(const std::string& s, mpq_class* q);

// Exact point in polygon with holes, boundary included (defined in exact.cc, the checker's).
bool exact_footprint_contains(const Footprint& f, const mpq_class& x, const mpq_class& y);

// The nearest double to q (GMP's get_d truncates).
double nearest_double(const mpq_class& q);

// A point inside the region (box centre, or the vertex average of a convex piece).
Vec2 region_interior_point(const Region& r);

// A double point close to the exact point (x, y) of F that lies in F exactly and by
// Footprint::contains: the nearest double when it does; else the closest (in L1) passing point
// of the smallest ring of neighbouring doubles (up to 8 ulps away in each coordinate); else the
// exact point moved towards `toward` (a point inside F's piece that holds (x, y)) by fractions
// 2^-52, 2^-51, ..., 1 of the way, each rounded to nearest. When none passes, the nearest double
// is returned and *ok (if given) is false; check_targets (targets_check.h) reports it either way.
Vec2 round_into_footprint(const Footprint& f, const mpq_class& x, const mpq_class& y, Vec2 toward,
                          bool* ok = nullptr);

}  // namespace formbench::milp::detail
