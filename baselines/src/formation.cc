#include "formbench/baselines/formation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "formbench/lib/error.h"

namespace formbench::baselines {

namespace {

// Stream ids of Rng::stream(seed, id): one per random choice, fixed for all time.
constexpr std::uint64_t kRandomStream = 1;
constexpr std::uint64_t kDudEmStream = 2;
constexpr std::uint64_t kCcvtStream = 3;
constexpr std::uint64_t kStartsStream = 4;

void validate(const FormationProblem& p, const Settings& s) {
  require(p.n >= 1, "formation: N must be at least 1");
  require(p.footprint.area() > 0, "formation: the footprint is empty");
  require(p.starts.empty() || static_cast<int>(p.starts.size()) == p.n,
          "formation: " + std::to_string(p.starts.size()) +
              " start positions for N = " + std::to_string(p.n));
  for (const Vec2& q : p.starts) require(is_finite(q), "formation: a start position is not finite");
  require(is_finite(p.com), "formation: the CoM is not finite");
  require(std::isfinite(s.arena_half_size) && s.arena_half_size > 0,
          "formation: arena_half_size must be positive");
}

std::vector<Vec2> starts_of(const FormationProblem& p, const Settings& s) {
  if (!p.starts.empty()) return p.starts;
  Rng rng = Rng::stream(p.seed, kStartsStream);
  const double a = s.arena_half_size;
  std::vector<Vec2> out(p.n);
  for (Vec2& q : out) {
    q.x = rng.uniform(-a, a);
    q.y = rng.uniform(-a, a);
  }
  return out;
}

}  // namespace

Method parse_method(const std::string& name) {
  std::string s = name;
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "random") return Method::kRandom;
  if (s == "dud_em") return Method::kDudEm;
  if (s == "ccvt") return Method::kCcvt;
  throw InputError("unknown method '" + name + "' (expected random, dud_em or ccvt)");
}

std::string method_name(Method method) {
  switch (method) {
    case Method::kRandom:
      return "random";
    case Method::kDudEm:
      return "dud_em";
    case Method::kCcvt:
      return "ccvt";
  }
  return "?";
}

std::vector<Method> all_methods() { return {Method::kRandom, Method::kDudEm, Method::kCcvt}; }

FormationProblem problem_from_instance(const Instance& instance, std::uint64_t seed) {
  FormationProblem p;
  p.footprint = instance.footprint;
  p.com = instance.com;
  p.n = static_cast<int>(instance.robots.size());
  p.starts = instance.robots;
  p.seed = seed;
  return p;
}

FormationProblem problem_from_scene(const Scene& scene) {
  FormationProblem p;
  p.footprint = scene.footprint;
  p.com = scene.com;
  p.n = scene.n;
  p.starts = scene.starts;
  p.seed = scene.seed;
  return p;
}

FormationReport run_formation(Method method, const FormationProblem& p, const Settings& s) {
  validate(p, s);
  FormationReport rep;
  switch (method) {
    case Method::kRandom: {
      Rng rng = Rng::stream(p.seed, kRandomStream);
      rep.positions = random_formation(p.footprint, p.n, rng, s.random);
      break;
    }
    case Method::kDudEm: {
      Rng rng = Rng::stream(p.seed, kDudEmStream);
      const DudEmResult r = dud_em(p.footprint, starts_of(p, s), s.dud_em, rng);
      rep.positions = r.positions;
      rep.diagnostics = {{"dud_steps", r.dud_steps},
                         {"dud_stalled", r.dud_stalled ? 1.0 : 0.0},
                         {"unfinished", r.unfinished},
                         {"em_iterations", r.em_iterations},
                         {"em_converged", r.em_converged ? 1.0 : 0.0},
                         {"em_projected", r.em_projected},
                         {"lloyd_energy", r.em_energy.back()},
                         {"pixel", r.pixel},
                         {"footprint_pixels", r.footprint_pixels},
                         {"repulsion_range", r.repulsion_range}};
      break;
    }
    case Method::kCcvt: {
      Rng rng = Rng::stream(p.seed, kCcvtStream);
      const CcvtResult r = equal_mass_cvt(p.footprint, p.com, p.density_regions, p.n, s.ccvt, rng);
      rep.positions = r.positions;
      rep.diagnostics = {{"sweeps", r.sweeps},
                         {"stable", r.stable ? 1.0 : 0.0},
                         {"swaps", static_cast<double>(r.swaps)},
                         {"projected", r.projected},
                         {"samples", static_cast<double>(r.samples.size())},
                         {"sample_com_error", distance(r.sample_com, p.com)},
                         {"density_com_error", distance(r.density_com, p.com)}};
      break;
    }
  }
  return rep;
}

std::vector<Vec2> make_formation(Method method, const FormationProblem& p, const Settings& s) {
  return run_formation(method, p, s).positions;
}

}  // namespace formbench::baselines
