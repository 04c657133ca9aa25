#include "cli_common.h"

#include <iostream>
#include <map>

namespace formbench::cli {

void add_format_option(CLI::App* cmd, Format* format) {
  const std::map<std::string, Format> names{{"text", Format::kText}, {"json", Format::kJson}};
  cmd->add_option("--format", *format, "Output format: text (for people) or json (one object)")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
}

void check_unsigned_options(CLI::App& app) {
  static const CLI::Validator kUnsigned64(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        // 20 digits may still exceed 2^64 - 1 = 18446744073709551615 (also 20 digits).
        if (digits && (text.size() < 20 || text <= "18446744073709551615")) return "";
        return "'" + text + "' is not an integer in [0, 18446744073709551615]";
      },
      "UINT64");
  for (const char* name : {"--seed", "--index"})
    if (CLI::Option* opt = app.get_option_no_throw(name)) opt->check(kUnsigned64);
  for (CLI::App* sub : app.get_subcommands({})) check_unsigned_options(*sub);
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

void on_run(CLI::App* cmd, Action* action, Action run) {
  cmd->callback([action, run]() { *action = run; });
}

}  // namespace formbench::cli
