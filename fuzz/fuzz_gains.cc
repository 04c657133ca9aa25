// Gains files of `formbench eval --gains` and `tune --start` (scripted:load-feedback): read and
// parsed as the CLI does, then one 5-step episode of the controller with those gains.
#include "formbench/lib/instance.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/scripted.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const formbench::Scene scene = formbench::generate_scene(formbench::Env::kE3, 3, 5);
  const std::string path = formbench::fuzz::write_input(data, size, "gains.json");
  formbench::fuzz::expect_clean([&] {
    formbench::policy::LoadFeedbackController c(
        formbench::policy::gains_from_json(formbench::read_json_file(path), path));
    formbench::policy::EpisodeSettings s;
    s.max_steps = 5;
    formbench::policy::run_episode(scene, c, s);
  });
  return 0;
}
