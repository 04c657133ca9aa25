// DUD+EM (Bi et al. 2018, as the paper describes it in §IV-C): robots are driven into the
// rasterised footprint by the gradient of its Euclidean distance transform while repelling
// each other (Dynamic Uniform Distribution), then refined by discrete Lloyd iterations with
// uniform density (the EM stage). The method is mass-unaware by design: it knows the
// footprint, never the CoM.
#pragma once

#include <vector>

#include "formbench/lib/geometry.h"
#include "formbench/lib/random.h"

namespace formbench::baselines {

// Every parameter of DUD+EM. Lengths are in world units (metres), speeds in metres per second
// of the DUD phase's simulated time. The defaults were chosen on Table IV objects (P_s 0.4
// and 0.8, robots starting anywhere in the arena [-1, 1]^2) and E1/E5 stars; why each value
// is what it is sits next to it.
struct DudEmSettings {
  // --- Raster (the "distance transform image") ---
  // Inside pixels per robot: the pixel side is sqrt(A / max(pixels_per_robot*N,
  // min_footprint_pixels)). SPEC §4 asks for at least a few hundred; 400 puts the Lloyd
  // centroids within ~1/20 of a cell diameter of the continuous ones.
  int pixels_per_robot = 400;
  // Floor on the footprint's pixel count, so that small teams still see a smooth shape
  // (4000 pixels: a 0.4-size object at ~5 mm pixels, finer than a robot's radius).
  int min_footprint_pixels = 4000;
  // The grid covers the footprint and every start position plus this margin (m), so the
  // attraction field is defined wherever a robot can be.
  double grid_margin = 0.05;

  // --- DUD phase ---
  // Attraction speed (m/s) along the negative distance-transform gradient, for robots
  // outside the shape. The gradient of a distance transform has unit length, so this is the
  // approach speed before saturation.
  double attraction_gain = 0.5;
  // k_r (m/s) of the repulsion k_r * sum_j (r_rep - d_ij)/d_ij * unit(p_i - p_j), d_ij < r_rep,
  // r_rep = 2*sqrt(A/(pi*N)) (the diameter of a disc of the per-robot area). Below the
  // attraction gain, so that a robot just outside is never held off by the robots inside.
  double repulsion_gain = 0.1;
  // Saturation of the commanded speed (m/s); the VMAS robots' u_range is 1, and half of it
  // keeps a step (max_speed*dt) at a few pixels, so robots cannot jump across thin parts.
  double max_speed = 0.5;
  // Time step of the DUD integration (s): VMAS's dt is 0.1; half of it resolves the
  // repulsion's equilibrium more smoothly.
  double dt = 0.05;
  // Low-pass filter on the velocity: v <- (1 - filter) * v + filter * v_cmd, per step. 0.3
  // damps the oscillation of robots pushed against each other within a few steps.
  double filter = 0.3;
  // A robot inside the shape never steps out of it (the object's edge acts as a wall; it
  // slides along it axis-wise). Without it, repulsion pushes boundary robots out and the
  // attraction pulls them back, so they hover across the edge; measured on 12 Table IV runs,
  // 1 then never met the stall criterion within max_dud_steps.
  bool inside_wall = true;
  // Stall: all robots inside and every robot moved less than stall_tolerance pixels per step
  // for stall_steps consecutive steps.
  double stall_tolerance = 0.02;
  int stall_steps = 20;
  // Step budget (simulated 150 s at the defaults; robots from the far corner of the arena
  // arrive after ~6 s). Robots still outside then are moved to the nearest inside pixel and
  // counted in DudEmResult::unfinished.
  int max_dud_steps = 3000;

  // --- EM phase (discrete Lloyd iterations, uniform density over inside pixels) ---
  int max_em_iterations = 300;
  // Stop when no robot moved more than em_tolerance pixels in an iteration.
  double em_tolerance = 0.01;

  // --- Diagnostics ---
  // Keep the robots' positions before every EM iteration and the EM's pixel centres (for
  // tests and figures).
  bool record_em_history = false;
};

// The defaults above, spelled out for callers that prefer a function.
DudEmSettings default_dud_em_settings();

// What dud_em computed: the formation, the DUD end state and the EM (Lloyd) history.
struct DudEmResult {
  std::vector<Vec2> positions;      // final formation, robot order of the starts
  std::vector<Vec2> dud_positions;  // positions at the end of the DUD phase (all inside)
  int dud_steps = 0;                // DUD integration steps taken
  bool dud_stalled = false;         // all inside and stalled within max_dud_steps
  int unfinished = 0;               // robots moved in at the end because DUD did not bring them in
  int em_iterations = 0;            // Lloyd iterations taken
  bool em_converged = false;        // stopped by em_tolerance rather than by max_em_iterations
  int em_projected = 0;             // centroids that fell outside and were projected, summed
  // Lloyd energy sum_x pixel^2 * min_i |x - p_i|^2 over inside pixel centres x, before each
  // iteration and for the final positions (em_iterations + 1 entries).
  std::vector<double> em_energy;
  std::vector<std::vector<Vec2>> em_history;  // matching positions, when recorded
  std::vector<Vec2> em_density_points;        // the inside pixel centres, when recorded
  double pixel = 0;                           // pixel side used
  double repulsion_range = 0;                 // r_rep used
  int footprint_pixels = 0;                   // inside pixels (the EM density's support)
};

// Runs DUD+EM for robots starting at starts (N = starts.size() >= 1). Every result position
// satisfies footprint.contains. rng only breaks exact ties between coincident robots, so the
// result is a deterministic function of the inputs and the rng's seed. Throws InputError on
// non-finite starts or invalid settings.
DudEmResult dud_em(const Footprint& footprint, const std::vector<Vec2>& starts,
                   const DudEmSettings& settings, Rng& rng);

}  // namespace formbench::baselines
