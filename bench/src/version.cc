#include "formbench/bench/version.h"

namespace formbench::bench {

extern const char* const kGitRevision;  // generated: build/bench/git_revision.cc

std::string formbench_version() { return FORMBENCH_VERSION; }

std::string git_revision() { return kGitRevision; }

}  // namespace formbench::bench
