// Output and input files at formbench's edges (lib/io.h): atomic streaming writes that never
// replace a non-regular file, bounded reads that refuse devices and FIFOs. Unit tests of the
// functions and CLI tests that every output option goes through them.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/io.h"
#include "formbench/lib/limits.h"
#include "formbench/lib/scratch_dir.h"
#include "tests/test_util.h"

namespace formbench {
namespace {

using testing::read_text;
using testing::run_formbench;
using testing::temp_dir;
using testing::write_text;

bool is_fifo(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}
bool is_symlink(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}
int entries(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(WriteFileAtomic, StreamsIntoPlaceAndReplacesARegularFile) {
  const std::string dir = temp_dir(), p = dir + "/a.txt";
  write_text(p, "old");
  write_file_atomic(p, [](std::ostream& os) {
    for (int i = 0; i < 100000; ++i) os << i << '\n';  // several buffers' worth
  });
  const std::string text = read_text(p);
  EXPECT_EQ(text.substr(0, 4), "0\n1\n");
  EXPECT_EQ(text.substr(text.size() - 6), "99999\n");
  write_file_atomic(p, std::string("new"));
  EXPECT_EQ(read_text(p), "new");
}

TEST(WriteFileAtomic, AnExceptionInTheWriterLeavesTheOldFileAndNoTemporary) {
  const std::string dir = temp_dir(), p = dir + "/a.txt";
  write_text(p, "old");
  EXPECT_THROW(write_file_atomic(p,
                                 [](std::ostream& os) {
                                   os << "partial";
                                   throw std::runtime_error("boom");
                                 }),
               std::runtime_error);
  EXPECT_EQ(read_text(p), "old");
  EXPECT_EQ(entries(dir), 1);
}

TEST(WriteFileAtomic, RefusesToReplaceAFifoASymlinkADirectoryOrADevice) {
  const std::string dir = temp_dir();
  const std::string fifo = dir + "/fifo", link = dir + "/link", target = dir + "/target";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  write_text(target, "keep");
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  EXPECT_THROW_MSG(write_file_atomic(fifo, std::string("x")), InputError, "is a FIFO");
  EXPECT_THROW_MSG(write_file_atomic(link, std::string("x")), InputError, "symbolic link");
  EXPECT_THROW_MSG(write_file_atomic(dir, std::string("x")), InputError, "is a directory");
  EXPECT_THROW_MSG(write_file_atomic("/dev/null", std::string("x")), InputError, "is a device");
  EXPECT_THROW_MSG(check_output_path("/dev/null"), InputError, "is a device");
  EXPECT_THROW_MSG(check_output_path(dir + "/missing/x.json"), InputError, "cannot write");
  EXPECT_NO_THROW(check_output_path(dir + "/new.json"));
  EXPECT_TRUE(is_fifo(fifo));
  EXPECT_TRUE(is_symlink(link));
  EXPECT_EQ(read_text(target), "keep");
}

// A scratch directory is private to its owner (two at once never share one) and goes with
// everything written into it, a subdirectory included.
TEST(ScratchDir, IsUniqueAndRemovedWithItsContent) {
  std::string first, second;
  {
    const ScratchDir a("formbench_test_"), b("formbench_test_");
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(std::filesystem::is_directory(a.path()));
    std::ofstream(a.file("model.lp")) << "x";
    std::filesystem::create_directory(a.file("sub"));
    std::ofstream(a.file("sub/log.txt")) << "y";
    first = a.path();
    second = b.path();
  }
  EXPECT_FALSE(std::filesystem::exists(first));
  EXPECT_FALSE(std::filesystem::exists(second));
}

TEST(ReadInputFile, RefusesDevicesFifosAndFilesAboveTheCap) {
  const std::string dir = temp_dir(), fifo = dir + "/fifo", big = dir + "/big";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_THROW_MSG(read_input_file("/dev/zero"), InputError, "/dev/zero: not a regular file");
  EXPECT_THROW_MSG(read_input_file(fifo), InputError, "not a regular file");
  EXPECT_THROW_MSG(read_input_file(dir), InputError, "is a directory");
  EXPECT_THROW_MSG(read_input_file(dir + "/none"), InputError, "cannot open");
  write_text(big, std::string(1000, 'x'));
  EXPECT_THROW_MSG(read_input_file(big, 999), InputError, "file too large");
  EXPECT_EQ(read_input_file(big, 1000).size(), 1000u);
}

// Every output option of every subcommand refuses a FIFO or symlink target with exit 2 and
// leaves it as it was (it used to rename a regular file over it; as root, over /dev/null).
TEST(OutputOptions, NeverReplaceAFifoOrASymlink) {
  const std::string dir = temp_dir();
  const std::string fifo = dir + "/fifo", link = dir + "/link", target = dir + "/target";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  write_text(target, "keep");
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  const std::string scene = dir + "/scene.json";
  ASSERT_EQ(run_formbench("scene --env E1 --n 3 --seed 1 --out '" + scene + "'").exit_code, 0);
  const std::string commands[] = {
      "scene --env E1 --n 3 --seed 1 --out OUT",
      "scene --env E1 --n 3 --seed 1 --svg OUT",
      "formation --method ccvt --instance '" + scene + "' --svg OUT",
      "render scene --env E1 --n 3 --seed 1 --out OUT",
      // checked before the tuning starts (it used to fail only after every evaluation)
      "tune --envs E1 --n 3 --runs 1 --max-evals 1 --out OUT",
  };
  for (const std::string& c : commands) {
    for (const std::string& out : {fifo, link}) {
      std::string cmd = c;
      cmd.replace(cmd.find("OUT"), 3, "'" + out + "'");
      const auto r = run_formbench(cmd);
      EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
      EXPECT_NE(r.err.find("refusing to replace it"), std::string::npos) << cmd << "\n" << r.err;
    }
  }
  EXPECT_TRUE(is_fifo(fifo));
  EXPECT_TRUE(is_symlink(link));
  EXPECT_EQ(read_text(target), "keep");
}

TEST(InputFiles, DevZeroAndFifosAreRefusedWithOneLine) {
  const std::string dir = temp_dir(), fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const std::string& in : {std::string("/dev/zero"), fifo}) {
    const auto r = run_formbench("load --instance '" + in + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(in + ": not a regular file"), std::string::npos) << r.err;
  }
}

// Instances that used to be accepted silently: a CoM no mass on the footprint can have (outside
// its convex hull), an "n" that disagrees with the robots, duplicate keys (the last one won),
// more robots than the documented limit.
TEST(InstanceFiles, RefuseImpossibleCoMsMismatchedNDuplicateKeysAndTooManyRobots) {
  const std::string dir = temp_dir();
  std::string many = "[";
  for (int i = 0; i <= kMaxRobots; ++i) many += std::string(i ? "," : "") + "[0.5,0.5]";
  many += "]";
  const struct {
    const char* name;
    std::string content, message;
  } cases[] = {
      {"com_outside",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]], "com": [3, 0.5]})",
       "com (3, 0.5) lies outside the footprint's convex hull"},
      {"n_disagrees",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]], "n": 4})",
       "\"n\" is 4 but there are 1 robots"},
      {"n_not_integer",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]], "n": 1.5})",
       "\"n\" must be an integer"},
      {"duplicate_top",
       R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]], "robots": [[0.2,0.2]]})",
       "duplicate key \"robots\""},
      {"duplicate_nested",
       R"({"footprint": {"rectangles": [[0,0,1,1]], "rectangles": [[0,0,2,2]]}, "robots": [[0.5,0.5]]})",
       "duplicate key \"rectangles\""},
      {"too_many", R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": )" + many + "}",
       "more than " + std::to_string(kMaxRobots) + " robots"},
  };
  for (const auto& c : cases) {
    const std::string path = dir + "/" + c.name + ".json";
    write_text(path, c.content);
    const auto r = run_formbench("load --instance '" + path + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path + ": "), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
  }
  // The same keys in different objects are no duplicates; a CoM in the hole of a ring (inside
  // the hull) is a CoM the mass can have, and "n" that agrees is fine.
  const std::string ok = dir + "/ok.json";
  write_text(
      ok,
      R"({"footprint": {"polygon": {"outer": [[0,0],[3,0],[3,3],[0,3]], "holes": [[[1,1],[2,1],[2,2],[1,2]]]}}, "robots": [[0.5,0.5],[2.5,2.5]], "com": [1.5, 1.5], "n": 2})");
  const auto r = run_formbench("load --instance '" + ok + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(ParseJsonText, RefusesDuplicateKeysAtAnyDepthAndKeepsDistinctObjectsApart) {
  EXPECT_THROW_MSG(parse_json_text(R"({"a": 1, "a": 2})", "f.json"), InputError,
                   "f.json: duplicate key \"a\"");
  EXPECT_THROW_MSG(parse_json_text(R"([{"b": {"c": 1, "c": 1}}])", "f.json"), InputError,
                   "duplicate key \"c\"");
  const nlohmann::json j = parse_json_text(R"([{"a": 1}, {"a": 2, "b": {"a": 3}}])", "f.json");
  EXPECT_EQ(j[1]["b"]["a"], 3);
  EXPECT_THROW_MSG(parse_json_text("{", "f.json"), InputError, "f.json: malformed JSON");
}

}  // namespace
}  // namespace formbench
