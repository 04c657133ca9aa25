// Uses the installed formbench: a Table IV scene, its exact L1-closest balanced formation, a
// CCVT baseline and a short rollout of the scripted controller. Prints one JSON line that
// .ci/run compares with the formbench binary's numbers for the same inputs.
#include <cstdio>

#include "formbench/baselines/formation.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/scene.h"
#include "formbench/milp/formation.h"
#include "formbench/policy/episode.h"

int main() {
  using namespace formbench;
  const Scene scene = generate_scene(Env::kTable4, 5, 3);
  const milp::FormationResult r = milp::closest_balanced_formation(scene_instance(scene));
  const std::vector<Vec2> ccvt =
      baselines::make_formation(baselines::Method::kCcvt, baselines::problem_from_scene(scene));
  const LoadResult loads = evaluate_loads(scene.footprint, scene.com, ccvt);
  std::unique_ptr<policy::Controller> c = policy::make_controller("scripted:load-feedback");
  policy::EpisodeSettings s;
  s.max_steps = 50;
  const policy::EpisodeResult e = policy::run_episode(generate_scene(Env::kE1, 3, 0), *c, s);
  std::printf("{\"objective\": %.17g, \"certified\": %s, \"ccvt_s_load\": %.17g, \"steps\": %d}\n",
              r.objective, r.certified ? "true" : "false", loads.s_load, e.steps);
  return r.status == milp::SolveStatus::kOptimal ? 0 : 1;
}
