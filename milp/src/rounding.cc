#include "rounding.h"

#include <algorithm>
#include <cmath>

#include "formbench/milp/targets_check.h"

namespace formbench::milp {
namespace detail {
namespace {

using Q = mpq_class;

Q abs_q(const Q& q) { return q < 0 ? Q(-q) : q; }

// k steps of one ulp from d (k < 0: downwards).
double ulp_steps(double d, int k) {
  for (; k > 0; --k) d = std::nextafter(d, HUGE_VAL);
  for (; k < 0; ++k) d = std::nextafter(d, -HUGE_VAL);
  return d;
}

bool inside_both(const Footprint& f, double x, double y) {
  return f.contains({x, y}) && exact_footprint_contains(f, Q(x), Q(y));
}

}  // namespace

bool parse_rational(const std::string& s, mpq_class* q) {
  try {
    if (s.find('/') != std::string::npos || s.find_first_of(".eE") == std::string::npos) {
      *q = mpq_class(s);
      q->canonicalize();
    } else {
      *q = mpq_class(std::stod(s));
    }
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

double nearest_double(const mpq_class& q) {
  double best = q.get_d();
  Q err = abs_q(Q(best) - q);
  for (double c : {std::nextafter(best, -HUGE_VAL), std::nextafter(best, HUGE_VAL)}) {
    if (!std::isfinite(c)) continue;
    const Q e = abs_q(Q(c) - q);
    if (e < err) {
      err = e;
      best = c;
    }
  }
  return best;
}

Vec2 region_interior_point(const Region& r) {
  if (r.ring.empty()) return {0.5 * (r.box.min.x + r.box.max.x), 0.5 * (r.box.min.y + r.box.max.y)};
  Vec2 s{0, 0};
  for (const Vec2& v : r.ring) s = s + v;
  return s * (1.0 / static_cast<double>(r.ring.size()));
}

Vec2 round_into_footprint(const Footprint& f, const mpq_class& x, const mpq_class& y, Vec2 toward,
                          bool* ok) {
  if (ok) *ok = true;
  const double x0 = nearest_double(x), y0 = nearest_double(y);
  if (inside_both(f, x0, y0)) return {x0, y0};
  constexpr int kMaxUlps = 8;
  for (int r = 1; r <= kMaxUlps; ++r) {
    bool found = false;
    Vec2 best;
    Q best_d;
    for (int i = -r; i <= r; ++i)
      for (int j = -r; j <= r; ++j) {
        if (std::max(std::abs(i), std::abs(j)) != r) continue;
        const double a = ulp_steps(x0, i), b = ulp_steps(y0, j);
        if (!inside_both(f, a, b)) continue;
        const Q d = abs_q(Q(a) - x) + abs_q(Q(b) - y);
        if (!found || d < best_d) {
          found = true;
          best = {a, b};
          best_d = d;
        }
      }
    if (found) return best;
  }
  const Q tx(toward.x), ty(toward.y);
  for (int e = -52; e <= 0; ++e) {
    const Q t(std::ldexp(1.0, e));
    const double a = nearest_double(x + t * (tx - x)), b = nearest_double(y + t * (ty - y));
    if (inside_both(f, a, b)) return {a, b};
  }
  if (ok) *ok = false;
  return {x0, y0};
}

}  // namespace detail

namespace {

using Q = mpq_class;

Q abs_q(const Q& q) { return q < 0 ? Q(-q) : q; }

double round_up(const Q& q) {
  double d = detail::nearest_double(q);
  if (Q(d) < q) d = std::nextafter(d, HUGE_VAL);
  return d;
}

}  // namespace

TargetsCheck check_targets(const Instance& instance, const std::vector<Vec2>& targets,
                           int spacing_facets) {
  TargetsCheck c;
  const size_t n = targets.size();
  c.n = static_cast<int>(n);
  Q sx = 0, sy = 0, cost = 0;
  for (size_t i = 0; i < n; ++i) {
    const Q x(targets[i].x), y(targets[i].y);
    c.inside += instance.footprint.contains(targets[i]);
    c.exactly_inside += detail::exact_footprint_contains(instance.footprint, x, y);
    sx += x;
    sy += y;
    if (i < instance.robots.size())
      cost += abs_q(Q(instance.robots[i].x) - x) + abs_q(Q(instance.robots[i].y) - y);
  }
  c.l1_cost = detail::nearest_double(cost);
  if (n > 0) {
    const Q nn(static_cast<long>(n));
    c.centroid_error =
        round_up(std::max(abs_q(sx / nn - Q(instance.com.x)), abs_q(sy / nn - Q(instance.com.y))));
  }
  const std::vector<Vec2> normals = detail::spacing_normals(spacing_facets);
  const Q s(instance.spacing);
  Q worst = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const Q dx = Q(targets[i].x) - Q(targets[j].x), dy = Q(targets[i].y) - Q(targets[j].y);
      Q best;
      bool first = true;
      for (const Vec2& nk : normals) {
        const Q w = Q(nk.x) * dx + Q(nk.y) * dy;
        if (first || w > best) best = w;
        first = false;
      }
      if (s - best > worst) worst = s - best;
    }
  c.spacing_shortfall = round_up(worst);
  return c;
}

std::string exact_l1_cost(const Instance& instance,
                          const std::vector<std::pair<std::string, std::string>>& targets) {
  Q cost = 0;
  for (size_t i = 0; i < targets.size() && i < instance.robots.size(); ++i) {
    Q x, y;
    if (!detail::parse_rational(targets[i].first, &x) ||
        !detail::parse_rational(targets[i].second, &y))
      return "";
    cost += abs_q(Q(instance.robots[i].x) - x) + abs_q(Q(instance.robots[i].y) - y);
  }
  cost.canonicalize();
  return cost.get_str();
}

}  // namespace formbench::milp
