// The paper's load model (§III-D) and success criterion (§III-F), SPEC §2.
#pragma once

#include <vector>

#include "formbench/lib/geometry.h"

namespace formbench {

struct LoadSettings {
  double weight = 1.0;                // object weight w (B = (w, 0, 0))
  double epsilon = 1e-9;              // the paper's eps in the normalisation and in S_load
  double alpha = 2.0;                 // S_load scale
  double beta = 10.0;                 // S_load exponent
  double max_load_difference = 0.15;  // d in tau_s(N, d) and the strict criterion
};

struct LoadResult {
  std::vector<double> loads;  // normalised loads, robot order; 0 for robots outside
  std::vector<bool> inside;   // robot i lies in the footprint
  int num_inside = 0;
  double s_load = 0;         // load similarity score (paper Eq. 19, un-simplified form)
  double tau_s = 0;          // success threshold for this N
  double max_load_diff = 0;  // max L - min L over all N robots (zeros included)
  bool all_inside = false;
  bool success = false;         // paper's criterion: all inside and s_load >= tau_s
  bool strict_success = false;  // all inside and max_load_diff <= d
};

// Minimum-norm least-squares solution L of A L = B for the given relative positions
// (p_i - CoM), A = [1...1; x^c; y^c], B = (w, 0, 0), by a complete orthogonal decomposition, so
// that k < 3 and collinear robots are handled (paper Eq. 14-16). Not normalised.
std::vector<double> equilibrium_loads(const std::vector<Vec2>& relative_positions, double weight);

// S_load = alpha * ((L^T u) / (||L|| ||u|| + eps))^beta with u = 1/N (paper Eq. 19). Returns 0
// for an all-zero L. A negative cosine raised to an even beta is positive, as in the paper.
double load_similarity(const std::vector<double>& loads, const LoadSettings& s = {});

// tau_s(N, d): S_load of the worst load vector with max-min difference d (paper §III-F).
double success_threshold(int n, double d, const LoadSettings& s = {});

// Loads, S_load and success of robots at the given positions under the footprint with the
// given centre of mass.
LoadResult evaluate_loads(const Footprint& footprint, Vec2 com, const std::vector<Vec2>& robots,
                          const LoadSettings& s = {});

}  // namespace formbench
