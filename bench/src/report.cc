#include "formbench/bench/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "formbench/bench/figures.h"
#include "formbench/bench/version.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/svg.h"
#include "store.h"

namespace formbench::bench {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Shortest round-trip form (fmt's default for doubles), empty for NaN: the same double always
// prints the same bytes, whatever the platform's printf.
std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }
std::string csv_bool(bool b) { return b ? "1" : "0"; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

json nan_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fixed2(double v) { return fmt::format("{:.2f}", v); }

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_':
        out += "\\_";
        break;
      case '%':
        out += "\\%";
        break;
      case '&':
        out += "\\&";
        break;
      case '#':
        out += "\\#";
        break;
      case '$':
        out += "\\$";
        break;
      case '{':
        out += "\\{";
        break;
      case '}':
        out += "\\}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// A file-name-safe version of a method name ("policy:dir/w.st" -> "policy_dir_w.st").
std::string file_safe(const std::string& s) {
  std::string out;
  for (char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return out;
}

const CellSummary* find_cell(const std::vector<CellSummary>& cells, const std::string& method,
                             Env env, int n) {
  for (const CellSummary& c : cells)
    if (c.method == method && c.env == env && c.n == n) return &c;
  return nullptr;
}

// One Table IV metric: how to read it from a cell, print it, and which direction is best.
struct MetricRow {
  std::string md_name;
  std::string tex_name;
  bool higher_is_better;
  double (*value)(const CellSummary&);
  std::string (*text)(const CellSummary&, bool latex);
};

std::string pm(const MeanStd& m, bool latex) {
  if (m.count == 0) return latex ? "--" : "–";
  return fixed2(m.mean) + (latex ? "$\\pm$" : " ± ") + fixed2(m.std);
}

std::string percent(double rate, bool latex) {
  return fixed2(100.0 * rate) + (latex ? "\\%" : "%");
}

const std::vector<MetricRow>& table4_rows() {
  static const std::vector<MetricRow> rows = {
      {"Avg. L1 cost", "Avg. $\\mathtt{L_1}$ Cost", false,
       [](const CellSummary& c) { return c.l1.count > 0 ? c.l1.mean : kNaN; },
       [](const CellSummary& c, bool latex) {
         std::string s = pm(c.l1, latex);
         if (c.l1.count > 0 && c.l1_unscored > 0) s += latex ? "$^\\dagger$" : " †";
         return s;
       }},
      {"Success rate", "Success Rate", true, [](const CellSummary& c) { return c.success_rate; },
       [](const CellSummary& c, bool latex) { return percent(c.success_rate, latex); }},
      {"Strict success rate", "Strict Success Rate", true,
       [](const CellSummary& c) { return c.strict_success_rate; },
       [](const CellSummary& c, bool latex) { return percent(c.strict_success_rate, latex); }},
      {"Avg. S_load", "Avg. $S_{load}$", true,
       [](const CellSummary& c) { return c.s_load.count > 0 ? c.s_load.mean : kNaN; },
       [](const CellSummary& c, bool latex) { return pm(c.s_load, latex); }},
  };
  return rows;
}

// The best value of a metric among the methods of column (env, n), compared as printed (two
// decimals), so that ties on paper are bold together. NaN when fewer than two methods have a
// value: a lone method is not "best".
double best_value(const StudySettings& s, const std::vector<CellSummary>& cells,
                  const MetricRow& row, Env env, int n) {
  double best = kNaN;
  int with_value = 0;
  for (const std::string& m : s.methods) {
    const CellSummary* c = find_cell(cells, m, env, n);
    if (c == nullptr) continue;
    const double v = row.value(*c);
    if (!std::isfinite(v)) continue;
    ++with_value;
    const double r = std::round(v * 100.0) / 100.0;
    if (!std::isfinite(best) || (row.higher_is_better ? r > best : r < best)) best = r;
  }
  return with_value >= 2 ? best : kNaN;
}

bool is_best(const MetricRow& row, const CellSummary& c, double best) {
  const double v = row.value(c);
  return std::isfinite(best) && std::isfinite(v) && std::round(v * 100.0) / 100.0 == best;
}

std::string study_caption(const StudySettings& s) {
  std::string c = fmt::format("formbench {}: {} runs per cell, seed {}", study_kind_name(s.kind),
                              s.runs, s.seed);
  // Protocol knobs away from their defaults are part of what a table means.
  if (!s.stop_at_success) c += ", no stop at success";
  if (s.object_scale != 1) c += fmt::format(", object scale {}", s.object_scale);
  if (s.com_shift_scale != 1) c += fmt::format(", CoM-shift scale {}", s.com_shift_scale);
  if (s.random_object_pose) c += ", random object pose";
  return c;
}

bool any_partially_scored(const std::vector<CellSummary>& cells) {
  for (const CellSummary& c : cells)
    if (c.l1.count > 0 && c.l1_unscored > 0) return true;
  return false;
}
bool none_scored(const std::vector<CellSummary>& cells) {
  for (const CellSummary& c : cells)
    if (c.l1.count > 0) return false;
  return true;
}

// ---- Table IV ----

std::string table4_md(const StudySettings& s, const std::vector<CellSummary>& cells, Env env) {
  std::string out = "**Table IV.** Comparison across MRS sizes (" + study_caption(s) + ")\n\n";
  out += "| Metric | Method |";
  for (int n : s.ns) out += fmt::format(" N = {} |", n);
  out += "\n|---|---|";
  for (std::size_t k = 0; k < s.ns.size(); ++k) out += "---|";
  out += "\n";
  for (const MetricRow& row : table4_rows()) {
    bool first = true;
    for (const std::string& m : s.methods) {
      out += "| " + std::string(first ? row.md_name : "") + " | " +
             md_escape(method_display_name(m)) + " |";
      first = false;
      for (int n : s.ns) {
        const CellSummary* c = find_cell(cells, m, env, n);
        std::string t = c ? row.text(*c, false) : "–";
        if (c && is_best(row, *c, best_value(s, cells, row, env, n))) t = "**" + t + "**";
        out += " " + t + " |";
      }
      out += "\n";
    }
  }
  if (none_scored(cells))
    out += "\nL1 cost: – = unscored (this build has no MILP scorer; see bench/README.md).\n";
  if (any_partially_scored(cells))
    out +=
        "\n† some runs of the cell have no L1 value (not proven optimal); the mean is over "
        "the scored runs (see runs.csv, solver_status).\n";
  return out;
}

std::string table4_tex(const StudySettings& s, const std::vector<CellSummary>& cells, Env env) {
  const std::size_t k = s.ns.size();
  std::string out;
  out += "% formbench " + formbench_version() + ": Table IV layout; needs \\usepackage{multirow}\n";
  out += "\\begin{table*}[t]\n";
  out += "\\caption{Comparison with baselines across different MRS sizes (" +
         latex_escape(study_caption(s)) + ")}\n";
  out += "\\centering\n\\renewcommand{\\arraystretch}{1.4}\n";
  out += "\\begin{tabular}{|c|c|";
  for (std::size_t i = 0; i < k; ++i) out += "c|";
  out += "}\n\\hline\n";
  out += "\\multirow{2}{*}{\\textbf{Metric}}\n& \\multirow{2}{*}{\\textbf{Method}}\n";
  out += fmt::format("& \\multicolumn{{{}}}{{c|}}{{\\textbf{{No. of Robots}}}} \\\\\n", k);
  out += fmt::format("\\cline{{3-{}}}\n& ", 2 + k);
  for (int n : s.ns) out += fmt::format("& {} ", n);
  out += "\\\\\n\\hline\n";
  for (const MetricRow& row : table4_rows()) {
    out += fmt::format("\\multirow{{{}}}{{*}}{{{}}}\n", s.methods.size(), row.tex_name);
    for (const std::string& m : s.methods) {
      out += "& " + latex_escape(method_display_name(m));
      for (int n : s.ns) {
        const CellSummary* c = find_cell(cells, m, env, n);
        std::string t = c ? row.text(*c, true) : "--";
        if (c && is_best(row, *c, best_value(s, cells, row, env, n))) t = "\\textbf{" + t + "}";
        out += " & " + t;
      }
      out += " \\\\\n";
    }
    out += "\\hline\n";
  }
  out += "\\end{tabular}\n\\label{tab:comparison}\n\\end{table*}\n";
  if (none_scored(cells)) out += "% L1 cost: -- = unscored (no MILP scorer in this build)\n";
  return out;
}

// ---- Table III ----

std::string sr_text(const CellSummary& c, bool latex) { return percent(c.sr, latex); }
std::string mes_text(const CellSummary& c, bool latex) {
  return c.mes.count > 0 ? fixed2(c.mes.mean) : (latex ? "--" : "–");
}

std::string table3_md(const StudySettings& s, const std::vector<CellSummary>& cells) {
  std::string out;
  for (const std::string& m : s.methods) {
    out += "**Table III.** Success rate (SR) and mean execution steps (MES) of " +
           md_escape(method_display_name(m)) + " (" + study_caption(s) +
           fmt::format(", at most {} steps)\n\n", s.max_steps);
    out += "| Environment |";
    for (int n : s.ns) out += fmt::format(" N = {} SR | N = {} MES |", n, n);
    out += "\n|---|";
    for (std::size_t k = 0; k < s.ns.size(); ++k) out += "---|---|";
    out += "\n";
    for (Env e : s.envs) {
      out += "| " + env_name(e) + " |";
      for (int n : s.ns) {
        const CellSummary* c = find_cell(cells, m, e, n);
        out += c ? " " + sr_text(*c, false) + " | " + mes_text(*c, false) + " |" : " – | – |";
      }
      out += "\n";
    }
    // One value per environment (rows) and N (columns) of method m.
    const auto env_by_n_table = [&](const std::function<std::string(const CellSummary&)>& text) {
      out += "| Environment |";
      for (int n : s.ns) out += fmt::format(" N = {} |", n);
      out += "\n|---|";
      for (std::size_t k = 0; k < s.ns.size(); ++k) out += "---|";
      out += "\n";
      for (Env e : s.envs) {
        out += "| " + env_name(e) + " |";
        for (int n : s.ns) {
          const CellSummary* c = find_cell(cells, m, e, n);
          out += " " + (c ? text(*c) : std::string("–")) + " |";
        }
        out += "\n";
      }
    };
    if (!s.stop_at_success) {
      // Without the stop, SR counts runs that succeeded at some step; the sustained rate those
      // whose last step still succeeds (the paper's "remains below 0.15" admits both readings).
      out += "\nSustained success (the formation at the last step succeeds):\n\n";
      env_by_n_table([](const CellSummary& c) { return percent(c.success_rate, false); });
    }
    bool scored = false;
    for (const CellSummary& c : cells) scored = scored || (c.method == m && c.l1.count > 0);
    if (scored) {
      out += "\nAvg. L1 cost of the final formations (to the closest optimal formation):\n\n";
      env_by_n_table([](const CellSummary& c) { return pm(c.l1, false); });
    }
    out += "\n";
  }
  return out;
}

std::string table3_tex(const StudySettings& s, const std::vector<CellSummary>& cells) {
  const std::size_t k = s.ns.size();
  std::string out =
      "% formbench " + formbench_version() + ": Table III layout; needs \\usepackage{multirow}\n";
  for (const std::string& m : s.methods) {
    out += "\\begin{table*}[t]\n";
    out += "\\caption{Success Rate (SR) and Mean Execution Steps (MES) for different MRS sizes: " +
           latex_escape(method_display_name(m)) + " (" + latex_escape(study_caption(s)) + ")}\n";
    out += "\\centering\n\\renewcommand{\\arraystretch}{1.5}\n";
    out += "\\begin{tabular}{|c|";
    for (std::size_t i = 0; i < k; ++i) out += "cc|";
    out += "}\n\\hline\n";
    out += "\\multirow{3}{*}{\\textbf{Environment}}\n";
    out += fmt::format("& \\multicolumn{{{}}}{{c|}}{{\\textbf{{No. of Robots}}}} \\\\\n", 2 * k);
    out += fmt::format("\\cline{{2-{}}}\n", 1 + 2 * k);
    for (int n : s.ns) out += fmt::format("& \\multicolumn{{2}}{{c|}}{{\\textbf{{{}}}}}\n", n);
    out += "\\\\\n";
    for (std::size_t i = 0; i < k; ++i) out += "& SR & MES ";
    out += "\\\\\n\\hline\n";
    for (Env e : s.envs) {
      out += env_name(e);
      for (int n : s.ns) {
        const CellSummary* c = find_cell(cells, m, e, n);
        out += c ? " & " + sr_text(*c, true) + " & " + mes_text(*c, true) : " & -- & --";
      }
      out += " \\\\\n";
    }
    out += "\\hline\n\\end{tabular}\n\\label{tab:final_results}\n\\end{table*}\n";
  }
  return out;
}

json scene_constants() {
  const SceneSettings d{};
  return {{"arena_half_size", d.arena_half_size},
          {"object_center_range", d.object_center_range},
          {"star",
           {{"size", d.star.size},
            {"min_vertices", d.star.min_vertices},
            {"max_vertices", d.star.max_vertices},
            {"concavity", d.star.concavity}}},
          {"cavities",
           {{"min_count", d.cavities.min_count},
            {"max_count", d.cavities.max_count},
            {"min_scale", d.cavities.min_scale},
            {"max_scale", d.cavities.max_scale}}},
          {"rectangles",
           {{"size", d.rectangles.size},
            {"size_factor_for_n_ge_15", 2.0},
            {"min_count", d.rectangles.min_count},
            {"max_count", d.rectangles.max_count},
            {"first", {d.rectangles.first_min, d.rectangles.first_max}},
            {"other", {d.rectangles.other_min, d.rectangles.other_max}}}},
          {"com_sigma_factor", d.com_sigma_factor},
          {"num_obstacles", d.num_obstacles},
          {"e2_obstacle_radius", d.e2_obstacle_radius},
          {"e3_circle_radius", {d.e3_circle_min, d.e3_circle_max}},
          {"e3_box_width", {d.e3_box_w_min, d.e3_box_w_max}},
          {"e3_box_height", {d.e3_box_h_min, d.e3_box_h_max}},
          {"start_clearance", d.start_clearance}};
}

}  // namespace

MeanStd mean_std(const std::vector<double>& values) {
  double sum = 0;
  int count = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++count;
    }
  if (count == 0) return {kNaN, kNaN, 0};
  const double mean = sum / count;
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / count), count};
}

