// Agents' observations (SPEC §5, paper Eq. 5-10), built from a layout description rather than a
// fixed C++ routine, so that a user whose training scenario ordered, framed or extended the
// observation differently can describe it in the weights' metadata instead of patching formbench.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/load_model.h"
#include "formbench/policy/world.h"

namespace formbench::policy {

// One block of the observation vector.
struct ObsField {
  enum class Kind {
    kSelfPos,         // p_i (2)
    kSelfVel,         // v_i (2)
    kSelfLoad,        // l_i (1)
    kSelfHeading,     // rot wrapped to (-pi, pi] (1)
    kSelfHeadingVec,  // (cos rot, sin rot) (2)
    kSelfAngVel,      // omega_i (1)
    kSelfInside,      // 1 inside the footprint, else 0 (1)
    kComRel,          // CoM - p_i (2): privileged, for scenarios that gave it to the agents
    kOthers,          // for each j != i in index order: the listed items
    kLidar,           // distances to obstacles and other agents, ray 0 along the heading, CCW
    kFootprintRays,   // distances to the footprint boundary, same ray directions
    kSLoad,           // S_load (1)
  };
  enum class Item {
    kDpos,
    kLoad,
    kDvel,
    kDist
  };  // items of kOthers: p_j-p_i, l_j, v_j-v_i, |p_j-p_i|
  Kind kind = Kind::kSelfPos;
  bool local = true;        // vectors rotated into the agent's frame (by -rot), else world frame
  std::vector<Item> items;  // kOthers only
  int rays = 12;            // kLidar, kFootprintRays
  double range = 0.35;      // kLidar, kFootprintRays: a miss reads range
};

// An ordered list of fields; its JSON form is {"fields": [{"field": "self_pos", "frame":
// "world"}, {"field": "others", "items": ["dpos", "load"]}, {"field": "lidar", "rays": 12,
// "range": 0.35}, ...]}. Field names: self_pos, self_vel, self_load, self_heading,
// self_heading_vec, self_ang_vel, self_inside, com_rel, others, lidar, footprint_rays, s_load.
struct ObservationLayout {
  std::vector<ObsField> fields;

  // The paper's layout (SPEC §5): p_i (world), v_i (local), l_i, {dp_ij (local), l_j}_{j != i},
  // 12 lidar distances (range 0.35), 12 footprint distances (range 1.4), S_load: 3N + 27 values.
  static ObservationLayout paper();
  // The number of values for a team of n agents.
  int dimension(int n) const;
  nlohmann::json to_json() const;
  // Parses a layout; unknown fields, frames or items and bad ray counts throw InputError naming
  // source.
  static ObservationLayout from_json(const nlohmann::json& j, const std::string& source);
};

// Lidar of agent i (paper Eq. 8), exactly as VMAS's Lidar.measure (World.cast_rays): rays at
// rot + 2 pi k / rays (k = 0..rays-1) from its centre, the distance to the first obstacle or
// other agent (disc of the agent radius), range on a miss. From inside a disc (another agent or
// a circle) the rays with a component towards its centre read a negative value (minus the
// distance to the disc's boundary behind the origin), the others see past it; a box is invisible
// from inside.
std::vector<double> lidar_scan(const World& w, int i, int rays, double range);
// Footprint rays of agent i (paper Eq. 9-10): distance to the first crossing of the footprint's
// boundary (outer ring or a cavity), range on a miss.
std::vector<double> footprint_scan(const World& w, int i, int rays, double range);

// Every agent's observation, row i for agent i, written to out (n x layout.dimension(n),
// row-major). loads must be evaluate_loads of the world's positions.
void build_observations(const World& w, const LoadResult& loads, const ObservationLayout& layout,
                        float* out);

}  // namespace formbench::policy
