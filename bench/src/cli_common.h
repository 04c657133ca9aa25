// Shared pieces of the formbench command line: subcommand registration, output format, JSON
// printing. Each cmd_*.cc file adds its subcommands through one add_*_commands function.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace formbench {
struct LoadResult;
namespace bench {
class MethodRegistry;
struct StudySettings;
}  // namespace bench
}  // namespace formbench

namespace formbench::cli {

// What a chosen subcommand does after parsing; returns the process exit code.
using Action = std::function<int()>;

enum class Format { kText, kJson };

// Adds `--format text|json` to cmd.
void add_format_option(CLI::App* cmd, Format* format);
// Prints exactly one JSON object on stdout (pretty, newline-terminated).
void print_json(const nlohmann::json& j);
// Adds a check to every --seed and --index option of app and its subcommands, at any depth:
// they are unsigned 64-bit, and CLI11 would wrap "-1" to 2^64 - 1 and saturate values beyond
// 2^64 - 1 silently, so that different seeds on the command line gave the same runs. The
// check accepts only decimal digits whose value fits in 64 bits.
void check_unsigned_options(CLI::App& app);
// Adds a check to every output option of app and its subcommands, at any depth (--out, --svg,
// --csv, --export-lp, --export-mps), so that a path that cannot be written is refused when the
// command line is parsed, before any work: a file output must be absent or a regular file in a
// writable directory (check_output_path of formbench/lib/io.h: never a device, FIFO, directory
// or symlink); an output directory ("Output directory..." options) must not be another kind of
// file.
void check_output_options(CLI::App& app);
// Sets *action to run when cmd is the chosen subcommand.
void on_run(CLI::App* cmd, Action* action, Action run);

// The load metrics of SPEC §7 (`loads`, `inside`, `s_load`, `tau_s`, `max_load_diff`, `success`,
// plus `num_inside` and `strict_success`) as a JSON object.
nlohmann::json load_metrics_json(const LoadResult& r);

void add_scene_commands(CLI::App& app, Action* action);     // scene, load
void add_milp_commands(CLI::App& app, Action* action);      // optimal
void add_baseline_commands(CLI::App& app, Action* action);  // formation
void add_policy_commands(CLI::App& app, Action* action);    // act, eval, tune
void add_bench_commands(CLI::App& app, Action* action);  // table3, table4, render, compare, merge
void add_train_commands(CLI::App& app, Action* action);  // train
void add_simulate_commands(CLI::App& app, Action* action);  // simulate
void add_scenes_commands(CLI::App& app, Action* action);    // scenes (cmd_scenes.cc)
// The `file:PATH` method family (formations made in another simulator, cmd_scenes.cc), and the
// check of such files against a study's plan before it starts (InputError on a mismatch).
void register_file_methods(bench::MethodRegistry& registry);
void check_file_methods(const bench::StudySettings& settings);

}  // namespace formbench::cli
