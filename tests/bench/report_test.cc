// Reports and figures: statistics against closed forms, the structure of the LaTeX and
// Markdown tables (not their exact text), CSV shape, SVG content.
#include "formbench/bench/report.h"

#include <regex>

#include <gtest/gtest.h>

#include "formbench/bench/figures.h"
#include "tests/bench/test_helpers.h"

namespace formbench::bench {
namespace {

using testing_helpers::centroid_shift_scorer;
using testing_helpers::uniform_in_footprint;

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == '\n') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t k = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++k;
  return k;
}

// Braces balance (escaped \{ and \} excluded) and never go negative.
bool braces_balanced(const std::string& tex) {
  int depth = 0;
  for (std::size_t i = 0; i < tex.size(); ++i) {
    if (tex[i] == '\\' && i + 1 < tex.size() && (tex[i + 1] == '{' || tex[i + 1] == '}')) {
      ++i;
      continue;
    }
    if (tex[i] == '%' && (i == 0 || tex[i - 1] != '\\')) {  // comment to end of line
      while (i < tex.size() && tex[i] != '\n') ++i;
      continue;
    }
    if (tex[i] == '{') ++depth;
    if (tex[i] == '}' && --depth < 0) return false;
  }
  return depth == 0;
}

// Unescaped & in a line: the column separators of a tabular row.
std::size_t ampersands(const std::string& line) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < line.size(); ++i)
    if (line[i] == '&' && (i == 0 || line[i - 1] != '\\')) ++k;
  return k;
}

// Records of a real small study: three methods (two built on lib only) over three team sizes.
struct Fixture {
  StudySettings settings;
  std::vector<RunRecord> records;
};

Fixture make_fixture(StudyKind kind) {
  Fixture f;
  f.settings.kind = kind;
  f.settings.ns = {3, 5, 10};
  f.settings.runs = 4;
  f.settings.seed = 7;
  MethodRegistry reg = builtin_registry();
  reg.register_method("uniform", uniform_in_footprint);
  reg.register_method("ccvt_like_test", uniform_in_footprint);
  if (kind == StudyKind::kTable4) {
    f.settings.methods = {"start", "uniform", "ccvt_like_test"};
    f.settings.envs = {Env::kTable4};
  } else {
    f.settings.methods = {"start"};
    f.settings.envs = {Env::kE1, Env::kE3, Env::kE5};
  }
  for (const RunSpec& spec : plan_study(f.settings))
    f.records.push_back(run_one(spec, reg.resolve(spec.method), centroid_shift_scorer(), false));
  return f;
}

TEST(ReportStats, MeanStdIsThePopulationFormAndSkipsNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const MeanStd m = mean_std({1, 2, 3, 4, nan});
  EXPECT_EQ(m.count, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.std, std::sqrt(1.25));
  EXPECT_EQ(mean_std({nan}).count, 0);
  EXPECT_TRUE(std::isnan(mean_std({}).mean));
}

