// The formbench command line. Bad input of any kind ends with one line on stderr and exit
// code 2; solver outcomes (infeasible, time limit) are results, not errors.
#include <iostream>
#include <string>

#include "cli_common.h"
#include "formbench/lib/error.h"

int main(int argc, char** argv) {
  using namespace formbench;
  CLI::App app{"formbench: exact evaluation of load-bearing robot formations"};
  app.set_version_flag("--version", FORMBENCH_VERSION);
  app.require_subcommand(1);
  cli::Action action;
  cli::add_scene_commands(app, &action);
  cli::add_milp_commands(app, &action);
  cli::add_baseline_commands(app, &action);
  cli::add_policy_commands(app, &action);
  cli::add_bench_commands(app, &action);
  cli::add_scenes_commands(app, &action);
  cli::add_train_commands(app, &action);
  cli::add_simulate_commands(app, &action);
  cli::check_unsigned_options(app);
  cli::check_output_options(app);
  // CLI11 reports a misspelt subcommand as "A subcommand is required": name it instead.
  {
    CLI::App* level = &app;
    for (int i = 1; i < argc && !level->get_subcommands({}).empty(); ++i) {
      const std::string word = argv[i];
      if (word.empty() || word[0] == '-') break;
      CLI::App* next = nullptr;
      for (CLI::App* sub : level->get_subcommands({}))
        if (sub->check_name(word)) next = sub;
      if (next == nullptr) {
        std::cerr << "formbench: unknown subcommand '" << word << "'"
                  << (level == &app ? std::string() : " of " + level->get_name()) << " (see --help)"
                  << std::endl;
        return 2;
      }
      level = next;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Usage errors are bad input too: one line, exit 2.
    std::cerr << "formbench: " << e.what() << " (see --help)" << std::endl;
    return 2;
  }
  try {
    return action ? action() : 2;
  } catch (const InputError& e) {
    std::cerr << "formbench: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "formbench: internal error: " << e.what() << std::endl;
    return 3;
  }
}
