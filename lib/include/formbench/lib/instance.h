// The instance file of SPEC §3 (footprint, CoM, robots, spacing) and the scene file, which is
// an instance with extra keys (env, seed, obstacles, headings, agent radius).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/geometry.h"
#include "formbench/lib/scene.h"

namespace formbench {

struct Instance {
  Footprint footprint;
  Vec2 com;                         // given, or the area centroid
  std::vector<Vec2> robots;         // current positions; N = robots.size() >= 1
  double spacing = 0;               // given, or 2 * default_agent_radius(N)
  std::vector<Obstacle> obstacles;  // from scene files; empty otherwise
};

// Parses and validates an instance. source names the file in messages; every problem throws
// InputError("<source>: <problem>").
Instance parse_instance(const nlohmann::json& j, const std::string& source);
// Reads, parses and validates an instance file.
Instance read_instance(const std::string& path);
// Reads a JSON file; throws InputError naming the file when unreadable or malformed.
nlohmann::json read_json_file(const std::string& path);

nlohmann::json footprint_to_json(const Footprint& f);
nlohmann::json instance_to_json(const Instance& inst);
// A scene as an instance file (robots = start positions) with its extra keys.
nlohmann::json scene_to_json(const Scene& scene);
Instance scene_instance(const Scene& scene);

// write_file_atomic of formbench/lib/io.h (kept for its callers): atomic and durable, never
// replaces a non-regular file.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace formbench
