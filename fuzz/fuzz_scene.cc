// Scene files (an instance with obstacles, env, seed, headings; `formbench scene --out`): read as
// `formbench render trajectory --instance` reads them, then drawn with their obstacles as that
// command draws them, and simulated for a few steps as a World of the replica.
#include "formbench/bench/figures.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/svg.h"
#include "formbench/policy/world.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = formbench::fuzz::write_input(data, size, "scene.json");
  formbench::fuzz::expect_clean([&] {
    const formbench::Instance inst = formbench::read_instance(path);
    formbench::Scene scene;
    scene.footprint = inst.footprint;
    scene.com = inst.com;
    scene.obstacles = inst.obstacles;
    scene.agent_radius = inst.spacing / 2;
    scene.n = static_cast<int>(inst.robots.size());
    scene.starts = inst.robots;
    scene.headings.assign(inst.robots.size(), 0.0);
    formbench::render_scene_svg(scene, inst.robots, "fuzz");
    formbench::bench::render_trajectory_svg(scene, {inst.robots}, "fuzz");
    if (inst.robots.size() <= 50) {
      formbench::policy::World world(scene, {});
      const std::vector<formbench::Vec2> actions(inst.robots.size(), {0.5, 0.3});
      for (int k = 0; k < 3; ++k) world.step(actions);
    }
  });
  return 0;
}
