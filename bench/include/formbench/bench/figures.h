// The harness's SVG figures (SPEC §6): a formation against its closest optimal formation with
// the L1 transport segments (the paper's Fig. 5) and robot trajectories. Scenes E1-E5 use lib's
// render_scene_svg.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/geometry.h"
#include "formbench/lib/scene.h"

namespace formbench::bench {

// Sum over robots of |x_i - X_i| + |y_i - Y_i| (the MILP's objective, paper §IV-D). The two
// formations must have the same size (std::invalid_argument otherwise).
double l1_transport_cost(const std::vector<Vec2>& from, const std::vector<Vec2>& to);

// Fig. 5: footprint (orange), CoM (red cross), the formation (purple discs of radius
// agent_radius), the optimal formation (green rings) and for each robot i its L1 transport
// path to optimal[i]: a horizontal then a vertical dashed segment, whose total length is the
// L1 cost. With an empty optimal formation only the formation is drawn (an unscored run).
// A non-empty optimal formation must have formation's size (std::invalid_argument otherwise).
std::string render_formation_svg(const Footprint& footprint, Vec2 com,
                                 const std::vector<Vec2>& formation,
                                 const std::vector<Vec2>& optimal, double agent_radius,
                                 const std::string& title);

// Trajectories: the scene (footprint, CoM, obstacles), one polyline per robot through its
// positions, a small ring at each start and a disc at each end. trajectories[i] is robot i's
// path; empty paths are skipped.
std::string render_trajectory_svg(const Scene& scene,
                                  const std::vector<std::vector<Vec2>>& trajectories,
                                  const std::string& title);

// The input files of `formbench render` (checked here so the fuzz targets call what the CLI
// calls). points_from_json: a JSON array of finite [x, y] pairs; InputError naming `where`.
std::vector<Vec2> points_from_json(const nlohmann::json& a, const std::string& where);
// A trajectory file {"trajectories": [[[x, y], ...], ...]} (one path per robot); InputError
// naming path when unreadable or malformed.
std::vector<std::vector<Vec2>> read_trajectories(const std::string& path);

}  // namespace formbench::bench
