// Tuning the load-feedback controller's gains with NLopt (derivative-free), the way the paper
// tuned MAPPO's hyperparameters: on training scenes whose seeds are disjoint from the
// evaluation seeds (evaluation uses seeds 0..R-1; training starts at kTrainingSeedBase).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "formbench/lib/scene.h"
#include "formbench/policy/scripted.h"

namespace formbench::policy {

// First training scene seed; evaluations use seeds below it.
constexpr std::uint64_t kTrainingSeedBase = 1000000;

struct TuneSettings {
  std::vector<Env> envs{Env::kE1, Env::kE3, Env::kE5};
  std::vector<int> team_sizes{3, 10, 20};
  int runs = 20;  // training episodes per (env, N)
  std::uint64_t seed = kTrainingSeedBase;
  int max_evaluations = 60;          // NLopt budget
  std::string algorithm = "bobyqa";  // "bobyqa" (NLOPT_LN_BOBYQA) or "neldermead"
  int jobs = 1;
  EpisodeSettings episode{};
};

struct TuneResult {
  LoadFeedbackGains initial, best;
  double initial_score = 0, best_score = 0;  // training score (lower is better)
  double best_sr = 0, best_mes = 0;          // mean SR and MES over the training cells
  int evaluations = 0;
  std::string nlopt_status;
};

// The training score of gains: -(mean SR) + 0.2 * (mean MES / max_steps) over the cells, so
// success counts first and speed breaks ties. Also returns the mean SR and MES.
double training_score(const LoadFeedbackGains& gains, const TuneSettings& s, double* mean_sr,
                      double* mean_mes);

// Minimises training_score over the box LoadFeedbackGains::lower_bounds() .. upper_bounds()
// (scaled to [0, 1]) from `start`, within s.max_evaluations evaluations. progress, when set, is
// called after every evaluation. Throws InputError on bad settings (seed below
// kTrainingSeedBase + ..., unknown algorithm).
TuneResult tune_load_feedback(
    const LoadFeedbackGains& start, const TuneSettings& s,
    const std::function<void(int, double, const LoadFeedbackGains&)>& progress = nullptr);

}  // namespace formbench::policy
