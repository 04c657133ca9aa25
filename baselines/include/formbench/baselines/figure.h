// Figures of baseline formations (SVG): the footprint, each method's formation, the object's
// CoM and the robots' centroid, one panel per formation side by side, like the paper's Fig. 6.
#pragma once

#include <string>
#include <vector>

#include "formbench/lib/geometry.h"

namespace formbench::baselines {

// One panel of a figure: a titled formation.
struct FormationPanel {
  std::string title;            // e.g. the method's name and its S_load
  std::vector<Vec2> positions;  // the robots of this formation
};

// One SVG with a panel per formation: footprint (orange, cavities as holes), robots (purple
// discs of robot_radius), the CoM (red cross) and the robots' centroid (blue cross). With all
// robots inside, the loads are equal exactly when the two crosses coincide (SPEC §2).
std::string render_formations_svg(const Footprint& footprint, Vec2 com,
                                  const std::vector<FormationPanel>& panels, double robot_radius);

}  // namespace formbench::baselines