TEST(ReportTable4, LatexHasOneRowPerMethodAndMetricAndOneColumnPerN) {
  const Fixture f = make_fixture(StudyKind::kTable4);
  const std::string tex = table_latex(f.settings, summarize(f.settings, f.records));
  EXPECT_TRUE(braces_balanced(tex)) << tex;
  EXPECT_EQ(count_of(tex, "\\begin{tabular}"), 1u);
  EXPECT_EQ(count_of(tex, "\\end{tabular}"), 1u);
  EXPECT_EQ(count_of(tex, "\\begin{table*}"), count_of(tex, "\\end{table*}"));

  // Column spec: Metric, Method, then one column per N.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(tex, m, std::regex("\\\\begin\\{tabular\\}\\{([^}]*)\\}")));
  EXPECT_EQ(count_of(m[1].str(), "c"), 2 + f.settings.ns.size());
  EXPECT_NE(tex.find("\\multicolumn{3}{c|}"), std::string::npos);

  // Data rows start with "& <method>" and carry |N| + 1 separators after the leading one.
  const std::size_t metrics = 4;
  std::map<std::string, std::size_t> rows_per_method;
  for (const std::string& line : lines_of(tex)) {
    for (const std::string& method : f.settings.methods) {
      const std::string name = method_display_name(method);
      std::string escaped;
      for (char c : name) escaped += c == '_' ? std::string("\\_") : std::string(1, c);
      if (line.rfind("& " + escaped + " &", 0) == 0) {
        ++rows_per_method[method];
        EXPECT_EQ(ampersands(line), 1 + f.settings.ns.size()) << line;
        EXPECT_EQ(line.substr(line.size() - 2), "\\\\") << line;
      }
    }
  }
  for (const std::string& method : f.settings.methods)
    EXPECT_EQ(rows_per_method[method], metrics) << method;
  // One \multirow per metric block spanning all methods, plus the two header cells.
  EXPECT_EQ(count_of(tex, "\\multirow{3}{*}"), metrics);
  EXPECT_EQ(count_of(tex, "\\multirow{2}{*}"), 2u);
  // Every N appears as a column header.
  for (int n : f.settings.ns)
    EXPECT_NE(tex.find("& " + std::to_string(n) + " "), std::string::npos) << n;
}

TEST(ReportTable4, MarkdownRowsHaveACellPerNAndBoldTheBest) {
  const Fixture f = make_fixture(StudyKind::kTable4);
  const auto cells = summarize(f.settings, f.records);
  const std::string md = table_markdown(f.settings, cells);
  std::size_t rows = 0;
  for (const std::string& line : lines_of(md)) {
    if (line.empty() || line[0] != '|') continue;
    ++rows;
    EXPECT_EQ(count_of(line, "|"), f.settings.ns.size() + 3) << line;
  }
  EXPECT_EQ(rows, 2 + 4 * f.settings.methods.size());  // header, rule, metrics x methods
  // "start" has every robot outside for most runs; the uniform methods have everyone inside,
  // so the best S_load of each column is one of theirs and is bold.
  for (int n : f.settings.ns) {
    const CellSummary* start = nullptr;
    const CellSummary* uni = nullptr;
    for (const CellSummary& c : cells) {
      if (c.n != n) continue;
      if (c.method == "start") start = &c;
      if (c.method == "uniform") uni = &c;
    }
    ASSERT_TRUE(start && uni);
    EXPECT_GT(uni->inside_rate, start->inside_rate);
  }
  EXPECT_NE(md.find("**"), std::string::npos);
}

TEST(ReportNames, TrainedPoliciesAreNamedByTheirFolder) {
  EXPECT_EQ(method_display_name("policy:results/policies/mappo_n5_w512_u125/actor.safetensors"),
            "Policy (mappo_n5_w512_u125)");
  EXPECT_NE(method_display_name("policy:runs/a/actor.safetensors"),
            method_display_name("policy:runs/b/actor.safetensors"));
  EXPECT_EQ(method_display_name("policy:actor.safetensors"), "Policy (actor.safetensors)");
  EXPECT_EQ(method_display_name("policy:./actor.safetensors"), "Policy (actor.safetensors)");
  EXPECT_EQ(method_display_name("policy:exported/actor_n5.safetensors"),
            "Policy (actor_n5.safetensors)");
  EXPECT_EQ(method_display_name("scripted:load-feedback"), "Scripted (load-feedback)");
}

TEST(ReportTable3, LatexHasOneRowPerEnvironmentAndTwoColumnsPerN) {
  const Fixture f = make_fixture(StudyKind::kTable3);
  const std::string tex = table_latex(f.settings, summarize(f.settings, f.records));
  EXPECT_TRUE(braces_balanced(tex)) << tex;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(tex, m, std::regex("\\\\begin\\{tabular\\}\\{([^}]*)\\}")));
  EXPECT_EQ(count_of(m[1].str(), "c"), 1 + 2 * f.settings.ns.size());
  std::size_t env_rows = 0;
  for (const std::string& line : lines_of(tex))
    for (Env e : f.settings.envs)
      if (line.rfind(env_name(e) + " &", 0) == 0) {
        ++env_rows;
        EXPECT_EQ(ampersands(line), 2 * f.settings.ns.size()) << line;
      }
  EXPECT_EQ(env_rows, f.settings.envs.size());
  EXPECT_EQ(count_of(tex, "SR & MES"), f.settings.ns.size());
}

