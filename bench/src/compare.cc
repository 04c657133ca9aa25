#include "formbench/bench/compare.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <set>

#include "formbench/lib/error.h"

namespace formbench::bench {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Tolerance parse_tolerance(const json& j, const Tolerance& fallback, const std::string& where) {
  require(j.is_object(), where + ": expected an object like {\"abs\": 0.01, \"rel\": 0.05}");
  Tolerance t = fallback;
  for (auto it = j.begin(); it != j.end(); ++it) {
    require(it.key() == "abs" || it.key() == "rel",
            where + ": unknown key '" + it.key() + "' (expected abs, rel)");
    require(it.value().is_number(), where + "." + it.key() + ": expected a number");
    const double v = it.value().get<double>();
    require(std::isfinite(v) && v >= 0, where + "." + it.key() + ": must be finite and >= 0");
    (it.key() == "abs" ? t.abs : t.rel) = v;
  }
  return t;
}

std::string cell_key(const json& m, const std::string& source) {
  require(m.is_object(), source + ": a \"metrics\" entry is not an object");
  try {
    // n must be an integer: get<int>() casts a float (undefined behaviour for 1e300; 3.7 would
    // have named the cell N=3).
    const json& n = m.at("n");
    require(n.is_number_integer() && n.get<std::int64_t>() >= 0 && n.get<std::int64_t>() <= 1000000,
            source + ": a \"metrics\" entry has n " + n.dump() + " (expected a team size)");
    return fmt::format("{}/{}/N={}", m.at("method").get<std::string>(),
                       m.at("env").get<std::string>(), n.get<std::int64_t>());
  } catch (const json::exception&) {
    throw InputError(source + ": a \"metrics\" entry lacks method, env or n");
  }
}

const json& metrics_of(const json& summary, const std::string& source) {
  require(summary.is_object(), source + ": not a JSON object (expected a summary.json)");
  require(summary.contains("metrics") && summary["metrics"].is_array(),
          source + ": no \"metrics\" array (expected a formbench summary.json)");
  return summary["metrics"];
}

bool is_label(const std::string& k) { return k == "method" || k == "env" || k == "n"; }

double value_of(const json& v, const std::string& where) {
  if (v.is_null()) return kNaN;
  require(v.is_number(), where + ": expected a number or null");
  return v.get<double>();
}

std::string show(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "null"; }

}  // namespace

Tolerance Tolerances::lookup(const std::string& cell, const std::string& metric) const {
  if (auto it = by_key.find(cell + "/" + metric); it != by_key.end()) return it->second;
  if (auto it = by_key.find(metric); it != by_key.end()) return it->second;
  return fallback;
}

// The per-cell metrics summary.json writes (report.cc), the only names a tolerance file can use.
const std::set<std::string> kSummaryMetrics = {"runs",
                                               "l1_mean",
                                               "l1_std",
                                               "l1_scored",
                                               "success_rate",
                                               "strict_success_rate",
                                               "s_load_mean",
                                               "s_load_std",
                                               "max_load_diff_mean",
                                               "max_load_diff_std",
                                               "inside_rate",
                                               "sr",
                                               "mes",
                                               "mes_std"};

Tolerances parse_tolerances(const json& j, const std::string& source) {
  require(j.is_object(), source + ": a tolerance file is a JSON object");
  Tolerances t;
  for (auto it = j.begin(); it != j.end(); ++it)
    require(it.key() == "default" || it.key() == "metrics" || it.key() == "comment",
            source + ": unknown key '" + it.key() + "' (expected default, metrics, comment)");
  if (j.contains("default"))
    t.fallback = parse_tolerance(j["default"], kDefaultTolerance, source + ": default");
  if (j.contains("metrics")) {
    const json& m = j["metrics"];
    require(m.is_object(), source + ": \"metrics\" must be an object");
    for (auto it = m.begin(); it != m.end(); ++it) {
      // "metric" or "method/env/N=n/metric": the metric is the last segment.
      const std::string metric = it.key().substr(it.key().rfind('/') + 1);
      require(kSummaryMetrics.count(metric) == 1,
              source + ": metrics." + it.key() + ": unknown metric '" + metric +
                  "' (summary.json has runs, l1_mean, l1_std, l1_scored, success_rate, "
                  "strict_success_rate, s_load_mean, s_load_std, max_load_diff_mean, "
                  "max_load_diff_std, inside_rate, sr, mes, mes_std)");
      t.by_key[it.key()] =
          parse_tolerance(it.value(), t.fallback, source + ": metrics." + it.key());
    }
  }
  return t;
}

bool Comparison::regression() const {
  if (!missing.empty() || !settings_differences.empty()) return true;
  for (const MetricDiff& d : diffs)
    if (!d.ok) return true;
  return false;
}