std::vector<CellSummary> summarize(const StudySettings& settings,
                                   const std::vector<RunRecord>& records) {
  std::vector<CellSummary> cells;
  for (Env env : settings.envs)
    for (int n : settings.ns)
      for (const std::string& m : settings.methods) {
        std::vector<double> l1, s_load, diff, mes;
        CellSummary c;
        c.method = m;
        c.env = env;
        c.n = n;
        int success = 0, strict = 0, inside = 0, reached = 0;
        for (const RunRecord& r : records) {
          if (r.spec.method != m || r.spec.env != env || r.spec.n != n) continue;
          ++c.runs;
          if (r.score.status == "optimal" && std::isfinite(r.score.l1_cost))
            l1.push_back(r.score.l1_cost);
          else
            ++c.l1_unscored;
          s_load.push_back(r.s_load);
          diff.push_back(r.max_load_diff);
          success += r.success;
          strict += r.strict_success;
          inside += r.all_inside;
          if (r.rollout) {
            c.rollout = true;
            if (r.success_step) {
              ++reached;
              mes.push_back(*r.success_step);
            }
          }
        }
        if (c.runs == 0) continue;
        c.l1 = mean_std(l1);
        c.s_load = mean_std(s_load);
        c.max_load_diff = mean_std(diff);
        c.success_rate = static_cast<double>(success) / c.runs;
        c.strict_success_rate = static_cast<double>(strict) / c.runs;
        c.inside_rate = static_cast<double>(inside) / c.runs;
        c.sr = static_cast<double>(reached) / c.runs;
        c.mes = mean_std(mes);
        cells.push_back(c);
      }
  return cells;
}

