#include "cli_common.h"

#include <iostream>
#include <map>

namespace formbench::cli {

void add_format_option(CLI::App* cmd, Format* format) {
  const std::map<std::string, Format> names{{"text", Format::kText}, {"json", Format::kJson}};
  cmd->add_option("--format", *format, "Output format: text (for people) or json (one object)")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

void on_run(CLI::App* cmd, Action* action, Action run) {
  cmd->callback([action, run]() { *action = run; });
}

}  // namespace formbench::cli
