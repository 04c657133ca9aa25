// Interval arithmetic with outward rounding, for the safe bounds of the certification (issue 13:
// rationals only where intervals cannot decide). An Interval [lo, hi] encloses the exact real
// value of the expression it was computed by, when every input was an exact double:
// each operation computes its rounded-to-nearest result and the exact rounding error (TwoSum
// for sums, FMA for products), and steps one ulp outward only when the error says the exact
// value lies beyond it, so exact operations stay exact (degenerate intervals).
//
// Comparisons are what build_lp<T> branches on (empty boxes, which side of a bound the anchor
// is). An Interval comparison that the enclosures cannot decide (overlapping, not both the same
// exact number), and any overflow or result too close to the underflow range to trust the
// error terms, sets the thread's `IntervalFlag` so the caller discards the result and falls
// back to rationals: the interval path then never decides anything exact arithmetic would
// decide otherwise.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace formbench::milp::detail {

// Whether some Interval operation since the last reset could not be decided or trusted.
struct IntervalFlag {
  static bool& undecided() {
    thread_local bool flag = false;
    return flag;
  }
};

class Interval {
 public:
  Interval() = default;
  Interval(double v) : lo_(v), hi_(v) { check(v); }  // NOLINT: implicit, as T(double) in model.h
  Interval(int v) : Interval(static_cast<double>(v)) {}
  Interval(double lo, double hi) : lo_(lo), hi_(hi) {
    check(lo);
    check(hi);
  }
  double lo() const { return lo_; }
  double hi() const { return hi_; }

  friend Interval operator-(const Interval& a) { return {-a.hi_, -a.lo_}; }
  friend Interval operator+(const Interval& a, const Interval& b) {
    return {add_down(a.lo_, b.lo_), add_up(a.hi_, b.hi_)};
  }
  friend Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }
  friend Interval operator*(const Interval& a, const Interval& b) {
    if (a.lo_ == a.hi_ && b.lo_ == b.hi_) return {mul_down(a.lo_, b.lo_), mul_up(a.lo_, b.lo_)};
    const double c[4][2] = {{a.lo_, b.lo_}, {a.lo_, b.hi_}, {a.hi_, b.lo_}, {a.hi_, b.hi_}};
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const auto& p : c) {
      lo = std::min(lo, mul_down(p[0], p[1]));
      hi = std::max(hi, mul_up(p[0], p[1]));
    }
    return {lo, hi};
  }
  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }

  // Certain comparisons; an undecidable one sets the flag (and answers by the midpoints).
  friend bool operator<(const Interval& a, const Interval& b) {
    if (a.hi_ < b.lo_) return true;
    if (a.lo_ >= b.hi_) return false;
    return undecided(a.mid() < b.mid());
  }
  friend bool operator>(const Interval& a, const Interval& b) { return b < a; }
  friend bool operator<=(const Interval& a, const Interval& b) { return !(b < a); }
  friend bool operator>=(const Interval& a, const Interval& b) { return !(a < b); }

  // a + b rounded down (a + b >= the result exactly).
  static double add_down(double a, double b) {
    const double s = a + b;
    const double bb = s - a;
    const double e = (a - (s - bb)) + (b - bb);  // TwoSum: a + b = s + e exactly
    if (!std::isfinite(s) || tiny(s)) return undecided(true) ? -HUGE_VAL : s;
    return e < 0 ? next_down(s) : s;
  }
  // std::nextafter(v, -HUGE_VAL) for finite nonzero v, on the bits (the libm call was 2 % of a
  // search's instructions): the next double below v.
  static double next_down(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    u = v > 0 ? u - 1 : u + 1;
    std::memcpy(&v, &u, sizeof u);
    return v;
  }
  // Lower bound of min over x in [xl, xu] of d x (xl, xu enclosures of the box's ends). On a
  // nonnegative box (the LP's columns) d x >= d.lo x >= d.lo times the box's nearer or farther
  // end, which is the least of the four corner products: one product instead of four (each an
  // FMA, a libm call without -mfma), the same value.
  static double min_product(const Interval& d, const Interval& xl, const Interval& xu) {
    if (xl.lo_ >= 0) return mul_down(d.lo_, d.lo_ >= 0 ? xl.lo_ : xu.hi_);
    return std::min({mul_down(d.lo_, xl.lo_), mul_down(d.lo_, xu.hi_), mul_down(d.hi_, xl.lo_),
                     mul_down(d.hi_, xu.hi_)});
  }

 private:
  double mid() const { return 0.5 * lo_ + 0.5 * hi_; }
  static bool undecided(bool answer) {
    IntervalFlag::undecided() = true;
    return answer;
  }
  static void check(double v) {
    if (!std::isfinite(v)) IntervalFlag::undecided() = true;
  }
  // Below this magnitude the FMA / TwoSum error terms may themselves be rounded (subnormals).
  static bool tiny(double v) { return v != 0 && std::fabs(v) < 1e-280; }
  static double add_up(double a, double b) { return -add_down(-a, -b); }
  static double mul_down(double a, double b) {
    const double p = a * b;
    if (!std::isfinite(p) || tiny(p) || (p == 0 && a != 0 && b != 0))
      return undecided(true) ? -HUGE_VAL : p;
    const double e = std::fma(a, b, -p);  // a b = p + e exactly
    return e < 0 ? next_down(p) : p;
  }
  static double mul_up(double a, double b) { return -mul_down(-a, b); }

  double lo_ = 0, hi_ = 0;
};

}  // namespace formbench::milp::detail
