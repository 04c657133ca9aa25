#include "formbench/bench/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "formbench/bench/report.h"
#include "formbench/bench/version.h"
#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"
#include "formbench/lib/limits.h"
#include "formbench/lib/load_model.h"
#include "formbench/lib/random.h"
#include "record_check.h"
#include "store.h"

namespace formbench::bench {

using nlohmann::json;

namespace {

constexpr int kStudyFormat = 1;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

json vec_json(const std::vector<Vec2>& v) {
  json a = json::array();
  for (const Vec2& p : v) a.push_back({p.x, p.y});
  return a;
}

double num_or_nan(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

// An integer field of type T. nlohmann's get<T>() casts a JSON float to T (undefined behaviour
// when it is out of T's range, e.g. 1e300) and wraps integers outside T's range, so the type
// and the range are checked first.
template <class T>
T integer(const json& v, const std::string& what) {
  require(v.is_number_integer(), "\"" + what + "\" must be an integer");
  const bool fits =
      v.is_number_unsigned()
          ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
          : v.get<std::int64_t>() >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
                (v.get<std::int64_t>() < 0 ||
                 static_cast<std::uint64_t>(v.get<std::int64_t>()) <=
                     static_cast<std::uint64_t>(std::numeric_limits<T>::max()));
  require(fits, "\"" + what + "\" is out of range (" + v.dump() + ")");
  return v.get<T>();
}

template <class T>
T integer_at(const json& j, const char* key) {
  return integer<T>(j.at(key), key);
}

std::vector<Vec2> vec_from_json(const json& a) {
  std::vector<Vec2> v;
  for (const json& p : a) v.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  return v;
}

std::string run_file(const std::string& dir, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%08zu.json", index);
  return join_path(join_path(dir, "runs"), name);
}

// The parts of study.json a resume or a merge must match.
json comparable_part(const json& study, bool ignore_shard) {
  json c = study;
  c.erase("git_revision");  // provenance only: a rebuild of the same code may resume
  if (ignore_shard && c.contains("settings")) c["settings"].erase("shard");
  return c;
}

// The first key where a and b differ, as "a.b.c", for a readable refusal.
std::string first_difference(const json& a, const json& b, const std::string& prefix) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
    for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
    for (const std::string& k : keys) {
      const std::string p = prefix.empty() ? k : prefix + "." + k;
      if (!a.contains(k) || !b.contains(k)) return p;
      const std::string d = first_difference(a[k], b[k], p);
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (prefix.empty() ? "(top level)" : prefix);
}

}  // namespace

std::string study_kind_name(StudyKind kind) {
  return kind == StudyKind::kTable3 ? "table3" : "table4";
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    require(slash != std::string::npos, "");
    std::size_t a = 0, b = 0;
    s.index = std::stoi(text.substr(0, slash), &a);
    s.count = std::stoi(text.substr(slash + 1), &b);
    require(a == slash && b == text.size() - slash - 1, "");
  } catch (const std::exception&) {
    throw InputError("--shard '" + text + "': expected i/n with 0 <= i < n, e.g. 0/4");
  }
  require(s.count >= 1 && s.index >= 0 && s.index < s.count,
          "--shard '" + text + "': expected i/n with 0 <= i < n, e.g. 0/4");
  return s;
}

void validate(const StudySettings& s) {
  require(!s.methods.empty(), "a study needs at least one method");
  require(!s.ns.empty(), "a study needs at least one team size N");
  require(!s.envs.empty(), "a study needs at least one environment");
  for (int n : s.ns)
    require(n >= 1 && n <= kMaxRobots, "team size N must be in 1.." + std::to_string(kMaxRobots) +
                                           ", got " + std::to_string(n));
  require(s.runs >= 1 && s.runs <= 1000000, "--runs must be in 1..1000000");
  require(s.max_steps >= 1, "--max-steps must be at least 1");
  require(s.shard.count >= 1 && s.shard.index >= 0 && s.shard.index < s.shard.count,
          "invalid shard");
  // Every planned run is held in memory (the plan, then its records): 200 team sizes of 10^6 runs
  // each would plan 2e8 of them (tens of GB) before anything ran.
  const double total = static_cast<double>(s.methods.size()) * static_cast<double>(s.ns.size()) *
                       static_cast<double>(s.envs.size()) * static_cast<double>(s.runs);
  require(total <= 1e6, "the study plans " + std::to_string(static_cast<long long>(total)) +
                            " runs (methods x N x environments x --runs); at most 1000000");
  std::set<std::string> methods(s.methods.begin(), s.methods.end());
  require(methods.size() == s.methods.size(), "a method is listed twice");
  std::set<int> ns(s.ns.begin(), s.ns.end());
  require(ns.size() == s.ns.size(), "a team size N is listed twice");
  std::set<Env> envs(s.envs.begin(), s.envs.end());
  require(envs.size() == s.envs.size(), "an environment is listed twice");
  require(std::isfinite(s.object_scale) && s.object_scale > 0 && s.object_scale <= 10,
          "--object-scale must be in (0, 10]");
  require(std::isfinite(s.com_shift_scale) && s.com_shift_scale >= 0 && s.com_shift_scale <= 100,
          "--com-shift-scale must be in [0, 100]");
  if (s.kind == StudyKind::kTable3)
    require(s.object_scale == 1 && s.com_shift_scale == 1 && !s.random_object_pose,
            "the object scale, CoM-shift scale and random pose are Table IV knobs");
  for (Env e : s.envs) {
    if (s.kind == StudyKind::kTable4)
      require(e == Env::kTable4, "table4 runs on the table4 environment only");
    else
      require(e != Env::kTable4, "table3 runs on E1..E5 only");
  }
}

namespace {

// The settings every study records.
json settings_core_json(const StudySettings& s) {
  json envs = json::array();
  for (Env e : s.envs) envs.push_back(env_name(e));
  return {{"kind", study_kind_name(s.kind)},
          {"methods", s.methods},
          {"n", s.ns},
          {"envs", envs},
          {"runs", s.runs},
          {"seed", s.seed},
          {"max_steps", s.max_steps},
          {"shard", std::to_string(s.shard.index) + "/" + std::to_string(s.shard.count)}};
}

}  // namespace

json settings_to_json(const StudySettings& s) {
  json j = settings_core_json(s);
  const StudySettings d;
  const json p = protocol_to_json(s), pd = protocol_to_json(d);
  for (auto it = p.begin(); it != p.end(); ++it)
    if (it.value() != pd[it.key()]) j[it.key()] = it.value();
  return j;
}

json protocol_to_json(const StudySettings& s) {
  return {{"stop_at_success", s.stop_at_success},
          {"object_scale", s.object_scale},
          {"com_shift_scale", s.com_shift_scale},
          {"random_object_pose", s.random_object_pose}};
}

SceneSettings scene_settings(const StudySettings& s) {
  SceneSettings sc;
  sc.rectangles.size *= s.object_scale;
  sc.com_sigma_factor *= s.com_shift_scale;
  sc.random_object_pose = s.random_object_pose;
  return sc;
}

StudySettings settings_from_json(const json& j, const std::string& source) {
  StudySettings s;
  try {
    const std::string kind = j.at("kind").get<std::string>();
    require(kind == "table3" || kind == "table4", "unknown study kind '" + kind + "'");
    s.kind = kind == "table3" ? StudyKind::kTable3 : StudyKind::kTable4;
    s.methods = j.at("methods").get<std::vector<std::string>>();
    s.ns.clear();
    for (const json& n : j.at("n")) s.ns.push_back(integer<int>(n, "n"));
    s.envs.clear();
    for (const json& e : j.at("envs")) s.envs.push_back(parse_env(e.get<std::string>()));
    s.runs = integer_at<int>(j, "runs");
    s.seed = integer_at<std::uint64_t>(j, "seed");
    s.max_steps = integer_at<int>(j, "max_steps");
    s.shard = parse_shard(j.at("shard").get<std::string>());
    s.stop_at_success = j.value("stop_at_success", true);
    s.object_scale = j.value("object_scale", 1.0);
    s.com_shift_scale = j.value("com_shift_scale", 1.0);
    s.random_object_pose = j.value("random_object_pose", false);
    validate(s);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  } catch (const json::exception& e) {
    throw InputError(source + ": malformed study settings (" + std::string(e.what()) + ")");
  }
  return s;
}

std::uint64_t derive_scene_seed(std::uint64_t study_seed, Env env, int n, int run) {
  const std::uint64_t a = Rng::stream(study_seed, static_cast<std::uint64_t>(env)).bits();
  const std::uint64_t b = Rng::stream(a, static_cast<std::uint64_t>(n)).bits();
  return Rng::stream(b, static_cast<std::uint64_t>(run)).bits();
}

std::uint64_t derive_method_seed(std::uint64_t scene_seed, const std::string& method) {
  return Rng::stream(scene_seed, fnv1a(method)).bits();
}

std::vector<RunSpec> plan_study(const StudySettings& s) {
  std::vector<RunSpec> plan;
  const SceneSettings scene = scene_settings(s);
  for (Env env : s.envs)
    for (int n : s.ns)
      for (const std::string& m : s.methods)
        for (int r = 0; r < s.runs; ++r) {
          RunSpec spec;
          spec.index = plan.size();
          spec.method = m;
          spec.env = env;
          spec.n = n;
          spec.run = r;
          spec.scene_seed = derive_scene_seed(s.seed, env, n, r);
          spec.method_seed = derive_method_seed(spec.scene_seed, m);
          spec.max_steps = s.max_steps;
          spec.stop_at_success = s.stop_at_success;
          spec.scene = scene;
          plan.push_back(spec);
        }
  return plan;
}

std::vector<RunSpec> shard_runs(const std::vector<RunSpec>& plan, Shard shard) {
  std::vector<RunSpec> out;
  for (const RunSpec& r : plan)
    if (r.index % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index))
      out.push_back(r);
  return out;
}

