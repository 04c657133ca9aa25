// Instance files (SPEC §3): read_instance, as `formbench load|optimal|formation --instance`
// calls it, then the load model on the parsed instance (what `load` prints).
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = formbench::fuzz::write_input(data, size, "instance.json");
  formbench::fuzz::expect_clean([&] {
    const formbench::Instance inst = formbench::read_instance(path);
    formbench::evaluate_loads(inst.footprint, inst.com, inst.robots);
  });
  return 0;
}
