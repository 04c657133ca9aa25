// Trajectory files of `formbench render trajectory --trajectory`: read_trajectories, then drawn
// over the committed E5 scene as that command draws them.
#include "formbench/bench/figures.h"
#include "formbench/lib/instance.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const formbench::Scene scene = [] {
    const formbench::Instance inst =
        formbench::read_instance(FORMBENCH_SOURCE_DIR "/results/scenes/E5.json");
    formbench::Scene s;
    s.footprint = inst.footprint;
    s.com = inst.com;
    s.obstacles = inst.obstacles;
    s.agent_radius = inst.spacing / 2;
    return s;
  }();
  const std::string path = formbench::fuzz::write_input(data, size, "trajectory.json");
  formbench::fuzz::expect_clean([&] {
    const auto paths = formbench::bench::read_trajectories(path);
    formbench::bench::render_trajectory_svg(scene, paths, "fuzz");
  });
  return 0;
}