TEST(ReportCsv, EveryRowHasTheHeaderColumnsAndNoTimes) {
  const Fixture f = make_fixture(StudyKind::kTable4);
  const std::vector<std::string> lines = lines_of(runs_csv(f.records));
  ASSERT_EQ(lines.size(), f.records.size() + 1);
  const std::size_t cols = count_of(lines[0], ",");
  for (const std::string& l : lines) EXPECT_EQ(count_of(l, ","), cols) << l;
  // No wall-clock columns (they live in timings.csv).
  EXPECT_EQ((lines[0] + ",").find("method_s,"), std::string::npos);
  EXPECT_EQ((lines[0] + ",").find("score_s,"), std::string::npos);
  EXPECT_NE(timings_csv(f.records).find("method_s"), std::string::npos);
}

TEST(ReportSummary, HoldsSettingsProvenanceAndOneMetricsObjectPerCell) {
  const Fixture f = make_fixture(StudyKind::kTable4);
  const auto cells = summarize(f.settings, f.records);
  const nlohmann::json s = summary_json(nlohmann::json::object(), f.settings, cells);
  EXPECT_EQ(s["settings"]["seed"], 7);
  EXPECT_TRUE(s.contains("git_revision"));
  EXPECT_TRUE(s.contains("formbench_version"));
  EXPECT_NEAR(s["load_model"]["tau_s"]["3"].get<double>(), 1.6049, 1e-4);  // paper §III-F
  EXPECT_EQ(s["metrics"].size(), f.settings.methods.size() * f.settings.ns.size());
}

TEST(Figures, FormationFigureDrawsRobotsTargetsAndTwoL1LegsPerRobot) {
  const Footprint fp = Footprint::from_rectangles({{-0.2, -0.2, 0.2, 0.2}});
  const std::vector<Vec2> a{{0.5, 0.5}, {-0.4, 0.1}, {0.0, -0.6}};
  const std::vector<Vec2> b{{0.1, 0.1}, {-0.1, 0.0}, {0.0, -0.1}};
  EXPECT_DOUBLE_EQ(l1_transport_cost(a, b), 0.4 + 0.4 + 0.3 + 0.1 + 0.0 + 0.5);
  EXPECT_THROW(l1_transport_cost(a, {b[0]}), std::invalid_argument);
  const std::string svg = render_formation_svg(fp, {0, 0}, a, b, 0.05, "t");
  EXPECT_EQ(count_of(svg, "stroke=\"#5b2a86\""), a.size());    // formation discs
  EXPECT_EQ(count_of(svg, "stroke=\"#2ca02c\""), b.size());    // optimal rings
  EXPECT_EQ(count_of(svg, "stroke-dasharray"), 2 * a.size());  // L1 legs
  EXPECT_NE(svg.find("total 1.700"), std::string::npos);
  const std::string only = render_formation_svg(fp, {0, 0}, a, {}, 0.05, "t");
  EXPECT_EQ(count_of(only, "stroke-dasharray"), 0u);
}

TEST(Figures, TrajectoryFigureHasOnePolylinePerRobot) {
  const Scene scene = generate_scene(Env::kE3, 4, 3);
  std::vector<std::vector<Vec2>> paths;
  for (const Vec2& s : scene.starts) paths.push_back({s, s * 0.5, scene.com});
  const std::string svg = render_trajectory_svg(scene, paths, "t");
  EXPECT_EQ(count_of(svg, "<polyline"), paths.size());
}

}  // namespace
}  // namespace formbench::bench
