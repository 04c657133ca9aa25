#include "record_check.h"

#include <cmath>
#include <set>

#include "formbench/lib/error.h"
#include "formbench/lib/limits.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"

namespace formbench::bench {
namespace {

bool close(double a, double b, double rel = 1e-9) {
  return std::abs(a - b) <= rel * (1.0 + std::max(std::abs(a), std::abs(b)));
}

}  // namespace

void check_record(const RunRecord& r, const std::string& source) {
  auto bad = [&](const std::string& what) {
    throw InputError(source + ": impossible run record (" + what + ")");
  };
  const RunSpec& s = r.spec;
  if (s.n < 1 || s.n > kMaxRobots)
    bad("n = " + std::to_string(s.n) + " outside [1, " + std::to_string(kMaxRobots) + "]");
  if (s.run < 0) bad("negative run number");
  if (s.max_steps < 0) bad("negative max_steps");
  const std::size_t n = static_cast<std::size_t>(s.n);
  if (r.formation.size() != n)
    bad(std::to_string(r.formation.size()) + " formation positions for n = " + std::to_string(s.n));
  for (const Vec2& p : r.formation)
    if (!is_finite(p)) bad("a formation position is not finite");
  if (!r.trajectory.empty() && r.trajectory.size() != n)
    bad(std::to_string(r.trajectory.size()) + " trajectories for n = " + std::to_string(s.n));
  if (r.num_inside < 0 || r.num_inside > s.n)
    bad("num_inside = " + std::to_string(r.num_inside) + " outside [0, n]");
  for (double v : {r.s_load, r.tau_s, r.max_load_diff})
    if (!std::isfinite(v)) bad("a load metric is missing or not finite");
  if (r.s_load < 0 || r.s_load > 2) bad("s_load outside [0, 2]");
  if (r.max_load_diff < 0) bad("negative max_load_diff");
  if (r.steps < 0 || (r.rollout && r.steps > s.max_steps)) bad("steps outside [0, max_steps]");
  if (r.success_step && (*r.success_step < 0 || *r.success_step > r.steps))
    bad("success_step outside [0, steps]");
  if (!std::isfinite(r.method_seconds) || r.method_seconds < 0 || !std::isfinite(r.score_seconds) ||
      r.score_seconds < 0)
    bad("a time is negative or not finite");

  // The score.
  static const std::set<std::string> kStatuses = {"optimal",    "infeasible",        "time_limit",
                                                  "node_limit", "numerical_trouble", "unscored"};
  const Score& sc = r.score;
  if (kStatuses.count(sc.status) == 0) bad("unknown score status '" + sc.status + "'");
  if (!std::isnan(sc.l1_cost) && (!std::isfinite(sc.l1_cost) || sc.l1_cost < 0))
    bad("L1 cost negative or not finite");
  if (!std::isnan(sc.bound) && (!std::isfinite(sc.bound) || sc.bound < 0))
    bad("L1 bound negative or not finite");
  if (sc.status == "optimal" && std::isnan(sc.l1_cost)) bad("status optimal without an L1 cost");
  if (!std::isnan(sc.l1_cost) && !std::isnan(sc.bound) &&
      sc.l1_cost < sc.bound - 1e-6 * (1.0 + std::abs(sc.bound)))
    bad("L1 cost below its proven bound");
  if (!sc.optimal.empty()) {
    if (sc.optimal.size() != n) bad("optimal formation of another size than n");
    double l1 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_finite(sc.optimal[i])) bad("an optimal position is not finite");
      l1 += std::abs(sc.optimal[i].x - r.formation[i].x) +
            std::abs(sc.optimal[i].y - r.formation[i].y);
    }
    if (std::isnan(sc.l1_cost) || !close(l1, sc.l1_cost, 1e-6))
      bad("L1 cost is not the L1 distance from the formation to its optimal formation");
  }

  // The load metrics must be what lib's load model gives on the run's own scene.
  const Scene scene = generate_scene(s.env, s.n, s.scene_seed);
  const LoadResult lr = evaluate_loads(scene.footprint, scene.com, r.formation);
  if (lr.num_inside != r.num_inside || lr.all_inside != r.all_inside || lr.success != r.success ||
      lr.strict_success != r.strict_success || !close(lr.s_load, r.s_load) ||
      !close(lr.tau_s, r.tau_s) || !close(lr.max_load_diff, r.max_load_diff))
    bad("load metrics differ from the load model's for its formation on its scene");
}

}  // namespace formbench::bench
