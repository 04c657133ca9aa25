// `formbench compare`: checks a study's summary.json against a stored baseline, metric by
// metric, with absolute and relative tolerances (SPEC §6; the CI regression check).
//
// A metric passes when |current - baseline| <= abs + rel * |baseline| (numpy.isclose's rule).
// Both NaN (e.g. an unscored L1 in both) counts as equal; NaN on one side only is a regression.
//
// Tolerance file (JSON):
//   {
//     "default": {"abs": 1e-9, "rel": 1e-9},
//     "metrics": {
//       "l1_mean": {"abs": 0.02, "rel": 0.05},         // every cell's l1_mean
//       "ccvt/table4/N=5/l1_mean": {"abs": 0.05}       // one cell's metric (wins over the above)
//     }
//   }
// Every key is optional. A missing "abs" or "rel" in "default" keeps the built-in default
// (kDefaultTolerance); a missing one in a "metrics" entry takes the file's default. Metric keys
// are the numeric fields of summary.json's "metrics" objects (runs, l1_mean, l1_std,
// l1_scored, success_rate, strict_success_rate, s_load_mean, s_load_std, max_load_diff_mean,
// max_load_diff_std, inside_rate, sr, mes, mes_std); a cell-qualified key
// "method/env/N=n/metric" overrides the metric's entry for that cell only. Unknown top-level
// keys and negative tolerances are errors (exit 2), so a typo cannot loosen a check silently.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace formbench::bench {

struct Tolerance {
  double abs = 0;
  double rel = 0;
};

// Built-in default: the harness is deterministic, so a rerun of the same code reproduces every
// metric up to floating-point noise; anything beyond abs 1e-9 + rel 1e-9 is a real change.
constexpr Tolerance kDefaultTolerance{1e-9, 1e-9};

struct Tolerances {
  Tolerance fallback = kDefaultTolerance;
  std::map<std::string, Tolerance> by_key;  // metric name or "method/env/N=n/metric"
  // The tolerance of metric in the cell named cell_key ("method/env/N=n").
  Tolerance lookup(const std::string& cell_key, const std::string& metric) const;
};

// Parses a tolerance file's JSON; throws InputError("<source>: <problem>") when malformed.
Tolerances parse_tolerances(const nlohmann::json& j, const std::string& source);

// One compared value.
struct MetricDiff {
  std::string key;  // "method/env/N=n/metric"
  double baseline;
  double current;
  Tolerance tolerance;
  bool ok;
};

struct Comparison {
  std::vector<MetricDiff> diffs;     // every compared metric, in the baseline's order
  std::vector<std::string> missing;  // cells or metrics in the baseline but not current
  std::vector<std::string> added;    // cells in current only (reported, not a failure)
  std::vector<std::string> settings_differences;  // a different study is not comparable
  bool regression() const;  // any failed diff, missing metric or setting change
};

// Compares two summaries (the JSON of summary.json). Throws InputError naming the source when
// either lacks the "metrics" array or a metric entry is malformed.
Comparison compare_summaries(const nlohmann::json& baseline, const std::string& baseline_source,
                             const nlohmann::json& current, const std::string& current_source,
                             const Tolerances& tolerances);

// A readable report: one line per failed metric (baseline, current, difference, allowed),
// then the missing/added cells and setting differences, then a one-line verdict. With
// verbose, passing metrics are listed too.
std::string format_comparison(const Comparison& c, bool verbose);

// The comparison as one JSON object (for --format json).
nlohmann::json comparison_json(const Comparison& c);

}  // namespace formbench::bench