std::string method_display_name(const std::string& method) {
  if (method == "random") return "Random";
  if (method == "dud_em") return "DuD+EM";
  if (method == "ccvt") return "CCVT";
  if (method == "start") return "Start";
  const auto colon = method.find(':');
  if (colon != std::string::npos) {
    const std::string family = method.substr(0, colon);
    const std::string arg = method.substr(colon + 1);
    if (family == "policy") {
      // `formbench train` names every weights file actor.safetensors: name such a policy by its
      // folder (mappo_n5_w512_u125), so two trained policies in one table stay apart.
      const std::filesystem::path path(arg);
      const std::string parent = path.parent_path().filename().string();
      if (path.filename() == "actor.safetensors" && !parent.empty() && parent != "." &&
          parent != "..")
        return "Policy (" + parent + ")";
      return "Policy (" + path.filename().string() + ")";
    }
    if (family == "scripted") return "Scripted (" + arg + ")";
  }
  return method;
}

std::string runs_csv(const std::vector<RunRecord>& records) {
  std::string out =
      "index,method,env,n,run,scene_seed,method_seed,num_inside,all_inside,success,"
      "strict_success,s_load,tau_s,max_load_diff,l1_cost,l1_bound,solver_status,certified,"
      "rollout,reached,success_step,steps\n";
  for (const RunRecord& r : records) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       r.spec.index, csv_field(r.spec.method), env_name(r.spec.env), r.spec.n,
                       r.spec.run, r.spec.scene_seed, r.spec.method_seed, r.num_inside,
                       csv_bool(r.all_inside), csv_bool(r.success), csv_bool(r.strict_success),
                       csv_num(r.s_load), csv_num(r.tau_s), csv_num(r.max_load_diff),
                       csv_num(r.score.l1_cost), csv_num(r.score.bound), r.score.status,
                       csv_bool(r.score.certified), csv_bool(r.rollout),
                       r.rollout ? csv_bool(r.success_step.has_value()) : "",
                       r.success_step ? std::to_string(*r.success_step) : "",
                       r.rollout ? std::to_string(r.steps) : "");
  }
  return out;
}