// ---------------------------------------------------------------------------------------------

void MethodRegistry::register_method(const std::string& name, FormationFn fn, json description) {
  Method m;
  m.name = name;
  m.is_rollout = false;
  m.description = std::move(description);
  m.run = [fn](const RunSpec& spec, const Scene& scene) {
    MethodOutcome out;
    out.formation = fn(spec, scene);
    return out;
  };
  methods_[name] = std::move(m);
  unavailable_.erase(name);
}

void MethodRegistry::register_rollout(const std::string& name, RolloutFn fn, json description) {
  Method m;
  m.name = name;
  m.is_rollout = true;
  m.description = std::move(description);
  m.run = [fn](const RunSpec& spec, const Scene& scene) {
    MethodOutcome out = fn(spec, scene);
    out.rollout = true;
    return out;
  };
  methods_[name] = std::move(m);
  unavailable_.erase(name);
}

void MethodRegistry::register_family(const std::string& prefix, MethodFactory factory) {
  families_[prefix] = std::move(factory);
  unavailable_.erase(prefix + ":");
}

void MethodRegistry::register_unavailable(const std::string& name, const std::string& why) {
  unavailable_[name] = why;
}

Method MethodRegistry::resolve(const std::string& name) const {
  if (auto it = methods_.find(name); it != methods_.end()) return it->second;
  const auto colon = name.find(':');
  if (colon != std::string::npos) {
    const std::string prefix = name.substr(0, colon);
    if (auto it = families_.find(prefix); it != families_.end()) {
      require(colon + 1 < name.size(), "method '" + name + "': missing the part after ':'");
      Method m = it->second(name.substr(colon + 1));
      m.name = name;
      return m;
    }
    if (auto it = unavailable_.find(prefix + ":"); it != unavailable_.end())
      throw InputError("method '" + name + "': " + it->second);
  }
  if (auto it = unavailable_.find(name); it != unavailable_.end())
    throw InputError("method '" + name + "': " + it->second);
  std::string known;
  for (const std::string& k : names()) known += (known.empty() ? "" : ", ") + k;
  throw InputError("unknown method '" + name + "' (known: " + known + ")");
}

