// Tolerance files of `formbench compare --tolerances` (bench/ci/tolerances.json): read and
// parsed as the CLI does, then applied to the committed CI summary compared with itself.
#include "formbench/bench/compare.h"
#include "formbench/lib/instance.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const nlohmann::json summary =
      formbench::read_json_file(FORMBENCH_SOURCE_DIR "/results/ci/summary.json");
  const std::string path = formbench::fuzz::write_input(data, size, "tolerances.json");
  formbench::fuzz::expect_clean([&] {
    const formbench::bench::Tolerances tol =
        formbench::bench::parse_tolerances(formbench::read_json_file(path), path);
    const auto c =
        formbench::bench::compare_summaries(summary, "baseline", summary, "current", tol);
    formbench::bench::format_comparison(c, true);
    formbench::bench::comparison_json(c).dump();
  });
  return 0;
}