std::string timings_csv(const std::vector<RunRecord>& records) {
  std::string out = "index,method,env,n,run,method_s,score_s\n";
  for (const RunRecord& r : records)
    out +=
        fmt::format("{},{},{},{},{},{:.6f},{:.6f}\n", r.spec.index, csv_field(r.spec.method),
                    env_name(r.spec.env), r.spec.n, r.spec.run, r.method_seconds, r.score_seconds);
  return out;
}

std::string table_markdown(const StudySettings& s, const std::vector<CellSummary>& cells) {
  if (s.kind == StudyKind::kTable3) return table3_md(s, cells);
  std::string out;
  for (Env e : s.envs) out += table4_md(s, cells, e);
  return out;
}

std::string table_latex(const StudySettings& s, const std::vector<CellSummary>& cells) {
  if (s.kind == StudyKind::kTable3) return table3_tex(s, cells);
  std::string out;
  for (Env e : s.envs) out += table4_tex(s, cells, e);
  return out;
}

json summary_json(const json& study, const StudySettings& settings,
                  const std::vector<CellSummary>& cells) {
  const LoadSettings ls{};
  json tau = json::object();
  for (int n : settings.ns)
    tau[std::to_string(n)] = success_threshold(n, ls.max_load_difference, ls);
  json radius = json::object();
  for (int n : settings.ns) radius[std::to_string(n)] = default_agent_radius(n);
  json physics = json::object();
  if (study.contains("methods"))
    for (auto it = study["methods"].begin(); it != study["methods"].end(); ++it)
      if (it.value().contains("description") && it.value()["description"].contains("physics"))
        physics[it.key()] = it.value()["description"]["physics"];
  json metrics = json::array();
  for (const CellSummary& c : cells) {
    json m = {{"method", c.method},
              {"env", env_name(c.env)},
              {"n", c.n},
              {"runs", c.runs},
              {"l1_mean", nan_null(c.l1.mean)},
              {"l1_std", nan_null(c.l1.std)},
              {"l1_scored", c.l1.count},
              {"success_rate", c.success_rate},
              {"strict_success_rate", c.strict_success_rate},
              {"s_load_mean", nan_null(c.s_load.mean)},
              {"s_load_std", nan_null(c.s_load.std)},
              {"max_load_diff_mean", nan_null(c.max_load_diff.mean)},
              {"max_load_diff_std", nan_null(c.max_load_diff.std)},
              {"inside_rate", c.inside_rate}};
    if (c.rollout) {
      m["sr"] = c.sr;
      m["sustained_sr"] = c.success_rate;  // success at the final step
      m["mes"] = nan_null(c.mes.mean);
      m["mes_std"] = nan_null(c.mes.std);
    }
    metrics.push_back(m);
  }
  std::size_t total = 0;
  for (const CellSummary& c : cells) total += static_cast<std::size_t>(c.runs);
  return {{"formbench_summary", 1},
          {"formbench_version", formbench_version()},
          {"git_revision", study.value("git_revision", git_revision())},
          {"kind", study_kind_name(settings.kind)},
          {"settings", settings_to_json(settings)},
          {"seeds",
           {{"study_seed", settings.seed},
            {"scene_seed",
             "derive_scene_seed(seed, env, N, run): Rng::stream mixing at each level; "
             "shared by all methods of a cell (runs.csv lists every one)"},
            {"method_seed",
             "derive_method_seed(scene_seed, method): Rng::stream(scene_seed, "
             "FNV-1a(method))"}}},
          {"methods", study.value("methods", json::object())},
          {"scorer", study.value("scorer", json::object())},
          {"load_model",
           {{"weight", ls.weight},
            {"epsilon", ls.epsilon},
            {"alpha", ls.alpha},
            {"beta", ls.beta},
            {"max_load_difference", ls.max_load_difference},
            {"tau_s", tau}}},
          {"scene", scene_constants()},
          {"agent_radius", radius},
          {"physics", physics},
          {"protocol", protocol_to_json(settings)},
          {"statistics",
           "mean and population std (divisor n) over the runs of a cell; L1 over the "
           "runs with solver_status optimal; MES over the runs that reached success"},
          {"runs", total},
          {"metrics", metrics}};
}

