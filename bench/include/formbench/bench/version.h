// Provenance recorded with every result (summary.json).
#pragma once

#include <string>

namespace formbench::bench {

// formbench's version (the CMake project version, e.g. "0.1.0").
std::string formbench_version();

// The git revision of the source tree at build time: the commit hash, with "-dirty" appended
// when tracked files had uncommitted changes, or "unknown" when the tree was not a git
// checkout. Refreshed on every build (bench/cmake/git_revision.cmake), not only at configure.
std::string git_revision();

}  // namespace formbench::bench
