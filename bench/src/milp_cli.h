// Pieces shared by the MILP subcommands (cmd_optimal.cc: optimal, bench-polish;
// cmd_bench_milp.cc: bench-milp).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "formbench/milp/instances.h"

namespace formbench::cli {

nlohmann::json finite_or_null(double v);
// "3,5,10" -> {3, 5, 10}; InputError naming `what` for an empty list or an entry that is not an
// integer in [1, max_value].
std::vector<int> parse_int_list(const std::string& s, const std::string& what,
                                int max_value = 1000000);
// "rect,star" -> the benchmark footprint shapes (InputError on an unknown name or an empty list).
std::vector<milp::InstanceShape> parse_shape_list(const std::string& list);
// Median (NaN when empty).
double median(std::vector<double> v);
void add_bench_milp_command(CLI::App& app, Action* action);  // cmd_bench_milp.cc

}  // namespace formbench::cli
