// Documented size limits shared by every command (README "Limits").
#pragma once

namespace formbench {

// The largest team any command accepts: scenes (`scene`, `eval`, studies' --n, `tune`),
// instance files (`load`, `formation`, `optimal`, `render`), weights files' n_agents and
// stored run records. Chosen so that every command finishes in reasonable time at this N:
// `formation --method dud_em` took 25 s at N = 200 and did not finish in 300 s at N = 1000
// (ccvt: 4 s and 261 s; README "Limits"); the MILP benchmarks go up to N = 200.
constexpr int kMaxRobots = 200;

// Coordinates are metres; beyond this magnitude sums of squares over a team overflow or lose
// every significant digit (the load model and the MILP's exact bounds), so instance files,
// targets and trajectories beyond it are refused.
constexpr double kMaxCoordinate = 1e9;

}  // namespace formbench
