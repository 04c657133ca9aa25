// The study runner behind `formbench table3` and `formbench table4` (SPEC §6, paper §IV-D and
// §V): a study is a list of run specs (method x environment x team size x run index), each run
// produces one flat record of metrics, and the records become the tables, CSV files and
// summary of report.h.
//
// Pipeline of one run: scene from its seed -> method (a formation, or a rollout that ends in
// one) -> load metrics of the final formation (lib's load model, SPEC §2) -> L1 score (a
// pluggable scorer; the MILP of SPEC §3 when available) -> RunRecord.
//
// Determinism: every seed is derived from the study seed and the run's coordinates, never from
// the order in which threads pick runs, so a study gives the same records for any --jobs.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/scene.h"
#include "formbench/lib/vec2.h"

namespace formbench::bench {

// Which of the paper's tables a study reproduces: Table III (SR and MES of a controller per
// environment E1-E5 and N) or Table IV (L1 cost, success rate and S_load per method and N on
// rectangle-union footprints with shifted CoM).
enum class StudyKind { kTable3, kTable4 };

// "table3" or "table4".
std::string study_kind_name(StudyKind kind);

// A deterministic slice of a study: the runs whose plan index i satisfies i % count == index.
// Round-robin rather than contiguous blocks, so every shard gets a share of the slow large-N
// runs. index is 0-based (a Slurm array --array=0-(count-1) passes $SLURM_ARRAY_TASK_ID).
struct Shard {
  int index = 0;
  int count = 1;
  bool operator==(const Shard& o) const { return index == o.index && count == o.count; }
};

// Parses "i/n" with 0 <= i < n; throws InputError with a one-line message otherwise.
Shard parse_shard(const std::string& text);

// Every setting that changes a study's numbers. Thread count, output directory and progress
// display are execution options (ExecutionOptions), not settings: they never change a result.
struct StudySettings {
  StudyKind kind = StudyKind::kTable4;
  std::vector<std::string> methods;  // registry names, e.g. "start", "random", "policy:FILE"
  std::vector<int> ns;               // team sizes N
  std::vector<Env> envs;             // Table IV: {kTable4}; Table III: a subset of E1..E5
  int runs = 100;                    // R runs per (method, env, N) cell
  std::uint64_t seed = 1;            // study seed; every run seed derives from it
  int max_steps = 400;               // rollout length limit (Table III; SPEC §5)
  Shard shard{};
  // Rollouts end at their first successful step, whose formation is scored (the SR/MES
  // protocol); false (--no-stop): every rollout runs to max_steps and the last step's
  // formation is scored, so success_rate becomes the sustained-success rate.
  bool stop_at_success = true;
  // Table IV protocol knobs (defaults: the paper's Table IV as formbench reads it): the object
  // size P_s multiplied by object_scale, the CoM-shift sigma by com_shift_scale, and the object
  // at a random pose (SceneSettings::random_object_pose).
  double object_scale = 1.0;
  double com_shift_scale = 1.0;
  bool random_object_pose = false;
};

// The scene generator's settings of a study (the Table IV protocol knobs applied).
SceneSettings scene_settings(const StudySettings& s);
// The protocol of a study as JSON, every knob (recorded in summary.json): stop_at_success,
// object_scale, com_shift_scale, random_object_pose.
nlohmann::json protocol_to_json(const StudySettings& s);

// Throws InputError when a setting is out of range (no methods, N < 1, runs < 1, ...).
void validate(const StudySettings& s);

// The settings as JSON (the part of summary.json and study.json that a resume must match). The
// protocol fields appear only when they differ from their defaults, so studies made before
// they existed (and baselines such as results/ci) keep identical settings.
nlohmann::json settings_to_json(const StudySettings& s);
// Inverse of settings_to_json; source names the file in error messages.
StudySettings settings_from_json(const nlohmann::json& j, const std::string& source);

// One run of a study.
struct RunSpec {
  std::size_t index = 0;  // position in the full, unsharded plan (the row order of runs.csv)
  std::string method;
  Env env = Env::kTable4;
  int n = 0;
  int run = 0;                    // 0 .. runs-1 within its cell
  std::uint64_t scene_seed = 0;   // scene (footprint, CoM, obstacles, start positions)
  std::uint64_t method_seed = 0;  // the method's own randomness
  int max_steps = 0;              // rollout length limit
  bool stop_at_success = true;    // StudySettings::stop_at_success
  SceneSettings scene{};          // scene_settings(study settings)
};

// Seed of the scene of run `run` for (env, n): SplitMix64 stream mixing of the study seed with
// the environment, then N, then the run index (Rng::stream at each level, first 64 bits). It
// does not depend on the method, so every method of a cell sees the same footprint, CoM and
// start positions (SPEC §4: "methods that move robots start from the same seeded random start
// positions").
std::uint64_t derive_scene_seed(std::uint64_t study_seed, Env env, int n, int run);

// Seed of a method's own randomness in a run: Rng::stream(scene_seed, FNV-1a hash of the
// method name), so two methods never share a random stream by accident.
std::uint64_t derive_method_seed(std::uint64_t scene_seed, const std::string& method);

// The full plan in its fixed order: for each env, each N, each method, each run. Indices are
// 0 .. size-1 in that order. Ignores the shard.
std::vector<RunSpec> plan_study(const StudySettings& s);

// The runs of plan that belong to shard, in plan order.
std::vector<RunSpec> shard_runs(const std::vector<RunSpec>& plan, Shard shard);

// ---------------------------------------------------------------------------------------------
// Methods.

// What a method returns for one run. Static formation methods (Random, DUD+EM, CCVT, "start")
// fill only formation; rollouts (policies, scripted controllers) also fill the step fields.
struct MethodOutcome {
  std::vector<Vec2> formation;                // final positions, robot order, exactly N entries
  bool rollout = false;                       // true when the fields below are meaningful
  std::optional<int> success_step;            // first step at which success (SPEC §2) held
  int steps = 0;                              // steps simulated
  std::vector<std::vector<Vec2>> trajectory;  // optional: per robot, its position per step
};

// A static formation method: fn(run, scene) -> final formation (N positions). It must be
// deterministic for (run.method_seed, scene) and safe to call from several threads at once.
using FormationFn = std::function<std::vector<Vec2>(const RunSpec&, const Scene&)>;
// A rollout: fn(run, scene) -> outcome with the step fields filled, at most run.max_steps steps.
// Same determinism and thread-safety contract as FormationFn.
using RolloutFn = std::function<MethodOutcome(const RunSpec&, const Scene&)>;

// A resolved method, ready to run.
struct Method {
  std::string name;
  RolloutFn run;
  bool is_rollout = false;     // Table III needs rollouts (success steps)
  nlohmann::json description;  // recorded in summary.json: parameters, weights file, physics
};

// Builds the method for a parameterised name "family:argument" (e.g. "policy:weights.st").
// Called once per study, so it may load files; throws InputError on a bad argument.
using MethodFactory = std::function<Method(const std::string& argument)>;

// Method names to implementations. The CLI starts from builtin_registry() and adds the
// modules' methods (bench/src/methods.cc), so a new method plugs in with one call.
class MethodRegistry {
 public:
  // Registers a static formation method under an exact name.
  void register_method(const std::string& name, FormationFn fn,
                       nlohmann::json description = nlohmann::json::object());
  // Registers a rollout under an exact name.
  void register_rollout(const std::string& name, RolloutFn fn,
                        nlohmann::json description = nlohmann::json::object());
  // Registers a family of parameterised names "prefix:argument".
  void register_family(const std::string& prefix, MethodFactory factory);
  // Registers a name (or "prefix:" for a family) that is known but cannot run in this build;
  // resolving it throws InputError(why), e.g. "random: needs the baselines module (not
  // available yet)".
  void register_unavailable(const std::string& name, const std::string& why);

