// `formbench scenes` and the `file:PATH` method family (issue 12): results from any simulator.
//
// `formbench scenes --table4|--table3 ... --out DIR` writes the exact scene set of a study, one
// scene file per run (an instance file with the scene's extra keys and a "run" object naming the
// study, cell, run index and seeds), plus DIR/scenes.json listing them. A user runs these scenes
// in their own simulator and writes a formations file:
//
//   {"format": "formbench-formations/1",
//    "runs": [{"env": "table4", "n": 5, "run": 0, "scene_seed": 123,
//              "formation": [[x, y], ...],            // final positions, robot order
//              "success_step": 37 | null,             // optional; required by table3
//              "steps": 37}, ...]}                    // optional; required by table3
//
// `--methods file:PATH` (table4) or `--policy file:PATH` (table3) scores and tabulates those
// formations like any built-in method. Before a study starts, check_file_methods compares the file
// with the study's plan: a missing or extra run, a duplicate, a wrong robot count, a scene seed
// that is not the study's, or (table3) missing step fields ends with one line and exit code 2.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "cli_common.h"
#include "formbench/bench/study.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/scene.h"
#include "store.h"

namespace formbench::cli {

using nlohmann::json;

namespace {

constexpr const char* kFormationsFormat = "formbench-formations/1";
constexpr const char* kScenesFormat = "formbench-scenes/1";

using RunKey = std::tuple<std::string, int, int>;  // env, n, run

std::string key_name(const RunKey& k) {
  return fmt::format("(env {}, n {}, run {})", std::get<0>(k), std::get<1>(k), std::get<2>(k));
}

struct FileEntry {
  std::uint64_t scene_seed = 0;
  std::vector<Vec2> formation;
  bool has_steps = false;
  std::optional<int> success_step;
  int steps = 0;
  std::vector<std::vector<Vec2>> trajectory;  // optional: per robot, its position per step
};

struct FormationsFile {
  std::string path;
  std::uint64_t hash = 0;  // FNV-1a of the file's bytes (recorded in summary.json)
  std::map<RunKey, FileEntry> runs;
};

std::vector<Vec2> points_of(const json& a, const std::string& where) {
  require(a.is_array(), where + " must be a list of [x, y] points");
  std::vector<Vec2> out;
  for (size_t i = 0; i < a.size(); ++i) {
    const json& p = a[i];
    require(p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number(),
            where + "[" + std::to_string(i) + "] must be [x, y]");
    const Vec2 v{p[0].get<double>(), p[1].get<double>()};
    require(
        std::isfinite(v.x) && std::isfinite(v.y) && std::abs(v.x) <= 1e9 && std::abs(v.y) <= 1e9,
        where + "[" + std::to_string(i) + "] is not finite or beyond +-1e9");
    out.push_back(v);
  }
  return out;
}

int int_of(const json& v, const std::string& where) {
  require(v.is_number_integer(), where + " must be an integer");
  return v.get<int>();
}

FormationsFile read_formations_file(const std::string& path) {
  FormationsFile f;
  f.path = path;
  const std::string text = [&] {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  const json j = read_json_file(path);  // names the file on unreadable or malformed input
  f.hash = 1469598103934665603ULL;
  for (unsigned char c : text) f.hash = (f.hash ^ c) * 1099511628211ULL;
  require(j.is_object() && j.contains("runs") && j["runs"].is_array(),
          path + ": expected {\"format\": \"" + kFormationsFormat + "\", \"runs\": [...]}");
  if (j.contains("format"))
    require(j["format"] == kFormationsFormat, path + ": unknown format " + j["format"].dump() +
                                                  " (expected \"" + kFormationsFormat + "\")");
  const json& runs = j["runs"];
  for (size_t k = 0; k < runs.size(); ++k) {
    const std::string where = path + ": runs[" + std::to_string(k) + "]";
    const json& r = runs[k];
    require(r.is_object(), where + " must be an object");
    for (const char* key : {"env", "n", "run", "scene_seed", "formation"})
      require(r.contains(key), where + " has no \"" + key + "\"");
    require(r["env"].is_string(), where + ".env must be a string");
    Env env;
    try {
      env = parse_env(r["env"].get<std::string>());
    } catch (const InputError& e) {
      throw InputError(where + ".env: " + e.what());
    }
    const RunKey key{env_name(env), int_of(r["n"], where + ".n"), int_of(r["run"], where + ".run")};
    require(r["scene_seed"].is_number_unsigned(),
            where + ".scene_seed must be a non-negative integer");
    FileEntry e;
    e.scene_seed = r["scene_seed"].get<std::uint64_t>();
    e.formation = points_of(r["formation"], where + ".formation");
    e.has_steps = r.contains("steps");
    if (e.has_steps) {
      e.steps = int_of(r["steps"], where + ".steps");
      require(e.steps >= 0, where + ".steps must be >= 0");
      if (r.contains("success_step") && !r["success_step"].is_null()) {
        e.success_step = int_of(r["success_step"], where + ".success_step");
        require(*e.success_step >= 0 && *e.success_step <= e.steps,
                where + ".success_step must lie in [0, steps]");
      }
    } else {
      require(!r.contains("success_step"), where + " has \"success_step\" but no \"steps\"");
    }
    if (r.contains("trajectory")) {
      require(r["trajectory"].is_array(), where + ".trajectory must be one path per robot");
      for (size_t i = 0; i < r["trajectory"].size(); ++i)
        e.trajectory.push_back(
            points_of(r["trajectory"][i], where + ".trajectory[" + std::to_string(i) + "]"));
    }
    require(f.runs.emplace(key, std::move(e)).second,
            where + ": run " + key_name(key) + " appears twice");
  }
  return f;
}

bench::Method file_method(const std::string& path) {
  auto file = std::make_shared<const FormationsFile>(read_formations_file(path));
  bool all_steps = !file->runs.empty();
  for (const auto& [k, e] : file->runs) all_steps = all_steps && e.has_steps;
  bench::Method m;
  m.name = "file:" + path;
  m.is_rollout = all_steps;
  m.description = {{"module", "file"},
                   {"path", path},
                   {"fnv1a", fmt::format("{:016x}", file->hash)},
                   {"runs", file->runs.size()},
                   {"success_steps", all_steps}};
  m.run = [file](const bench::RunSpec& r, const Scene& scene) {
    const RunKey key{env_name(r.env), r.n, r.run};
    const auto it = file->runs.find(key);
    require(it != file->runs.end(), file->path + ": no formation for run " + key_name(key));
    const FileEntry& e = it->second;
    require(e.scene_seed == scene.seed, file->path + ": run " + key_name(key) + " has scene_seed " +
                                            std::to_string(e.scene_seed) +
                                            ", the study's scene has " +
                                            std::to_string(scene.seed));
    require(static_cast<int>(e.formation.size()) == r.n,
            file->path + ": run " + key_name(key) + " has " + std::to_string(e.formation.size()) +
                " positions for N = " + std::to_string(r.n));
    bench::MethodOutcome out;
    out.formation = e.formation;
    out.rollout = e.has_steps;
    out.success_step = e.success_step;
    out.steps = e.steps;
    out.trajectory = e.trajectory;
    return out;
  };
  return m;
}

// The runs of a study's plan, one per (env, n, run) cell of the first method, with its seed.
std::map<RunKey, std::uint64_t> planned_scenes(const bench::StudySettings& s) {
  std::map<RunKey, std::uint64_t> out;
  for (Env env : s.envs)
    for (int n : s.ns)
      for (int run = 0; run < s.runs; ++run)
        out[RunKey{env_name(env), n, run}] = bench::derive_scene_seed(s.seed, env, n, run);
  return out;
}

}  // namespace

void register_file_methods(bench::MethodRegistry& registry) {
  registry.register_family("file", file_method);
}

void check_file_methods(const bench::StudySettings& s) {
  const std::map<RunKey, std::uint64_t> plan = planned_scenes(s);
  for (const std::string& name : s.methods) {
    if (name.rfind("file:", 0) != 0) continue;
    const FormationsFile f = read_formations_file(name.substr(5));
    for (const auto& [key, entry] : f.runs) {
      const auto it = plan.find(key);
      require(it != plan.end(), f.path + ": run " + key_name(key) + " is not part of this " +
                                    bench::study_kind_name(s.kind) + " study (extra run)");
      require(entry.scene_seed == it->second,
              f.path + ": run " + key_name(key) + " has scene_seed " +
                  std::to_string(entry.scene_seed) + ", this study's scene has " +
                  std::to_string(it->second) + " (made for another --seed?)");
      require(static_cast<int>(entry.formation.size()) == std::get<1>(key),
              f.path + ": run " + key_name(key) + " has " + std::to_string(entry.formation.size()) +
                  " positions for N = " + std::to_string(std::get<1>(key)));
      if (s.kind == bench::StudyKind::kTable3) {
        require(entry.has_steps, f.path + ": run " + key_name(key) +
                                     " has no \"steps\" (table3 needs success steps)");
        require(entry.steps <= s.max_steps,
                f.path + ": run " + key_name(key) + " has steps " + std::to_string(entry.steps) +
                    " beyond --max-steps " + std::to_string(s.max_steps));
      }
    }
    for (const auto& [key, seed] : plan)
      require(f.runs.count(key) == 1, f.path + ": no formation for run " + key_name(key) + " (" +
                                          std::to_string(plan.size() - f.runs.size()) +
                                          " of the study's " + std::to_string(plan.size()) +
                                          " runs are missing)");
  }
}

void add_scenes_commands(CLI::App& app, Action* action) {
  struct Opts {
    bool table4 = false, table3 = false;
    std::vector<int> ns{3, 5, 10, 15, 20};
    std::vector<std::string> envs{"E1", "E2", "E3", "E4", "E5"};
    int runs = -1, max_steps = 400;
    std::uint64_t seed = 1;
    std::string out;
    Format format = Format::kText;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "scenes", "Export the exact scene set of a table3/table4 study (one JSON per run)");
  cmd->add_flag("--table4", o->table4, "The scenes of `formbench table4` (rectangle unions)");
  cmd->add_flag("--table3", o->table3, "The scenes of `formbench table3` (E1..E5)");
  cmd->add_option("--n", o->ns, "Team sizes N, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--envs", o->envs, "Environments of --table3, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--runs", o->runs, "Runs per cell (default: the study's, 100 or 150)");
  cmd->add_option("--seed", o->seed, "Study seed (as the study's --seed)")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "Rollout limit recorded for --table3")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory (must not exist)")->required();
  add_format_option(cmd, &o->format);
  on_run(cmd, action, [o]() {
    require(o->table4 != o->table3, "give exactly one of --table4 and --table3");
    bench::StudySettings s;
    s.kind = o->table4 ? bench::StudyKind::kTable4 : bench::StudyKind::kTable3;
    s.methods = {"start"};
    s.ns = o->ns;
    s.runs = o->runs >= 0 ? o->runs : (o->table4 ? 100 : 150);
    s.seed = o->seed;
    s.max_steps = o->max_steps;
    if (o->table4) {
      s.envs = {Env::kTable4};
    } else {
      for (const std::string& e : o->envs) {
        const Env env = parse_env(e);
        require(env != Env::kTable4, "--envs: table4 is not a table3 environment");
        s.envs.push_back(env);
      }
    }
    bench::validate(s);
    std::error_code ec;
    require(!std::filesystem::exists(o->out, ec), o->out + ": already exists (choose a new --out)");
    // Everything goes into a temporary sibling first, renamed into place at the end, so bad input
    // or an interruption never leaves a partial scene set.
    const std::string tmp = o->out + ".tmp." + std::to_string(::getpid());
    std::filesystem::remove_all(tmp, ec);
    bench::make_directories(bench::join_path(tmp, "runs"));
    const std::string kind = bench::study_kind_name(s.kind);
    json index = json::array();
    try {
      for (Env env : s.envs)
        for (int n : s.ns)
          for (int run = 0; run < s.runs; ++run) {
            const std::uint64_t seed = bench::derive_scene_seed(s.seed, env, n, run);
            const Scene scene = generate_scene(env, n, seed);
            json j = scene_to_json(scene);
            const json key = {
                {"study", kind}, {"study_seed", s.seed}, {"env", env_name(env)},    {"n", n},
                {"run", run},    {"scene_seed", seed},   {"max_steps", s.max_steps}};
            j["run"] = key;
            const std::string file =
                fmt::format("runs/{}_N{}_run{:04d}.json", env_name(env), n, run);
            write_file_atomically(bench::join_path(tmp, file), j.dump(2) + "\n");
            json entry = key;
            entry["file"] = file;
            index.push_back(entry);
          }
      json settings = bench::settings_to_json(s);
      settings.erase("methods");
      settings.erase("shard");
      const json top = {{"format", kScenesFormat},
                        {"study", kind},
                        {"settings", settings},
                        {"formations_format", kFormationsFormat},
                        {"runs", index}};
      write_file_atomically(bench::join_path(tmp, "scenes.json"), top.dump(2) + "\n");
      std::filesystem::rename(tmp, o->out);
    } catch (...) {
      std::filesystem::remove_all(tmp, ec);
      throw;
    }
    if (o->format == Format::kJson)
      print_json({{"out", o->out}, {"study", kind}, {"runs", index.size()}});
    else
      std::cout << fmt::format("{} scenes of a {} study (seed {}) -> {}/scenes.json\n",
                               index.size(), kind, s.seed, o->out);
    return 0;
  });
}

}  // namespace formbench::cli
