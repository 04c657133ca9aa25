// The common interface of formbench's geometric baselines (SPEC §4, paper §IV-C): one problem
// (footprint, mass model, team size, start positions, seed) in, one formation out, whichever
// the method, so the Table IV harness runs them all alike:
//
//   FormationProblem problem = problem_from_scene(generate_scene(Env::kTable4, n, seed));
//   std::vector<Vec2> targets = make_formation(parse_method("dud_em"), problem);
//   LoadResult loads = evaluate_loads(problem.footprint, problem.com, targets);
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "formbench/baselines/ccvt.h"
#include "formbench/baselines/dud_em.h"
#include "formbench/baselines/random_formation.h"
#include "formbench/lib/geometry.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/mass_model.h"
#include "formbench/lib/scene.h"

namespace formbench::baselines {

enum class Method {
  kRandom,  // uniform rejection sampling in the footprint (the paper's Random)
  kDudEm,   // DUD+EM of Bi et al. 2018 (the paper's DuD+EM), mass-unaware
  kCcvt,    // equal-mass capacity-constrained Voronoi (formbench's mass-aware baseline)
};

// "random", "dud_em" or "ccvt" (case-insensitive); throws InputError naming the bad name and
// the valid ones otherwise.
Method parse_method(const std::string& name);
// The CLI name of a method ("random", "dud_em", "ccvt").
std::string method_name(Method method);
// All methods in the order above.
std::vector<Method> all_methods();

// What every baseline sees. Random uses footprint, n and seed; DUD+EM adds the start
// positions (it moves the robots from there and keeps their order); CCVT adds the mass model
// (com and density_regions) instead of the starts.
struct FormationProblem {
  Footprint footprint;
  // The object's centre of mass (SPEC §1 mass model): the area centroid, a density-region
  // CoM or a shifted CoM. Must lie in the footprint.
  Vec2 com;
  // Optional base density for CCVT (empty: uniform). CCVT tilts it to have CoM com.
  std::vector<DensityRegion> density_regions;
  int n = 0;                 // team size N >= 1
  std::vector<Vec2> starts;  // start positions: empty (then drawn from seed) or exactly n
  std::uint64_t seed = 0;    // seeds every random choice of every method
};

// Every method's parameters in one place; the defaults are the ones benchmarked.
struct Settings {
  RandomSettings random;
  DudEmSettings dud_em;
  CcvtSettings ccvt;
  // When starts is empty, DUD+EM's robots start uniform in [-a, a]^2 (the paper's arena).
  double arena_half_size = 1.0;
};

// An instance file's problem: its footprint and CoM, N = its robots, starts = its robots.
FormationProblem problem_from_instance(const Instance& instance, std::uint64_t seed);
// A generated scene's problem (footprint, CoM, N, starts) with the scene's own seed.
FormationProblem problem_from_scene(const Scene& scene);

// The formation (n positions, each inside the footprint) that method produces for problem.
// Deterministic: the same problem and settings give bit-identical results. Each method draws
// from its own Rng::stream(seed, method), so adding a method never changes another's output.
// Throws InputError on an invalid problem (n < 1, wrong number of starts, non-finite values,
// a CoM outside the footprint for CCVT).
std::vector<Vec2> make_formation(Method method, const FormationProblem& problem,
                                 const Settings& settings = {});

// make_formation plus the method's diagnostics as (name, value) pairs, for reports: e.g.
// DUD+EM's dud_steps, em_iterations, unfinished; CCVT's sweeps, stable, projected, and the
// sample CoM's distance to com.
struct FormationReport {
  std::vector<Vec2> positions;
  std::vector<std::pair<std::string, double>> diagnostics;
};
FormationReport run_formation(Method method, const FormationProblem& problem,
                              const Settings& settings = {});

}  // namespace formbench::baselines