Comparison compare_summaries(const json& baseline, const std::string& baseline_source,
                             const json& current, const std::string& current_source,
                             const Tolerances& tolerances) {
  const json& base_metrics = metrics_of(baseline, baseline_source);
  const json& cur_metrics = metrics_of(current, current_source);
  // An empty baseline would pass any current summary, and a repeated cell would silently
  // compare only one of its copies.
  require(!base_metrics.empty(),
          baseline_source + ": \"metrics\" is empty (a baseline must hold at least one cell)");
  Comparison c;

  std::map<std::string, const json*> cur_cells;
  for (const json& m : cur_metrics) {
    const std::string cell = cell_key(m, current_source);
    require(cur_cells.emplace(cell, &m).second,
            current_source + ": cell " + cell + " is listed twice in \"metrics\"");
  }
  std::set<std::string> base_keys;
  for (const json& m : base_metrics) {
    const std::string cell = cell_key(m, baseline_source);
    require(base_keys.insert(cell).second,
            baseline_source + ": cell " + cell + " is listed twice in \"metrics\"");
    auto it = cur_cells.find(cell);
    if (it == cur_cells.end()) {
      c.missing.push_back(cell);
      continue;
    }
    const json& cur = *it->second;
    for (auto f = m.begin(); f != m.end(); ++f) {
      if (is_label(f.key())) continue;
      const std::string key = cell + "/" + f.key();
      const double b = value_of(f.value(), baseline_source + ": " + key);
      if (!cur.contains(f.key())) {
        c.missing.push_back(key);
        continue;
      }
      const double v = value_of(cur[f.key()], current_source + ": " + key);
      MetricDiff d{key, b, v, tolerances.lookup(cell, f.key()), false};
      if (std::isnan(b) || std::isnan(v))
        d.ok = std::isnan(b) && std::isnan(v);
      else
        d.ok = std::abs(v - b) <= d.tolerance.abs + d.tolerance.rel * std::abs(b);
      c.diffs.push_back(d);
    }
  }
  for (const auto& [cell, m] : cur_cells)
    if (!base_keys.count(cell)) c.added.push_back(cell);

  for (const char* k : {"kind", "settings"}) {
    const json a = baseline.value(k, json());
    const json b = current.value(k, json());
    if (a.is_object() && b.is_object()) {
      std::set<std::string> keys;
      for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
      for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
      for (const std::string& key : keys) {
        const json x = a.value(key, json()), y = b.value(key, json());
        if (x != y)
          c.settings_differences.push_back(
              fmt::format("{}.{}: {} vs {}", k, key, x.dump(), y.dump()));
      }
    } else if (a != b) {
      c.settings_differences.push_back(fmt::format("{}: {} vs {}", k, a.dump(), b.dump()));
    }
  }
  return c;
}

std::string format_comparison(const Comparison& c, bool verbose) {
  std::string out;
  int failed = 0;
  for (const MetricDiff& d : c.diffs) {
    if (!d.ok) ++failed;
    if (d.ok && !verbose) continue;
    const double delta = d.current - d.baseline;
    const double allowed = d.tolerance.abs + d.tolerance.rel * std::abs(d.baseline);
    out += fmt::format(
        "{:<6} {}: baseline {}, current {}, diff {}, allowed {} (abs {:g} + rel "
        "{:g})\n",
        d.ok ? "ok" : "FAIL", d.key, show(d.baseline), show(d.current),
        std::isfinite(delta) ? fmt::format("{:+.3g}", delta) : "n/a",
        fmt::format("{:.3g}", allowed), d.tolerance.abs, d.tolerance.rel);
  }
  for (const std::string& m : c.missing) out += "FAIL   missing in current: " + m + "\n";
  for (const std::string& s : c.settings_differences) out += "FAIL   setting differs: " + s + "\n";
  for (const std::string& a : c.added) out += "note   only in current: " + a + "\n";
  out += fmt::format(
      "{}: {} metrics compared, {} past tolerance, {} missing, {} setting "
      "differences\n",
      c.regression() ? "REGRESSION" : "OK", c.diffs.size(), failed, c.missing.size(),
      c.settings_differences.size());
  return out;
}

json comparison_json(const Comparison& c) {
  json failed = json::array();
  for (const MetricDiff& d : c.diffs)
    if (!d.ok)
      failed.push_back({{"key", d.key},
                        {"baseline", std::isfinite(d.baseline) ? json(d.baseline) : json()},
                        {"current", std::isfinite(d.current) ? json(d.current) : json()},
                        {"abs", d.tolerance.abs},
                        {"rel", d.tolerance.rel}});
  return {{"regression", c.regression()},
          {"compared", c.diffs.size()},
          {"failed", failed},
          {"missing", c.missing},
          {"added", c.added},
          {"settings_differences", c.settings_differences}};
}

}  // namespace formbench::bench
