// Summaries given to `formbench compare --baseline/--current` (summary.json): read as the CLI
// reads them and compared, as current and as baseline, with the committed CI summary.
#include "formbench/bench/compare.h"
#include "formbench/lib/instance.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const nlohmann::json summary =
      formbench::read_json_file(FORMBENCH_SOURCE_DIR "/results/ci/summary.json");
  static const formbench::bench::Tolerances tol = formbench::bench::parse_tolerances(
      formbench::read_json_file(FORMBENCH_SOURCE_DIR "/bench/ci/tolerances.json"), "tolerances");
  const std::string path = formbench::fuzz::write_input(data, size, "summary.json");
  formbench::fuzz::expect_clean([&] {
    const nlohmann::json j = formbench::read_json_file(path);
    for (bool as_current : {true, false}) {
      formbench::fuzz::expect_clean([&] {
        const auto c = as_current
                           ? formbench::bench::compare_summaries(summary, "base", j, path, tol)
                           : formbench::bench::compare_summaries(j, path, summary, "cur", tol);
        formbench::bench::format_comparison(c, true);
        formbench::bench::comparison_json(c).dump();
      });
    }
  });
  return 0;
}
