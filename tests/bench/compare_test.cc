// compare: the isclose rule, tolerance precedence, NaN handling, missing cells, settings.
#include "formbench/bench/compare.h"

#include <gtest/gtest.h>

#include "formbench/lib/error.h"
#include "tests/test_util.h"

namespace formbench::bench {
namespace {

using nlohmann::json;

json summary(double l1, double sr) {
  return {{"kind", "table4"},
          {"settings", {{"runs", 10}, {"seed", 1}}},
          {"metrics",
           {{{"method", "ccvt"},
             {"env", "table4"},
             {"n", 3},
             {"l1_mean", l1},
             {"success_rate", sr},
             {"mes", nullptr}},
            {{"method", "random"},
             {"env", "table4"},
             {"n", 3},
             {"l1_mean", 0.5},
             {"success_rate", 0.1},
             {"mes", nullptr}}}}};
}

TEST(Compare, IdenticalSummariesPass) {
  const Comparison c = compare_summaries(summary(0.2, 0.9), "a", summary(0.2, 0.9), "b", {});
  EXPECT_FALSE(c.regression());
  EXPECT_EQ(c.diffs.size(), 6u);  // both NaN "mes" compare equal
}

TEST(Compare, AbsoluteAndRelativeToleranceFollowIsclose) {
  Tolerances t;
  t.by_key["l1_mean"] = {0.01, 0.1};  // allowed: 0.01 + 0.1 * 0.2 = 0.03
  EXPECT_FALSE(compare_summaries(summary(0.2, 0.9), "a", summary(0.229, 0.9), "b", t).regression());
  EXPECT_TRUE(compare_summaries(summary(0.2, 0.9), "a", summary(0.231, 0.9), "b", t).regression());
  EXPECT_TRUE(compare_summaries(summary(0.2, 0.9), "a", summary(0.169, 0.9), "b", t)
                  .regression());  // either direction
  // A cell-qualified entry wins over the metric entry.
  t.by_key["ccvt/table4/N=3/l1_mean"] = {0.5, 0};
  EXPECT_FALSE(compare_summaries(summary(0.2, 0.9), "a", summary(0.6, 0.9), "b", t).regression());
  // Untouched metrics keep the tight default.
  EXPECT_TRUE(
      compare_summaries(summary(0.2, 0.9), "a", summary(0.2, 0.9 + 1e-6), "b", t).regression());
}

TEST(Compare, NaNOnOneSideMissingCellsAndSettingChangesAreRegressions) {
  json cur = summary(0.2, 0.9);
  cur["metrics"][0]["l1_mean"] = nullptr;
  EXPECT_TRUE(compare_summaries(summary(0.2, 0.9), "a", cur, "b", {}).regression());
  cur = summary(0.2, 0.9);
  cur["metrics"].erase(1);
  const Comparison c = compare_summaries(summary(0.2, 0.9), "a", cur, "b", {});
  EXPECT_TRUE(c.regression());
  ASSERT_EQ(c.missing.size(), 1u);
  EXPECT_EQ(c.missing[0], "random/table4/N=3");
  cur = summary(0.2, 0.9);
  cur["settings"]["runs"] = 20;
  const Comparison s = compare_summaries(summary(0.2, 0.9), "a", cur, "b", {});
  EXPECT_TRUE(s.regression());
  EXPECT_NE(format_comparison(s, false).find("settings.runs"), std::string::npos);
  // A cell only in current is reported but is not a regression.
  cur = summary(0.2, 0.9);
  cur["metrics"].push_back({{"method", "start"}, {"env", "table4"}, {"n", 3}});
  const Comparison a = compare_summaries(summary(0.2, 0.9), "a", cur, "b", {});
  EXPECT_FALSE(a.regression());
  EXPECT_EQ(a.added.size(), 1u);
}

TEST(Compare, ReadableDiffNamesTheMetricAndBothValues) {
  const std::string text = format_comparison(
      compare_summaries(summary(0.2, 0.9), "a", summary(0.25, 0.9), "b", {}), false);
  EXPECT_NE(text.find("FAIL"), std::string::npos);
  EXPECT_NE(text.find("ccvt/table4/N=3/l1_mean"), std::string::npos);
  EXPECT_NE(text.find("baseline 0.2"), std::string::npos);
  EXPECT_NE(text.find("current 0.25"), std::string::npos);
  EXPECT_NE(text.find("REGRESSION"), std::string::npos);
}

TEST(Compare, MalformedInputsThrowInputErrorNamingTheSource) {
  for (
      const char* text :
      {R"([])", R"({"metrics": 3})", R"({"kind": "x"})",
       R"({"metrics": [{"env": "table4", "n": 3}]})",
       R"({"metrics": [{"method": "m", "env": "e", "n": 3, "l1_mean": "high"}]})",
       // An empty baseline passed every current summary; a repeated cell hid one copy.
       R"({"metrics": []})",
       R"({"metrics": [{"method": "m", "env": "e", "n": 3}, {"method": "m", "env": "e", "n": 3}]})"}) {
    const json bad = json::parse(text);
    try {
      compare_summaries(bad, "base.json", bad, "base.json", {});
      ADD_FAILURE() << bad.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("base.json"), std::string::npos) << e.what();
    }
  }
}

// An input of fuzz/fuzz_summary: a metrics entry's n was cast with get<int>() (undefined behaviour
// for 1e300; 3.7 named the cell N=3 and compared it with the real N=3 cell).
TEST(Compare, ANonIntegerTeamSizeIsRefused) {
  for (const json& bad : {json(3.7), json(1e300), json(-1), json("3")}) {
    json cur = summary(0.2, 0.9);
    cur["metrics"][0]["n"] = bad;
    EXPECT_THROW(compare_summaries(summary(0.2, 0.9), "a", cur, "cur.json", {}), InputError)
        << bad.dump();
    EXPECT_THROW(compare_summaries(cur, "base.json", summary(0.2, 0.9), "b", {}), InputError)
        << bad.dump();
  }
}

TEST(Compare, ToleranceFileParsing) {
  const Tolerances t = parse_tolerances(
      json::parse(R"({"default": {"rel": 0.01}, "metrics": {"l1_mean": {"abs": 0.1}}})"), "t");
  EXPECT_EQ(t.fallback.abs, kDefaultTolerance.abs);
  EXPECT_EQ(t.fallback.rel, 0.01);
  EXPECT_EQ(t.lookup("x/table4/N=3", "l1_mean").abs, 0.1);
  EXPECT_EQ(t.lookup("x/table4/N=3", "l1_mean").rel, 0.01);  // inherited from the file default
  EXPECT_EQ(t.lookup("x/table4/N=3", "s_load_mean").rel, 0.01);
  for (const char* bad : {R"([])", R"({"defaults": {}})", R"({"default": {"abs": -1}})",
                          R"({"metrics": {"l1_mean": {"abs": "x"}}})",
                          R"({"metrics": {"l1_mean": {"absolute": 1}}})"})
    EXPECT_THROW(parse_tolerances(json::parse(bad), "t"), InputError) << bad;
}

// A misspelt metric name used to be accepted and never matched: the check it meant to loosen
// or tighten silently kept the default.
TEST(Compare, ToleranceFileRefusesUnknownMetricNames) {
  EXPECT_THROW_MSG(
      parse_tolerances(json::parse(R"({"metrics": {"succes_rate": {"abs": 1}}})"), "tol.json"),
      InputError, "tol.json: metrics.succes_rate: unknown metric 'succes_rate'");
  EXPECT_THROW_MSG(
      parse_tolerances(json::parse(R"({"metrics": {"ccvt/table4/N=5/l1_men": {"abs": 1}}})"), "t"),
      InputError, "unknown metric 'l1_men'");
  // Every metric summary.json writes is accepted, bare or cell-qualified (a method name may
  // hold a slash: policy:dir/file).
  for (const char* m : {"runs", "l1_mean", "l1_std", "l1_scored", "success_rate",
                        "strict_success_rate", "s_load_mean", "s_load_std", "max_load_diff_mean",
                        "max_load_diff_std", "inside_rate", "sr", "mes", "mes_std"}) {
    EXPECT_NO_THROW(parse_tolerances(json{{"metrics", {{m, {{"abs", 1}}}}}}, "t")) << m;
    EXPECT_NO_THROW(parse_tolerances(
        json{{"metrics", {{std::string("policy:a/b.st/E1/N=3/") + m, {{"abs", 1}}}}}}, "t"))
        << m;
  }
}

}  // namespace
}  // namespace formbench::bench
