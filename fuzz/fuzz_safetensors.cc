// Safetensors weights files (SPEC §5): load_policy, as `formbench eval|act|table3 --policy`
// load one (read_safetensors: header length, JSON header, dtypes, shapes, offsets; then
// policy_from_safetensors: tensors against the metadata).
#include "formbench/policy/policy_file.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = formbench::fuzz::write_input(data, size, "weights.safetensors");
  formbench::fuzz::expect_clean([&] { formbench::policy::load_policy(path); });
  return 0;
}