std::vector<std::string> MethodRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : methods_) out.push_back(k);
  for (const auto& [k, v] : families_) out.push_back(k + ":...");
  for (const auto& [k, v] : unavailable_) out.push_back(k.back() == ':' ? k + "..." : k);
  std::sort(out.begin(), out.end());
  return out;
}

MethodRegistry builtin_registry() {
  MethodRegistry reg;
  Method start;
  start.name = "start";
  start.is_rollout = true;  // usable both as a formation (Table IV) and a rollout (Table III)
  start.description = {
      {"what", "reference point: the seeded start positions, unchanged, as the final formation"}};
  start.run = [](const RunSpec&, const Scene& scene) {
    MethodOutcome out;
    out.formation = scene.starts;
    out.rollout = true;
    out.steps = 0;
    const LoadResult lr = evaluate_loads(scene.footprint, scene.com, scene.starts);
    if (lr.success) out.success_step = 0;
    out.trajectory.resize(scene.starts.size());
    for (std::size_t i = 0; i < scene.starts.size(); ++i) out.trajectory[i] = {scene.starts[i]};
    return out;
  };
  // Registered through the map directly: "start" is both kinds at once.
  reg.register_rollout("start", start.run, start.description);
  return reg;
}

Scorer unscored_scorer() {
  Scorer s;
  s.name = "unscored";
  s.description = {{"what", "no L1 scorer in this build: L1 cost left empty"}};
  s.fn = [](const Scene&, const std::vector<Vec2>&) { return Score{}; };
  return s;
}

