#include "formbench/policy/tune.h"

#include <algorithm>
#include <array>
#include <limits>
#include <nlopt.hpp>

#include "formbench/lib/error.h"
#include "formbench/lib/limits.h"

namespace formbench::policy {

double training_score(const LoadFeedbackGains& gains, const TuneSettings& s, double* mean_sr,
                      double* mean_mes) {
  double sr = 0, mes = 0;
  int cells = 0;
  const LoadFeedbackController c(gains);
  for (Env env : s.envs) {
    for (int n : s.team_sizes) {
      const EvaluationResult r = evaluate(env, n, s.runs, s.seed, c, s.episode, s.jobs);
      sr += r.sr;
      // Cells without a success count as taking the whole horizon.
      mes += r.sr > 0 ? r.mes : s.episode.max_steps;
      ++cells;
    }
  }
  sr /= cells;
  mes /= cells;
  if (mean_sr) *mean_sr = sr;
  if (mean_mes) *mean_mes = mes;
  return -sr + 0.2 * mes / s.episode.max_steps;
}

TuneResult tune_load_feedback(
    const LoadFeedbackGains& start, const TuneSettings& s,
    const std::function<void(int, double, const LoadFeedbackGains&)>& progress) {
  require(!s.envs.empty() && !s.team_sizes.empty(),
          "tune needs at least one environment and team size");
  require(s.runs >= 1, "--runs must be at least 1");
  require(s.max_evaluations >= 1, "--max-evals must be at least 1");
  // Checked here, not only inside evaluate(): NLopt stops on any exception from the objective,
  // and a bad setting must not pass for a finished run with zero evaluations.
  for (int n : s.team_sizes)
    require(n >= 1 && n <= kMaxRobots, "--n must lie in [1, " + std::to_string(kMaxRobots) + "]");
  require(s.jobs >= 1, "--jobs must be at least 1");
  require(s.episode.max_steps >= 1, "--max-steps must be at least 1");
  // Training scenes must never be evaluation scenes.
  require(s.seed >= kTrainingSeedBase,
          "--seed must be at least " + std::to_string(kTrainingSeedBase) +
              " so that training seeds stay disjoint from evaluation seeds");
  nlopt::algorithm alg;
  if (s.algorithm == "bobyqa")
    alg = nlopt::LN_BOBYQA;
  else if (s.algorithm == "neldermead")
    alg = nlopt::LN_NELDERMEAD;
  else
    throw InputError("unknown tuning algorithm '" + s.algorithm +
                     "' (expected bobyqa or neldermead)");

  constexpr int k = LoadFeedbackGains::kCount;
  const auto& lo = LoadFeedbackGains::lower_bounds();
  const auto& hi = LoadFeedbackGains::upper_bounds();
  const auto to_gains = [&](const std::vector<double>& x) {
    std::array<double, k> a;
    for (int i = 0; i < k; ++i)
      a[static_cast<size_t>(i)] =
          lo[static_cast<size_t>(i)] +
          x[static_cast<size_t>(i)] * (hi[static_cast<size_t>(i)] - lo[static_cast<size_t>(i)]);
    return LoadFeedbackGains::from_array(a);
  };
  std::vector<double> x(k);
  const auto a0 = start.to_array();
  for (int i = 0; i < k; ++i) {
    const size_t u = static_cast<size_t>(i);
    x[u] = std::clamp((a0[u] - lo[u]) / (hi[u] - lo[u]), 0.0, 1.0);
  }

  TuneResult result;
  result.initial = to_gains(x);
  struct Ctx {
    const TuneSettings* s;
    std::function<LoadFeedbackGains(const std::vector<double>&)> to_gains;
    const std::function<void(int, double, const LoadFeedbackGains&)>* progress;
    TuneResult* result;
  } ctx{&s, to_gains, &progress, &result};
  result.best_score = std::numeric_limits<double>::infinity();
  nlopt::opt opt(alg, k);
  opt.set_lower_bounds(std::vector<double>(k, 0.0));
  opt.set_upper_bounds(std::vector<double>(k, 1.0));
  opt.set_maxeval(s.max_evaluations);
  opt.set_initial_step(0.15);
  opt.set_min_objective(
      [](const std::vector<double>& xv, std::vector<double>&, void* data) {
        Ctx& c = *static_cast<Ctx*>(data);
        const LoadFeedbackGains g = c.to_gains(xv);
        double sr = 0, mes = 0;
        const double f = training_score(g, *c.s, &sr, &mes);
        TuneResult& r = *c.result;
        if (r.evaluations == 0) r.initial_score = f;
        ++r.evaluations;
        if (f < r.best_score) {
          r.best_score = f;
          r.best = g;
          r.best_sr = sr;
          r.best_mes = mes;
        }
        if (*c.progress) (*c.progress)(r.evaluations, f, g);
        return f;
      },
      &ctx);
  double f = 0;
  try {
    const nlopt::result status = opt.optimize(x, f);
    result.nlopt_status = status == nlopt::MAXEVAL_REACHED
                              ? "maxeval_reached"
                              : "converged (" + std::to_string(static_cast<int>(status)) + ")";
  } catch (const InputError&) {
    throw;  // bad input met inside an evaluation is an error, not a stopping reason
  } catch (const std::exception& e) {
    // NLopt reports round-off limited progress as an exception; the best point is still valid.
    result.nlopt_status = std::string("stopped: ") + e.what();
  }
  return result;
}

}  // namespace formbench::policy
