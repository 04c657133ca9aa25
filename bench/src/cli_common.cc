#include "cli_common.h"

#include <filesystem>
#include <iostream>
#include <map>

#include "formbench/lib/error.h"
#include "formbench/lib/io.h"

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

void check_output_options(CLI::App& app) {
  static const CLI::Validator kOutputFile(
      [](std::string& path) -> std::string {
        try {
          check_output_path(path);
        } catch (const InputError& e) {
          return e.what();
        }
        return "";
      },
      "FILE");
  static const CLI::Validator kOutputDirectory(
      [](std::string& path) -> std::string {
        std::error_code ec;
        const auto st = std::filesystem::symlink_status(path, ec);
        if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st))
          return path + ": exists and is not a directory";
        return "";
      },
      "DIR");
  for (const char* name : {"--out", "--svg", "--csv", "--export-lp", "--export-mps"}) {
    CLI::Option* opt = app.get_option_no_throw(name);
    if (opt == nullptr) continue;
    const bool directory = opt->get_description().rfind("Output directory", 0) == 0;
    opt->check(directory ? kOutputDirectory : kOutputFile);
  }
  for (CLI::App* sub : app.get_subcommands({})) check_output_options(*sub);
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

void on_run(CLI::App* cmd, Action* action, Action run) {
  cmd->callback([action, run]() { *action = run; });
}

}  // namespace formbench::cli
