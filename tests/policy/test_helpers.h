// Helpers shared by the policy tests (names say so): running the formbench binary, reading
// fixtures, checking error messages.
#pragma once

#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace formbench::policy::test_helpers {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string read_text_file_for_test(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command, capturing stdout and stderr (stderr through a temporary file).
inline CommandResult run_command_for_test(const std::string& cmd) {
  static int counter = 0;
  // ctest runs each test as its own process, several at once: the pid keeps their files apart.
  const std::string err_path = ::testing::TempDir() + "policy_cmd_err_" +
                               std::to_string(::getpid()) + "_" + std::to_string(++counter);
  CommandResult r;
  FILE* p = popen((cmd + " 2>" + err_path).c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t got;
  while ((got = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), got);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text_file_for_test(err_path);
  std::remove(err_path.c_str());
  return r;
}

inline std::string fixture_path_for_test(const std::string& name) {
  return std::string(FORMBENCH_SOURCE_DIR) + "/tests/policy/fixtures/" + name;
}

// EXPECT that statement throws an exception of type E whose message contains substring.
#define EXPECT_THROW_MSG(statement, E, substring)                            \
  do {                                                                       \
    try {                                                                    \
      statement;                                                             \
      ADD_FAILURE() << "expected " #E " containing '" << (substring) << "'"; \
    } catch (const E& e_) {                                                  \
      EXPECT_NE(std::string(e_.what()).find(substring), std::string::npos)   \
          << "message: " << e_.what();                                       \
    }                                                                        \
  } while (0)

}  // namespace formbench::policy::test_helpers
