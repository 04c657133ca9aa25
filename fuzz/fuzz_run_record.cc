// Per-run records (DIR/runs/NNNNNNNN.json): read_run_record, as `--resume`, `merge` and
// `render run` read them, then the record's way back into a study's tables (CSV rows, the
// cell summaries) as the report of a resumed study uses it.
#include "formbench/bench/report.h"
#include "formbench/bench/study.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = formbench::fuzz::write_input(data, size, "00000000.json");
  formbench::fuzz::expect_clean([&] {
    const formbench::bench::RunRecord r = formbench::bench::read_run_record(path);
    formbench::bench::record_to_json(r).dump();
    formbench::bench::runs_csv({r});
    formbench::bench::timings_csv({r});
  });
  return 0;
}