  // The method for name; throws InputError for unknown or unavailable names.
  Method resolve(const std::string& name) const;
  // Every registered exact name and family ("prefix:..."), sorted.
  std::vector<std::string> names() const;

 private:
  std::map<std::string, Method> methods_;
  std::map<std::string, MethodFactory> families_;
  std::map<std::string, std::string> unavailable_;
};

// A registry with formbench's built-in reference method, which needs only lib:
//   "start": the robots' seeded start positions, unchanged, as the final formation. It is the
//   point every method that moves robots starts from (a reference for "how far did the method
//   get"), not a stand-in for any of the paper's methods. As a rollout (Table III) it is the
//   controller that never moves: success at step 0 when the start formation already succeeds,
//   otherwise never.
MethodRegistry builtin_registry();

// ---------------------------------------------------------------------------------------------
// Scoring: the L1 transport cost to the closest optimal formation (paper §IV-D, SPEC §3).

// The scorer's verdict on one final formation.
struct Score {
  std::string status = "unscored";  // "optimal" | "infeasible" | "time_limit" | "node_limit" |
                                    // "unscored" (no scorer in this build)
  double l1_cost = std::numeric_limits<double>::quiet_NaN();  // objective; NaN when none
  double bound = std::numeric_limits<double>::quiet_NaN();    // proven lower bound; NaN if none
  bool certified = false;     // the solver certified its answer (SPEC §3)
  std::vector<Vec2> optimal;  // the closest optimal formation, robot order (may be empty)
};

// fn(scene, formation) -> score. Spacing is 2 * scene.agent_radius (SPEC §3). Must be
// deterministic and thread-safe.
using ScoreFn = std::function<Score(const Scene&, const std::vector<Vec2>& formation)>;

struct Scorer {
  std::string name;
  ScoreFn fn;
  nlohmann::json description = nlohmann::json::object();  // recorded in summary.json
};

// The scorer of a build without the MILP: leaves L1 empty (NaN) with status "unscored".
Scorer unscored_scorer();

// ---------------------------------------------------------------------------------------------
// Records and execution.

// One row of runs.csv plus what figures need. Times are kept apart (timings.csv), so that
// runs.csv is reproducible byte for byte.
struct RunRecord {
  RunSpec spec;
  // Load metrics of the final formation (SPEC §2).
  int num_inside = 0;
  bool all_inside = false;
  bool success = false;         // the paper's criterion: all inside and S_load >= tau_s(N)
  bool strict_success = false;  // all inside and max L - min L <= 0.15
  double s_load = 0;
  double tau_s = 0;
  double max_load_diff = 0;
  // Rollout fields (empty for static methods).
  bool rollout = false;
  std::optional<int> success_step;
  int steps = 0;
  // L1 score.
  Score score;
  // Geometry for figures.
  std::vector<Vec2> formation;
  std::vector<std::vector<Vec2>> trajectory;  // kept only for figure runs (run 0)
  // Wall-clock seconds (timings.csv only).
  double method_seconds = 0;
  double score_seconds = 0;
};

// Runs one spec: generates its scene, calls the method, checks that it returned N finite
// positions (std::logic_error otherwise: a method bug, not bad input), computes the load
// metrics and the score. Keeps the trajectory when keep_trajectory is set.
RunRecord run_one(const RunSpec& spec, const Method& method, const Scorer& scorer,
                  bool keep_trajectory);

// A record as JSON (the per-run file DIR/runs/NNNNNNNN.json) and back. Doubles survive the
// round trip exactly; NaN is stored as null.
nlohmann::json record_to_json(const RunRecord& r);
RunRecord record_from_json(const nlohmann::json& j, const std::string& source);
// Reads one per-run file (as --resume, merge and render run do); InputError naming path.
RunRecord read_run_record(const std::string& path);

// How to execute a study; none of these change a result.
struct ExecutionOptions {
  int jobs = 1;                             // worker threads (>= 1)
  std::string out_dir;                      // DIR: study.json, runs/, and the outputs of report.h
  bool resume = false;                      // continue the study already in out_dir
  bool progress = false;                    // redraw "runs done, ETA" on stderr
  const std::atomic<bool>* stop = nullptr;  // when it becomes true, start no new run
  int run_delay_ms = 0;                     // testing aid: sleep this long after each run
};

struct StudyResult {
  std::vector<RunRecord> records;  // the shard's finished runs, in plan order
  std::size_t planned = 0;         // runs in this shard
  std::size_t resumed = 0;         // finished runs found on disk and skipped
  std::size_t executed = 0;        // runs computed by this call
  bool complete = false;           // every run of the shard is finished
  double wall_seconds = 0;
};

// Runs (the shard of) a study into options.out_dir. The directory gets study.json (settings,
// methods, scorer; written first) and one file per finished run under runs/, each written
// atomically and fsync'd as soon as the run completes, so an interruption loses no finished
// run. Without resume, a directory that already holds a study is refused (InputError); with
// resume, the stored study.json must equal this study's (InputError naming the first
// difference otherwise) and finished runs are loaded instead of recomputed. When the shard is
// complete, the outputs of report.h are written. Exceptions from methods are rethrown after
// the workers stop.
StudyResult run_study(const StudySettings& settings, const MethodRegistry& registry,
                      const Scorer& scorer, const ExecutionOptions& options);

// The study description stored in DIR/study.json: settings, method descriptions, scorer.
nlohmann::json study_json(const StudySettings& settings, const std::vector<Method>& methods,
                          const Scorer& scorer);

// Reads DIR/study.json and every finished run file of its shard; throws InputError when the
// directory holds no study or a run file is malformed. Runs not yet finished are absent.
struct StoredStudy {
  nlohmann::json study;
  StudySettings settings;
  std::vector<RunRecord> records;  // plan order
};
StoredStudy read_study_dir(const std::string& dir);

// Combines shard directories of one study into out_dir, writing exactly the files (study.json,
// runs/, outputs) the unsharded study would have written. Throws InputError when the shards
// belong to different studies, overlap, miss a shard, or are incomplete.
void merge_shards(const std::string& out_dir, const std::vector<std::string>& shard_dirs);

}  // namespace formbench::bench
