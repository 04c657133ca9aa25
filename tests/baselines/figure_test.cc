#include "formbench/baselines/figure.h"

#include <gtest/gtest.h>

#include <regex>

#include "formbench/baselines/formation.h"
#include "formbench/lib/scene.h"

namespace formbench::baselines {
namespace {

TEST(Figure, DrawsEveryRobotBothCrossesAndTheTitles) {
  const FormationProblem p = problem_from_scene(generate_scene(Env::kE5, 4, 1));
  std::vector<FormationPanel> panels;
  for (Method m : all_methods()) panels.push_back({method_name(m), make_formation(m, p)});
  const std::string svg = render_formations_svg(p.footprint, p.com, panels, 0.05);
  auto count = [&](const std::string& pat) {
    const std::regex re(pat);
    return std::distance(std::sregex_iterator(svg.begin(), svg.end(), re), std::sregex_iterator());
  };
  EXPECT_EQ(count("<circle "), 3 * 4);
  EXPECT_EQ(count("stroke=\"#d62728\""), 3 * 2);  // CoM cross: two lines per panel
  EXPECT_EQ(count("stroke=\"#1f77b4\""), 3 * 2);  // robots' centroid cross
  EXPECT_EQ(count("fill-rule=\"evenodd\""), 3);   // one footprint (with cavities) per panel
  for (Method m : all_methods()) EXPECT_NE(svg.find(">" + method_name(m) + "<"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
}

}  // namespace
}  // namespace formbench::baselines
