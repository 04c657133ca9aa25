// Error types at formbench's edges. Bad user input and I/O failures throw InputError; the CLI
// turns it into one line on stderr and exit code 2. Solver outcomes are status values, never
// exceptions; internal invariants are asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace formbench {

// Bad input: malformed file, invalid geometry, out-of-range option. The message is one line
// and names the file (when there is one) and the problem.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// Throws InputError(message) unless condition holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace formbench
