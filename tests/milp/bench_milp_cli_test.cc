// `formbench bench-milp` and the MILP output paths through the real binary: bad options exit 2
// with one line before any work (issue 11), the three solvers side by side with a CSV of every
// solve (issue 13), and the export streamed in memory below the size of the file it writes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "formbench/lib/instance.h"
#include "formbench/lib/limits.h"
#include "formbench/milp/instances.h"
#include "tests/test_util.h"

namespace formbench {
namespace {

using testing::read_text;
using testing::run_formbench;
using testing::temp_dir;
using testing::write_text;

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

void expect_refused(const std::string& args, const std::string& needle) {
  SCOPED_TRACE(args);
  const auto r = run_formbench(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(lines(r.err), 1) << r.err;  // one line, and no progress dots: refused before work
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

TEST(BenchMilpCli, BadOptionsExitTwoBeforeAnyWork) {
  // A workload that would take minutes if it started.
  const std::string big = "bench-milp --n 20 --instances 1000 --shapes rect --solvers formbench ";
  expect_refused(big + "--time-limit -1", "time-limit");
  expect_refused(big + "--time-limit nan", "time-limit");
  expect_refused(big + "--reference-time-limit nan", "reference-time-limit");
  expect_refused("bench-milp --shapes ''", "--shapes is empty");
  expect_refused("bench-milp --shapes rect,hexagon", "hexagon");
  expect_refused("bench-milp --n 201", "--n");
  expect_refused("bench-milp --solvers cbc,formbench", "--solvers");
  expect_refused("bench-milp --solvers formbench,gurobi", "gurobi");
  expect_refused("bench-polish --spacing-scale nan", "spacing-scale");
  expect_refused("bench-polish --shapes ''", "--shapes is empty");
  const std::string dir = temp_dir();
  expect_refused(big + "--csv /nonexistent/dir/x.csv", "cannot write file");
  expect_refused(big + "--csv '" + dir + "'", "exists and is");
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(big + "--csv '" + fifo + "'", "a FIFO");
  struct stat st;
  ASSERT_EQ(stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));  // left as it was
  if (geteuid() != 0) {
    const std::string ro = dir + "/ro";
    ASSERT_EQ(mkdir(ro.c_str(), 0500), 0);
    expect_refused(big + "--csv '" + ro + "/x.csv'", "cannot write file");
  }
}

TEST(OptimalCli, ExportRefusesNonRegularTargets) {
  const std::string dir = temp_dir();
  write_text(dir + "/ok.json",
             R"({"footprint": {"rectangles": [[0,0,1,1]]}, "robots": [[0.5,0.5]]})");
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const char* opt : {"--export-lp", "--export-mps"}) {
    const auto r =
        run_formbench("optimal --instance '" + dir + "/ok.json' " + opt + " '" + fifo + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("a FIFO"), std::string::npos) << r.err;
    struct stat st;
    ASSERT_EQ(stat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
  }
}

// The big-M file of N = 600 is about 90 MB; the exporter built it in memory (the model rows, then
// the whole text), so the process peaked well above the file's size. Streamed, the peak stays
// far below it. Peak RSS of the child as /usr/bin/time reports it (kB).
TEST(OptimalCli, ExportStreamsBelowTheFileSize) {
  // At the robot limit (kMaxRobots) the model file is several times the process's own footprint;
  // a streamed export adds little to the peak memory of the same solve without export, while
  // building the text in memory adds at least the file's size.
  if (std::system("test -x /usr/bin/time") != 0) GTEST_SKIP() << "/usr/bin/time not installed";
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer the peak RSS measures ASan's allocator, not formbench's: freed blocks
  // wait in a 256 MB quarantine and every block carries redzones and shadow memory (measured in
  // build-asan: +30 MB over a 6.7 MB file, +3.2 MB with quarantine_size_mb=0, against 1.7 MB
  // allowed). The normal build checks the streaming; the sanitizer build runs the export in the
  // other OptimalCli tests.
  GTEST_SKIP() << "peak RSS is not formbench's under AddressSanitizer";
#endif
  const std::string dir = temp_dir();
  std::ostringstream robots;
  for (int i = 0; i < kMaxRobots; ++i)
    robots << (i ? "," : "") << "[" << (i % 20) * 0.3 + 0.05 << "," << (i / 20) * 0.3 + 0.05 << "]";
  write_text(dir + "/big.json",
             R"({"footprint": {"rectangles": [[0,0,6,3]]}, "robots": [)" + robots.str() + "]}");
  const auto peak_mb = [&](const std::string& extra) {
    const std::string cmd = "/usr/bin/time -f %M -o '" + dir +
                            "/rss' '" FORMBENCH_BINARY "' optimal --instance '" + dir +
                            "/big.json' --node-limit 1 --no-certify " + extra + " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return std::atof(read_text(dir + "/rss").c_str()) / 1024;
  };
  const double base_mb = peak_mb("");
  for (const char* opt : {"--export-lp", "--export-mps"}) {
    SCOPED_TRACE(opt);
    const std::string file = dir + "/m.out";
    const double export_mb = peak_mb(std::string(opt) + " '" + file + "'");
    struct stat st;
    ASSERT_EQ(stat(file.c_str(), &st), 0);
    const double file_mb = static_cast<double>(st.st_size) / (1024 * 1024);
    EXPECT_GT(file_mb, 4.0);
    EXPECT_LT(export_mb - base_mb, 0.25 * file_mb)
        << "peak " << export_mb << " MB (" << base_mb << " MB without export), file " << file_mb
        << " MB";
    std::remove(file.c_str());
  }
}

// The three solvers side by side on rect, an E-scene class and the cycled scenes: a table row
// per class and N, every solve in the CSV, no disagreement (the solvers are independent).
TEST(BenchMilpCli, ThreeSolversSideBySideWithCsv) {
  const std::string dir = temp_dir();
  const auto r = run_formbench(
      "bench-milp --n 3 --instances 2 --shapes rect,E2,scene --solvers formbench,cbc,highs "
      "--time-limit 20 --format json --csv '" +
      dir + "/all.csv'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["disagreements"], 0);
  for (const auto& row : j["rows"]) {
    SCOPED_TRACE(row.dump());
    EXPECT_EQ(row["formbench"]["proven"], 2);
    EXPECT_EQ(row["formbench"]["certified"], 2);
    for (const char* s : {"cbc", "highs"}) {
      EXPECT_EQ(row[s]["proven"], 2);
      EXPECT_EQ(row[s]["both_proven"], 2);
      EXPECT_LE(row[s]["max_disagreement"].get<double>(), 1e-6);
      EXPECT_GT(row[s]["median_ratio_to_formbench"].get<double>(), 0);
    }
  }
  const std::string csv = read_text(dir + "/all.csv");
  EXPECT_EQ(lines(csv), 1 + 3 * 2 * 3);
  EXPECT_EQ(csv.rfind("class,n,seed,env,solver,status,objective,time_s,nodes,certified,bound\n", 0),
            0u);
  EXPECT_NE(csv.find("E2,3,1,E2,highs,optimal,"), std::string::npos) << csv;
  {
    // formbench's rows end with its bound: at most the objective, and equal within the gap.
    const size_t at = csv.find("E2,3,1,E2,formbench,optimal,");
    ASSERT_NE(at, std::string::npos) << csv;
    std::vector<std::string> f;
    std::stringstream line(csv.substr(at, csv.find('\n', at) - at));
    for (std::string x; std::getline(line, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 11u) << line.str();
    EXPECT_LE(std::stod(f[10]), std::stod(f[6]) + 1e-9);
    EXPECT_GE(std::stod(f[10]), std::stod(f[6]) - 1e-7);
  }
  EXPECT_NE(csv.find("scene,3,2,E2,cbc,optimal,"), std::string::npos) << csv;  // seed 2 -> E2
  // formbench's settings pass through (a part switched off for the whole run); out of range is
  // a one-line error, exit 2.
  const auto off = run_formbench(
      "bench-milp --n 6 --instances 2 --shapes E1 --solvers formbench --symmetry 0 "
      "--cluster-cut-nodes 0 --format json");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_EQ(nlohmann::json::parse(off.out)["rows"][0]["formbench"]["certified"], 2);
  const auto bad = run_formbench("bench-milp --n 3 --instances 1 --symmetry 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--symmetry"), std::string::npos) << bad.err;
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  // The text table: a header, a separator and one row per class and N.
  const auto t = run_formbench("bench-milp --n 3 --instances 1 --shapes star --solvers formbench");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(lines(t.out), 3) << t.out;
  EXPECT_NE(t.out.find("| star | 3 | 1 | 1/1 |"), std::string::npos) << t.out;
}

TEST(BenchMilpCli, WrittenInstancesRerunWithOptimal) {
  // --instances-dir writes each row's instance; `formbench optimal` on the file finds the
  // objective the benchmark's CSV reports (the same instance, read back from JSON).
  const std::string dir = temp_dir();
  const auto r = run_formbench(
      "bench-milp --n 4 --instances 2 --seed 3 --shapes rect,E1 "
      "--solvers formbench --time-limit 20 --instances-dir '" +
      dir + "' --csv '" + dir + "/all.csv'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::stringstream csv(read_text(dir + "/all.csv"));
  std::string line;
  std::getline(csv, line);  // header
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 11u) << line;
    ASSERT_EQ(f[5], "optimal") << line;
    const std::string file = dir + "/" + f[0] + "_N" + f[1] + "_seed" + f[2] + ".json";
    const auto o = run_formbench("optimal --instance '" + file + "' --format json");
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const nlohmann::json j = nlohmann::json::parse(o.out);
    EXPECT_EQ(j["status"], "optimal") << file;
    EXPECT_NEAR(j["objective"].get<double>(), std::stod(f[6]), 1e-9) << file;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  expect_refused("bench-milp --n 3 --instances 1 --instances-dir /nonexistent/dir",
                 "cannot write file");
}

}  // namespace
}  // namespace formbench
