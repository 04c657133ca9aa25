// bench_baselines: timing of the geometric baselines (issue targets: N = 20 on a 0.8-size
// object, Random < 1 ms, DUD+EM < 100 ms, equal-mass CVT < 200 ms) and their Table IV load
// metrics (S_load, success rate) over seeded Table IV objects, next to the paper's rows.
// The L1 cost column needs the MILP scorer and is not computed here.
//
//   bench_baselines [--runs 100] [--n 3,5,10] [--timing-runs 20] [--csv FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "formbench/baselines/formation.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/scene.h"

using namespace formbench;
using namespace formbench::baselines;

namespace {

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / (v.size() - 1)) : 0.0;
  return s;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The paper's Table IV rows (Random, DuD+EM) for N = 3, 5, 10, 15, 20.
struct PaperRow {
  double sr, s_mean, s_sd, l1_mean, l1_sd;
};
const std::map<std::string, std::map<int, PaperRow>> kPaper = {
    {"random",
     {{3, {5, 0.32, 0.55, 0.56, 0.29}},
      {5, {9, 0.39, 0.54, 0.90, 0.45}},
      {10, {33, 0.63, 0.62, 1.49, 0.81}},
      {15, {49, 0.72, 0.59, 3.89, 1.73}},
      {20, {77, 0.93, 0.58, 4.53, 2.37}}}},
    {"dud_em",
     {{3, {14, 1.03, 0.54, 0.25, 0.25}},
      {5, {49, 1.19, 0.56, 0.40, 0.23}},
      {10, {79, 1.27, 0.51, 0.75, 0.41}},
      {15, {91, 1.23, 0.47, 2.48, 1.11}},
      {20, {96, 1.30, 0.46, 3.23, 1.66}}}},
};

// True when every pair of robots is at least s apart in x or in y (the MILP's L-infinity
// spacing, SPEC §3): such a formation needs no move for spacing.
bool spacing_feasible(const std::vector<Vec2>& p, double s) {
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j)
      if (std::abs(p[i].x - p[j].x) < s && std::abs(p[i].y - p[j].y) < s) return false;
  return true;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) out.push_back(std::stoi(tok));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Timing and Table IV load metrics of the geometric baselines"};
  int runs = 100, timing_runs = 20;
  std::string n_list = "3,5,10", csv_path;
  app.add_option("--runs", runs, "Seeded Table IV objects per method and N")->capture_default_str();
  app.add_option("--n", n_list, "Team sizes, comma-separated")->capture_default_str();
  app.add_option("--timing-runs", timing_runs, "Seeded N=20 objects timed per method (0: skip)")
      ->capture_default_str();
  app.add_option("--csv", csv_path, "Write every run's metrics to this CSV file");
  CLI11_PARSE(app, argc, argv);

  try {
    const std::vector<Method> methods = all_methods();
    // ---- Timing: N = 20 on the 0.8-size Table IV object ----
    if (timing_runs > 0) {
      const std::map<std::string, double> target_ms = {
          {"random", 1.0}, {"dud_em", 100.0}, {"ccvt", 200.0}};
      std::printf("Timing: N = 20, Table IV objects (P_s = 0.8), %d seeds, one thread\n",
                  timing_runs);
      std::printf("| method | median ms | mean ms | max ms | target ms | median/target |\n");
      std::printf("|---|---|---|---|---|---|\n");
      std::vector<FormationProblem> problems;
      for (int seed = 0; seed < timing_runs; ++seed)
        problems.push_back(problem_from_scene(generate_scene(Env::kTable4, 20, 1000 + seed)));
      for (Method m : methods) {
        std::vector<double> ms;
        for (const FormationProblem& p : problems) {
          const auto t0 = std::chrono::steady_clock::now();
          const std::vector<Vec2> f = make_formation(m, p);
          const auto t1 = std::chrono::steady_clock::now();
          if (f.size() != 20) return 3;
          ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        }
        const std::string name = method_name(m);
        const double med = median(ms);
        std::printf("| %s | %.3f | %.3f | %.3f | %.0f | %.3f |\n", name.c_str(), med,
                    stats(ms).mean, *std::max_element(ms.begin(), ms.end()), target_ms.at(name),
                    med / target_ms.at(name));
      }
      std::printf("\n");
    }

    // ---- Table IV load metrics ----
    std::string csv =
        "method,n,seed,s_load,success,strict_success,all_inside,max_load_diff,spacing_ok\n";
    std::printf(
        "Table IV load metrics, %d seeded objects per N (seeds 0..%d); the L1 cost needs "
        "the MILP scorer and is not computed here\n",
        runs, runs - 1);
    std::printf(
        "| N | method | S_load (ours) | S_load (paper) | SR (ours) | SR (paper) | strict SR "
        "| spacing ok | time ms |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (int n : parse_list(n_list)) {
      std::vector<FormationProblem> problems;
      for (int seed = 0; seed < runs; ++seed)
        problems.push_back(problem_from_scene(generate_scene(Env::kTable4, n, seed)));
      for (Method m : methods) {
        std::vector<double> s_load;
        int succ = 0, strict = 0, spaced = 0;
        double total_ms = 0;
        for (const FormationProblem& p : problems) {
          const auto t0 = std::chrono::steady_clock::now();
          const std::vector<Vec2> f = make_formation(m, p);
          total_ms +=
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          const LoadResult r = evaluate_loads(p.footprint, p.com, f);
          s_load.push_back(r.s_load);
          succ += r.success;
          strict += r.strict_success;
          const bool ok = spacing_feasible(f, 2.0 * default_agent_radius(n));
          spaced += ok;
          csv += method_name(m) + "," + std::to_string(n) + "," + std::to_string(p.seed) + "," +
                 std::to_string(r.s_load) + "," + std::to_string(r.success) + "," +
                 std::to_string(r.strict_success) + "," + std::to_string(r.all_inside) + "," +
                 std::to_string(r.max_load_diff) + "," + std::to_string(ok) + "\n";
        }
        const Stats st = stats(s_load);
        const std::string name = method_name(m);
        std::string paper_s = "-", paper_sr = "-";
        if (kPaper.count(name) && kPaper.at(name).count(n)) {
          const PaperRow& pr = kPaper.at(name).at(n);
          char b1[64], b2[64];
          std::snprintf(b1, sizeof b1, "%.2f ± %.2f", pr.s_mean, pr.s_sd);
          std::snprintf(b2, sizeof b2, "%.0f %%", pr.sr);
          paper_s = b1;
          paper_sr = b2;
        }
        std::printf("| %d | %s | %.2f ± %.2f | %s | %.0f %% | %s | %.0f %% | %.0f %% | %.2f |\n", n,
                    name.c_str(), st.mean, st.sd, paper_s.c_str(), 100.0 * succ / runs,
                    paper_sr.c_str(), 100.0 * strict / runs, 100.0 * spaced / runs,
                    total_ms / runs);
      }
    }
    if (!csv_path.empty()) write_file_atomically(csv_path, csv);
  } catch (const InputError& e) {
    std::cerr << "bench_baselines: error: " << e.what() << std::endl;
    return 2;
  }
  return 0;
}
