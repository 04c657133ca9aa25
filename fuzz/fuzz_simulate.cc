// Case files of `formbench simulate --case` (tests/policy/fixtures/vmas-reference/cases):
// parse_vmas_case on the file's text, as the command calls it, then the seeded rollout it prints
// (simulate_vmas_case with the case's physics, --vmas-cull for inputs of odd size) serialised to
// JSON.
#include "formbench/policy/vmas_case.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  formbench::fuzz::expect_clean([&] {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const formbench::policy::VmasCase c =
        formbench::policy::parse_vmas_case(text, "fuzz-case.json");
    formbench::policy::PhysicsSettings physics = c.physics;
    physics.broad_phase_skip = size % 2 == 1;  // --vmas-cull on odd-sized inputs
    formbench::policy::simulate_vmas_case(c, physics).dump();
  });
  return 0;
}