// ---------------------------------------------------------------------------------------------

RunRecord run_one(const RunSpec& spec, const Method& method, const Scorer& scorer,
                  bool keep_trajectory) {
  using Clock = std::chrono::steady_clock;
  RunRecord r;
  r.spec = spec;
  const Scene scene = generate_scene(spec.env, spec.n, spec.scene_seed, spec.scene);
  const auto t0 = Clock::now();
  MethodOutcome out = method.run(spec, scene);
  const auto t1 = Clock::now();
  if (out.formation.size() != static_cast<std::size_t>(spec.n))
    throw std::logic_error("method '" + spec.method + "' returned " +
                           std::to_string(out.formation.size()) +
                           " positions for N = " + std::to_string(spec.n));
  for (const Vec2& p : out.formation)
    if (!is_finite(p))
      throw std::logic_error("method '" + spec.method + "' returned a non-finite position");
  const LoadResult lr = evaluate_loads(scene.footprint, scene.com, out.formation);
  r.num_inside = lr.num_inside;
  r.all_inside = lr.all_inside;
  r.success = lr.success;
  r.strict_success = lr.strict_success;
  r.s_load = lr.s_load;
  r.tau_s = lr.tau_s;
  r.max_load_diff = lr.max_load_diff;
  r.rollout = out.rollout;
  r.success_step = out.success_step;
  r.steps = out.steps;
  const auto t2 = Clock::now();
  r.score = scorer.fn(scene, out.formation);
  const auto t3 = Clock::now();
  r.formation = std::move(out.formation);
  if (keep_trajectory) r.trajectory = std::move(out.trajectory);
  r.method_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.score_seconds = std::chrono::duration<double>(t3 - t2).count();
  return r;
}

