// Shared by the libFuzzer targets of fuzz/: every target hands the fuzzer's bytes to the same
// library function the formbench command line calls on a user's file. A clean rejection is
// formbench::InputError (the CLI prints it and exits 2); any other exception escapes the target
// and aborts (std::terminate), and ASan/UBSan abort on memory errors and undefined behaviour, so
// libFuzzer reports each of those as a crash.
#pragma once

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "formbench/lib/error.h"

namespace formbench::fuzz {

// A scratch directory for the target's input files: $FORMBENCH_FUZZ_TMP, else /dev/shm (no disk
// traffic for a million executions), else $TMPDIR or /tmp; one subdirectory per process.
inline const std::string& scratch_dir() {
  // Allocated once and never freed: a static std::string whose initialiser registered the atexit
  // cleanup is destroyed before that cleanup runs (a heap-use-after-free ASan reported).
  static const std::string& dir = *[] {
    std::string base;
    if (const char* e = std::getenv("FORMBENCH_FUZZ_TMP")) base = e;
    if (base.empty() && access("/dev/shm", W_OK) == 0) base = "/dev/shm";
    if (base.empty()) {
      const char* t = std::getenv("TMPDIR");
      base = t && *t ? t : "/tmp";
    }
    auto* d = new std::string(base + "/formbench-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(*d);
    return d;
  }();
  static const bool cleanup_registered = [] {
    return std::atexit([] {
             std::error_code ec;
             std::filesystem::remove_all(scratch_dir(), ec);
           }) == 0;
  }();
  (void)cleanup_registered;
  return dir;
}

// Writes the input to <scratch>/name (replacing the previous one) and returns its path, so the
// target can call the file-reading function of the CLI itself.
inline std::string write_input(const std::uint8_t* data, std::size_t size,
                               const std::string& name) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();
  return path;
}

// Runs f; InputError is the expected clean rejection, everything else propagates.
template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

}  // namespace formbench::fuzz