void write_outputs(const std::string& dir, const json& study, const StudySettings& settings,
                   const std::vector<RunRecord>& records) {
  const std::vector<CellSummary> cells = summarize(settings, records);
  make_directories(dir);
  write_file_durably(join_path(dir, "runs.csv"), runs_csv(records));
  write_file_durably(join_path(dir, "timings.csv"), timings_csv(records));
  write_file_durably(join_path(dir, "table.md"), table_markdown(settings, cells));
  write_file_durably(join_path(dir, "table.tex"), table_latex(settings, cells));
  write_file_durably(join_path(dir, "summary.json"),
                     summary_json(study, settings, cells).dump(2) + "\n");

  const std::string fig = join_path(dir, "figures");
  make_directories(fig);
  std::map<std::pair<int, int>, bool> scene_done;
  for (const RunRecord& r : records) {
    if (r.spec.run != 0) continue;
    const Scene scene =
        generate_scene(r.spec.env, r.spec.n, r.spec.scene_seed, scene_settings(settings));
    const std::string cell =
        fmt::format("{}_{}_N{}", file_safe(r.spec.method), env_name(r.spec.env), r.spec.n);
    std::string title = fmt::format("{}, {}, N={}, run 0: ", method_display_name(r.spec.method),
                                    env_name(r.spec.env), r.spec.n);
    title += std::isfinite(r.score.l1_cost)
                 ? fmt::format("L1 cost {:.3f} ({})", r.score.l1_cost, r.score.status)
                 : "L1 " + r.score.status;
    write_file_durably(join_path(fig, "formation_" + cell + ".svg"),
                       render_formation_svg(scene.footprint, scene.com, r.formation,
                                            r.score.optimal, scene.agent_radius, title));
    bool moving = false;
    for (const auto& path : r.trajectory) moving = moving || path.size() > 1;
    if (moving)
      write_file_durably(join_path(fig, "trajectory_" + cell + ".svg"),
                         render_trajectory_svg(
                             scene, r.trajectory,
                             fmt::format("{}, {}, N={}, run 0", method_display_name(r.spec.method),
                                         env_name(r.spec.env), r.spec.n)));
    const auto key = std::make_pair(static_cast<int>(r.spec.env), r.spec.n);
    if (settings.kind == StudyKind::kTable3 && !scene_done[key]) {
      scene_done[key] = true;
      write_file_durably(
          join_path(fig, fmt::format("scene_{}_N{}.svg", env_name(r.spec.env), r.spec.n)),
          render_scene_svg(scene, {},
                           fmt::format("{}, N={}, run 0", env_name(r.spec.env), r.spec.n)));
    }
  }
}

}  // namespace formbench::bench