json record_to_json(const RunRecord& r) {
  json traj = json::array();
  for (const auto& path : r.trajectory) traj.push_back(vec_json(path));
  return {{"index", r.spec.index},
          {"method", r.spec.method},
          {"env", env_name(r.spec.env)},
          {"n", r.spec.n},
          {"run", r.spec.run},
          {"scene_seed", r.spec.scene_seed},
          {"method_seed", r.spec.method_seed},
          {"max_steps", r.spec.max_steps},
          {"num_inside", r.num_inside},
          {"all_inside", r.all_inside},
          {"success", r.success},
          {"strict_success", r.strict_success},
          {"s_load", r.s_load},
          {"tau_s", r.tau_s},
          {"max_load_diff", r.max_load_diff},
          {"rollout", r.rollout},
          {"success_step", r.success_step ? json(*r.success_step) : json(nullptr)},
          {"steps", r.steps},
          {"score",
           {{"status", r.score.status},
            {"l1_cost", r.score.l1_cost},  // NaN dumps as null
            {"bound", r.score.bound},
            {"certified", r.score.certified},
            {"optimal", vec_json(r.score.optimal)}}},
          {"formation", vec_json(r.formation)},
          {"trajectory", traj},
          {"method_s", r.method_seconds},
          {"score_s", r.score_seconds}};
}

