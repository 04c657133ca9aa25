// Reports of a study (SPEC §6): per-cell aggregates, the paper's Table III and Table IV as
// Markdown and LaTeX, runs.csv, timings.csv and summary.json.
//
// Statistics: mean and standard deviation over the runs of a cell, the deviation with divisor
// n (population form, numpy.std's default, which is what "mean ± std" in a Python-made table
// usually is). Rates are shares of runs in [0, 1], printed as percentages.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/bench/study.h"

namespace formbench::bench {

// Mean and population standard deviation of finite values; count is how many there were.
// NaN mean and std when count is 0.
struct MeanStd {
  double mean;
  double std;
  int count;
};
MeanStd mean_std(const std::vector<double>& values);

// The aggregates of one (method, env, N) cell.
struct CellSummary {
  std::string method;
  Env env = Env::kTable4;
  int n = 0;
  int runs = 0;
  MeanStd l1;               // over scored runs only (status "optimal")
  int l1_unscored = 0;      // runs without an L1 value (unscored, infeasible, limits)
  double success_rate = 0;  // paper's criterion on the final formation
  double strict_success_rate = 0;
  MeanStd s_load;
  MeanStd max_load_diff;
  double inside_rate = 0;  // share of runs with every robot inside
  // Rollouts (Table III): SR = share of runs that reached success within max_steps, MES = mean
  // first-success step over those runs (paper §IV-D).
  bool rollout = false;
  double sr = 0;
  MeanStd mes;
};

// Aggregates records into cells, ordered like the plan (env, N, method).
std::vector<CellSummary> summarize(const StudySettings& settings,
                                   const std::vector<RunRecord>& records);

// A method's name as the tables print it: random -> Random, dud_em -> DuD+EM, ccvt -> CCVT,
// start -> Start, policy:FILE -> Policy (FILE's base name), scripted:NAME -> Scripted (NAME).
std::string method_display_name(const std::string& method);

// runs.csv: one row per run in plan order, a header line first. Columns: index, method, env,
// n, run, scene_seed, method_seed, num_inside, all_inside, success, strict_success, s_load,
// tau_s, max_load_diff, l1_cost, l1_bound, solver_status, certified, rollout, reached,
// success_step, steps. Numbers in shortest round-trip form; empty fields for missing values.
// No wall-clock figures, so equal studies give equal bytes.
std::string runs_csv(const std::vector<RunRecord>& records);
// timings.csv: index, method, env, n, run, method_s, score_s.
std::string timings_csv(const std::vector<RunRecord>& records);

// The paper's tables. Table IV: one block per metric (Avg. L1 cost, Success rate, Strict
// success rate, Avg. S_load), one row per method, one column per N, mean ± std (rates as
// percentages), the best value of each column in bold. Table III: for each method, one row per
// environment and an SR/MES column pair per N. A study of the other kind prints its own table.
std::string table_markdown(const StudySettings& settings, const std::vector<CellSummary>& cells);
std::string table_latex(const StudySettings& settings, const std::vector<CellSummary>& cells);

// summary.json: formbench version, git revision, the study (settings, seed derivation, method
// and scorer descriptions), load-model constants, scene constants, and "metrics": one object
// per cell. Contains no wall-clock figure, so it is reproducible like runs.csv.
nlohmann::json summary_json(const nlohmann::json& study, const StudySettings& settings,
                            const std::vector<CellSummary>& cells);

// Writes table.md, table.tex, runs.csv, timings.csv, summary.json and figures/ into dir, each
// file atomically. Figures: for run 0 of every cell, the final formation against the scorer's
// optimal formation (Fig. 5) and, for rollouts with a trajectory, the trajectories; for Table
// III also the scene of run 0 of each (env, N).
void write_outputs(const std::string& dir, const nlohmann::json& study,
                   const StudySettings& settings, const std::vector<RunRecord>& records);

}  // namespace formbench::bench
