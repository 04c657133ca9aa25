#include "formbench/lib/load_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "formbench/lib/error.h"

namespace formbench {
namespace {
constexpr double kThresholdSlack = 1e-6;
}  // namespace

std::vector<double> equilibrium_loads(const std::vector<Vec2>& rel, double weight) {
  const Eigen::Index k = static_cast<Eigen::Index>(rel.size());
  if (k == 0) return {};
  Eigen::MatrixXd a(3, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    a(0, i) = 1.0;
    a(1, i) = rel[static_cast<size_t>(i)].x;
    a(2, i) = rel[static_cast<size_t>(i)].y;
  }
  const Eigen::Vector3d b(weight, 0.0, 0.0);
  // Complete orthogonal decomposition: the minimum-norm least-squares solution, also when A is
  // rank-deficient (k < 3, collinear robots); the paper's lstsq / pinv (Eq. 16).
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
  // A relative threshold well above rounding noise keeps near-collinear teams stable.
  cod.setThreshold(1e-12);
  const Eigen::VectorXd l = cod.solve(b);
  return std::vector<double>(l.data(), l.data() + k);
}

double load_similarity(const std::vector<double>& loads, const LoadSettings& s) {
  const size_t n = loads.size();
  if (n == 0) return 0.0;
  double dot_u = 0, norm_l = 0;
  const double u = 1.0 / static_cast<double>(n);
  for (double l : loads) {
    dot_u += l * u;
    norm_l += l * l;
  }
  norm_l = std::sqrt(norm_l);
  const double norm_u = std::sqrt(static_cast<double>(n)) * u;
  const double cosine = dot_u / (norm_l * norm_u + s.epsilon);
  return s.alpha * std::pow(cosine, s.beta);
}

double success_threshold(int n, double d, const LoadSettings& s) {
  require(n >= 1, "success threshold needs N >= 1");
  require(d >= 0 && d <= 2, "success threshold needs 0 <= d <= 2");
  const double nn = n;
  double max_norm;
  if (d >= 2) {
    max_norm = (n % 2 == 1) ? std::sqrt(nn) : std::sqrt(nn - 1);
  } else {
    // One robot carries a = (1 + d(N-1))/N, the others a - d (paper §III-F).
    max_norm =
        std::sqrt((std::pow(1 + (nn - 1) * d, 2) + (nn - 1) * std::pow(1 - d, 2)) / (nn * nn));
  }
  // Simplified form of Eq. 19 at the worst-case vector: alpha * (1 / (sqrt(N) ||L||))^beta.
  return s.alpha * std::pow(1.0 / (std::sqrt(nn) * max_norm), s.beta);
}

LoadResult evaluate_loads(const Footprint& footprint, Vec2 com, const std::vector<Vec2>& robots,
                          const LoadSettings& s) {
  const size_t n = robots.size();
  LoadResult r;
  r.loads.assign(n, 0.0);
  r.inside.assign(n, false);
  std::vector<Vec2> rel;
  std::vector<size_t> idx;
  for (size_t i = 0; i < n; ++i) {
    if (footprint.contains(robots[i])) {
      r.inside[i] = true;
      rel.push_back(robots[i] - com);
      idx.push_back(i);
    }
  }
  r.num_inside = static_cast<int>(idx.size());
  const std::vector<double> l = equilibrium_loads(rel, s.weight);
  double sum = 0;
  for (double v : l) sum += v;
  for (size_t k = 0; k < idx.size(); ++k) r.loads[idx[k]] = l[k] / (sum + s.epsilon);
  r.s_load = load_similarity(r.loads, s);
  r.tau_s = n > 0 ? success_threshold(static_cast<int>(n), s.max_load_difference, s) : 0.0;
  if (n > 0) {
    const auto [mn, mx] = std::minmax_element(r.loads.begin(), r.loads.end());
    r.max_load_diff = *mx - *mn;
  }
  r.all_inside = n > 0 && r.num_inside == static_cast<int>(n);
  // The eps terms of Eq. 17 and 19 pull S_load slightly below its exact value (for N = 1 the
  // perfect formation scores 2 - 2e-8 against tau_s = 2); a slack far below any real load
  // difference keeps the paper's criterion reachable.
  r.success = r.all_inside && r.s_load >= r.tau_s - kThresholdSlack;
  // A load vector that does not carry the weight (normalised sum far from 1, as when the
  // decomposition degenerates) is never a success, whatever its spread.
  double normalised_sum = 0;
  for (double v : r.loads) normalised_sum += v;
  r.strict_success = r.all_inside && r.max_load_diff <= s.max_load_difference &&
                     std::abs(normalised_sum - 1.0) <= 1e-6;
  return r;
}

}  // namespace formbench