RunRecord record_from_json(const json& j, const std::string& source) {
  RunRecord r;
  try {
    r.spec.index = integer_at<std::size_t>(j, "index");
    r.spec.method = j.at("method").get<std::string>();
    r.spec.env = parse_env(j.at("env").get<std::string>());
    r.spec.n = integer_at<int>(j, "n");
    r.spec.run = integer_at<int>(j, "run");
    r.spec.scene_seed = integer_at<std::uint64_t>(j, "scene_seed");
    r.spec.method_seed = integer_at<std::uint64_t>(j, "method_seed");
    r.spec.max_steps = integer_at<int>(j, "max_steps");
    r.num_inside = integer_at<int>(j, "num_inside");
    r.all_inside = j.at("all_inside").get<bool>();
    r.success = j.at("success").get<bool>();
    r.strict_success = j.at("strict_success").get<bool>();
    r.s_load = j.at("s_load").get<double>();
    r.tau_s = j.at("tau_s").get<double>();
    r.max_load_diff = j.at("max_load_diff").get<double>();
    r.rollout = j.at("rollout").get<bool>();
    if (!j.at("success_step").is_null()) r.success_step = integer_at<int>(j, "success_step");
    r.steps = integer_at<int>(j, "steps");
    const json& s = j.at("score");
    r.score.status = s.at("status").get<std::string>();
    r.score.l1_cost = num_or_nan(s.at("l1_cost"));
    r.score.bound = num_or_nan(s.at("bound"));
    r.score.certified = s.at("certified").get<bool>();
    r.score.optimal = vec_from_json(s.at("optimal"));
    r.formation = vec_from_json(j.at("formation"));
    for (const json& path : j.at("trajectory")) r.trajectory.push_back(vec_from_json(path));
    r.method_seconds = j.at("method_s").get<double>();
    r.score_seconds = j.at("score_s").get<double>();
  } catch (const json::exception& e) {
    throw InputError(source + ": malformed run record (" + std::string(e.what()) + ")");
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  check_record(r, source);  // impossible values never reach the tables
  return r;
}

RunRecord read_run_record(const std::string& path) {
  // read_json_file: a number beyond double range (1e999) is an InputError too; json::parse
  // throws out_of_range for it, which escaped as an internal error.
  return record_from_json(read_json_file(path), path);
}

json study_json(const StudySettings& settings, const std::vector<Method>& methods,
                const Scorer& scorer) {
  json m = json::object();
  for (const Method& x : methods)
    m[x.name] = {{"kind", x.is_rollout ? "rollout" : "formation"}, {"description", x.description}};
  return {{"formbench_study", kStudyFormat},
          {"formbench_version", formbench_version()},
          {"git_revision", git_revision()},
          {"settings", settings_to_json(settings)},
          {"methods", m},
          {"scorer", {{"name", scorer.name}, {"description", scorer.description}}}};
}

namespace {

// Loads the finished runs of `runs` from dir; records[i] is set when run i's file exists.
std::vector<std::optional<RunRecord>> load_finished(const std::string& dir,
                                                    const std::vector<RunSpec>& runs) {
  std::vector<std::optional<RunRecord>> out(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string path = run_file(dir, runs[i].index);
    if (!file_exists(path)) continue;
    RunRecord r = read_run_record(path);
    const RunSpec& s = runs[i];
    require(r.spec.index == s.index && r.spec.method == s.method && r.spec.env == s.env &&
                r.spec.n == s.n && r.spec.run == s.run && r.spec.scene_seed == s.scene_seed &&
                r.spec.method_seed == s.method_seed && r.spec.max_steps == s.max_steps,
            path + ": this run record does not belong to the study in " + dir);
    out[i] = std::move(r);
  }
  return out;
}

std::string format_duration(double s) {
  char buf[32];
  const long t = static_cast<long>(std::lround(s));
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

}  // namespace

StudyResult run_study(const StudySettings& settings, const MethodRegistry& registry,
                      const Scorer& scorer, const ExecutionOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start_time = Clock::now();
  validate(settings);
  require(options.jobs >= 1, "--jobs must be at least 1");
  require(!options.out_dir.empty(), "a study needs an output directory (--out)");

  std::map<std::string, Method> methods;
  std::vector<Method> method_list;
  for (const std::string& name : settings.methods) {
    Method m = registry.resolve(name);
    if (settings.kind == StudyKind::kTable3)
      require(m.is_rollout, "table3 needs rollouts (success steps); method '" + name +
                                "' only makes a formation");
    methods[name] = m;
    method_list.push_back(m);
  }
  const json study = study_json(settings, method_list, scorer);

  const std::string dir = options.out_dir;
  const std::string study_path = join_path(dir, "study.json");
  make_directories(join_path(dir, "runs"));
  const StudyLock lock(dir);  // before anything is read or written: one study per directory
  if (file_exists(study_path)) {
    require(options.resume, dir +
                                ": already holds a study; pass --resume to continue it or "
                                "choose another --out");
    const json stored = read_json_file(study_path);
    const std::string diff =
        first_difference(comparable_part(stored, false), comparable_part(study, false), "");
    require(diff.empty(), study_path + ": --resume with different settings (" + diff +
                              " differs); rerun with the original settings or another --out");
  } else {
    write_file_durably(study_path, study.dump(2) + "\n");
  }

  if (options.resume) {
    // Leftovers of a write cut short by SIGKILL or a crash; the finished files are intact.
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(join_path(dir, "runs"), ec))
      if (e.path().filename().string().find(".tmp.") != std::string::npos)
        std::filesystem::remove(e.path(), ec);
  }
  const std::vector<RunSpec> runs = shard_runs(plan_study(settings), settings.shard);
  std::vector<std::optional<RunRecord>> slots = load_finished(dir, runs);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!slots[i]) todo.push_back(i);

  StudyResult result;
  result.planned = runs.size();
  result.resumed = runs.size() - todo.size();

  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mu;
  auto stopping = [&]() {
    return failed.load() || (options.stop != nullptr && options.stop->load());
  };
  auto worker = [&]() {
    while (!stopping()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) break;
      const std::size_t i = todo[k];
      try {
        RunRecord r = run_one(runs[i], methods.at(runs[i].method), scorer, runs[i].run == 0);
        write_file_durably(run_file(dir, runs[i].index), record_to_json(r).dump() + "\n");
        {
          std::lock_guard<std::mutex> lock(mu);
          slots[i] = std::move(r);
        }
        done.fetch_add(1);
        if (options.run_delay_ms > 0)
          std::this_thread::sleep_for(std::chrono::milliseconds(options.run_delay_ms));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const int threads = std::max(1, std::min<int>(options.jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads && !todo.empty(); ++t) pool.emplace_back(worker);

  if (options.progress && !todo.empty()) {
    // Redraw at most a few times a second; the ETA extrapolates this session's rate.
    while (done.load() < todo.size() && !stopping()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const std::size_t d = done.load();
      const double elapsed = std::chrono::duration<double>(Clock::now() - start_time).count();
      std::string eta = "--";
      if (d > 0) eta = format_duration(elapsed / d * (todo.size() - d));
      std::fprintf(stderr, "\r%s: %zu/%zu runs done (%zu resumed), ETA %s   ",
                   study_kind_name(settings.kind).c_str(), result.resumed + d, runs.size(),
                   result.resumed, eta.c_str());
      std::fflush(stderr);
    }
  }
  for (std::thread& t : pool) t.join();
  if (options.progress && !todo.empty()) std::fprintf(stderr, "\n");
  if (error) std::rethrow_exception(error);

  result.executed = done.load();
  for (auto& s : slots)
    if (s) result.records.push_back(std::move(*s));
  result.complete = result.records.size() == runs.size();
  if (result.complete) write_outputs(dir, study, settings, result.records);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start_time).count();
  return result;
}

StoredStudy read_study_dir(const std::string& dir) {
  const std::string path = join_path(dir, "study.json");
  require(file_exists(path), dir + ": no study.json (not a formbench study directory)");
  StoredStudy s;
  s.study = read_json_file(path);
  require(s.study.is_object() && s.study.contains("settings"), path + ": no \"settings\" object");
  s.settings = settings_from_json(s.study.at("settings"), path);
  const std::vector<RunSpec> runs = shard_runs(plan_study(s.settings), s.settings.shard);
  for (auto& r : load_finished(dir, runs))
    if (r) s.records.push_back(std::move(*r));
  return s;
}

void merge_shards(const std::string& out_dir, const std::vector<std::string>& shard_dirs) {
  require(!shard_dirs.empty(), "merge needs at least one shard directory");
  std::vector<StoredStudy> shards;
  for (const std::string& d : shard_dirs) {
    require(std::filesystem::weakly_canonical(d) != std::filesystem::weakly_canonical(out_dir),
            d + ": the merge output must be a new directory, not one of the shards");
    shards.push_back(read_study_dir(d));
  }
  const json reference = comparable_part(shards[0].study, true);
  const int count = shards[0].settings.shard.count;
  std::vector<bool> seen(static_cast<std::size_t>(count), false);
  std::vector<RunRecord> all;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const StoredStudy& s = shards[k];
    const std::string diff = first_difference(reference, comparable_part(s.study, true), "");
    require(diff.empty(), shard_dirs[k] + ": belongs to a different study than " + shard_dirs[0] +
                              " (" + diff + " differs)");
    require(s.settings.shard.count == count,
            shard_dirs[k] + ": shard count differs from " + shard_dirs[0]);
    const auto idx = static_cast<std::size_t>(s.settings.shard.index);
    require(!seen[idx], shard_dirs[k] + ": shard " + std::to_string(idx) + "/" +
                            std::to_string(count) + " given twice");
    seen[idx] = true;
    const std::size_t expected = shard_runs(plan_study(s.settings), s.settings.shard).size();
    require(s.records.size() == expected,
            shard_dirs[k] + ": incomplete shard (" + std::to_string(s.records.size()) + " of " +
                std::to_string(expected) + " runs finished); finish it with --resume first");
    all.insert(all.end(), s.records.begin(), s.records.end());
  }
  for (int i = 0; i < count; ++i)
    require(seen[static_cast<std::size_t>(i)],
            "merge: shard " + std::to_string(i) + "/" + std::to_string(count) + " is missing");
  std::sort(all.begin(), all.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.spec.index < b.spec.index; });

  StudySettings settings = shards[0].settings;
  settings.shard = Shard{};
  json study = shards[0].study;
  study["settings"] = settings_to_json(settings);
  const std::string study_path = join_path(out_dir, "study.json");
  require(!file_exists(study_path),
          out_dir + ": already holds a study; merge into a new directory");
  make_directories(join_path(out_dir, "runs"));
  write_file_durably(study_path, study.dump(2) + "\n");
  for (const RunRecord& r : all)
    write_file_durably(run_file(out_dir, r.spec.index), record_to_json(r).dump() + "\n");
  write_outputs(out_dir, study, settings, all);
}

}  // namespace formbench::bench
