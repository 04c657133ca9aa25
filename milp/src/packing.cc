#include "packing.h"

#include <gmpxx.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

namespace formbench::milp::detail {
namespace {

using Q = mpq_class;

// A box as exact intervals: u along the strip axis (oriented so that strips run from the
// least u upwards), v across.
struct StripBox {
  Q u0, u1, v0, v1;
};

std::vector<StripBox> oriented_boxes(const Model& m, int axis, int sign) {
  std::vector<StripBox> out;
  for (const Region& r : m.regions) {
    const Q lo(axis == 0 ? r.box.min.x : r.box.min.y), hi(axis == 0 ? r.box.max.x : r.box.max.y);
    const Q v0(axis == 0 ? r.box.min.y : r.box.min.x), v1(axis == 0 ? r.box.max.y : r.box.max.x);
    if (sign > 0)
      out.push_back({lo, hi, v0, v1});
    else
      out.push_back({-hi, -lo, v0, v1});
  }
  return out;
}

// Most robots pairwise s apart in v within the union of the boxes meeting strip [a, a + s).
long strip_capacity(const std::vector<StripBox>& boxes, const Q& a, const Q& s) {
  std::vector<std::pair<Q, Q>> iv;
  for (const StripBox& b : boxes)
    if (b.u1 >= a && b.u0 < a + s) iv.push_back({b.v0, b.v1});
  std::sort(iv.begin(), iv.end());
  long cap = 0;
  for (size_t k = 0; k < iv.size();) {
    Q lo = iv[k].first, hi = iv[k].second;
    for (++k; k < iv.size() && iv[k].first <= hi; ++k) hi = std::max(hi, iv[k].second);
    const Q len_over_s = (hi - lo) / s;
    mpz_class fl;
    mpz_fdiv_q(fl.get_mpz_t(), len_over_s.get_num_mpz_t(), len_over_s.get_den_mpz_t());
    cap += fl.get_si() + 1;
  }
  return cap;
}

enum class Fit { kFits, kNoFit, kUnknown };

// The least sum of u over n robots (kNoFit: n robots do not fit at all; kUnknown: too many
// strips to count, no conclusion). Strips that meet no box are skipped in one step.
Fit least_sum(const std::vector<StripBox>& boxes, int n, const Q& s, Q* sum) {
  Q lo = boxes[0].u0, hi = boxes[0].u1;
  for (const StripBox& b : boxes) {
    lo = std::min(lo, b.u0);
    hi = std::max(hi, b.u1);
  }
  *sum = 0;
  long left = n;
  long k = 0;
  for (int strips = 0; left > 0; ++strips) {
    const Q a = lo + Q(k) * s;
    if (a > hi) return Fit::kNoFit;
    if (strips > 100000) return Fit::kUnknown;
    const long cap = strip_capacity(boxes, a, s);
    if (cap == 0) {
      // Jump to the strip holding the next box's start.
      Q next = hi;
      for (const StripBox& b : boxes)
        if (b.u0 >= a + s) next = std::min(next, b.u0);
      const Q steps = (next - lo) / s;
      mpz_class fl;
      mpz_fdiv_q(fl.get_mpz_t(), steps.get_num_mpz_t(), steps.get_den_mpz_t());
      k = std::max(k + 1, fl.get_si());
      continue;
    }
    const long t = std::min(left, cap);
    *sum += Q(t) * a;
    left -= t;
    ++k;
  }
  return Fit::kFits;
}

}  // namespace

bool packing_infeasible(const Model& m, std::string* why) {
  if (m.facets.size() != 4 || m.regions.empty() || !(m.spacing > 0) || m.n < 2) return false;
  const Q s(m.spacing);
  for (int axis = 0; axis < 2; ++axis)
    for (int sign : {1, -1}) {
      const std::vector<StripBox> boxes = oriented_boxes(m, axis, sign);
      Q least;
      char buf[200];
      const Fit fit = least_sum(boxes, m.n, s, &least);
      if (fit == Fit::kUnknown) return false;
      if (fit == Fit::kNoFit) {
        std::snprintf(buf, sizeof buf, "%d robots do not fit in F's strips at spacing %g", m.n,
                      m.spacing);
        *why = buf;
        return true;
      }
      // The centroid row: sum of the coordinate = N c; along -u the sum is -N c.
      const Q need = Q(sign) * Q(m.n) * Q(axis == 0 ? m.com.x : m.com.y);
      if (need < least) {
        std::snprintf(buf, sizeof buf, "%c: %sN c = %.9g %s %.9g, the %s sum the strips allow",
                      axis == 0 ? 'x' : 'y', sign > 0 ? "" : "-", need.get_d(), "<", least.get_d(),
                      sign > 0 ? "least" : "least (negated)");
        *why = buf;
        return true;
      }
    }
  return false;
}

}  // namespace formbench::milp::detail
