// Test helpers shared by formbench's GoogleTest suites (the name says so: test_util).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace formbench::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// A fresh, empty temporary directory for one test.
inline std::string temp_dir() {
  char tmpl[] = "/tmp/formbench_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? std::string(d) : std::string("/tmp");
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs the formbench binary with the given arguments (a shell-quoted string), capturing stdout,
// stderr and the exit code.
inline CommandResult run_formbench(const std::string& args) {
  const std::string dir = temp_dir();
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  const std::string cmd =
      std::string("'") + FORMBENCH_BINARY + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::system(("rm -rf '" + dir + "'").c_str());
  return r;
}

}  // namespace formbench::testing

// Checks that statement throws exception type E whose what() contains substring.
#define EXPECT_THROW_MSG(statement, E, substring)                              \
  do {                                                                         \
    try {                                                                      \
      statement;                                                               \
      ADD_FAILURE() << "expected " #E " containing \"" << (substring) << "\""; \
    } catch (const E& e) {                                                     \
      EXPECT_NE(std::string(e.what()).find(substring), std::string::npos)      \
          << "message was: " << e.what();                                      \
    }                                                                          \
  } while (0)
