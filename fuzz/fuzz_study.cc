// study.json (a study directory's settings, methods and scorer): read_study_dir, as `--resume`,
// `merge` and `render run` open a study directory (here without finished runs).
#include <filesystem>

#include "formbench/bench/study.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const std::string d = formbench::fuzz::scratch_dir() + "/study";
    std::filesystem::create_directories(d);
    return d;
  }();
  formbench::fuzz::write_input(data, size, "study/study.json");
  formbench::fuzz::expect_clean([&] { formbench::bench::read_study_dir(dir); });
  return 0;
}
