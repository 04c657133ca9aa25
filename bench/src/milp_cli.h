// Pieces shared by the MILP subcommands (cmd_optimal.cc: optimal, bench-polish;
// cmd_bench_milp.cc: bench-milp).
#pragma once

#include <functional>
#include <iosfwd>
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
// Throws InputError unless path can be written as a regular file: its directory exists and is
// writable, and it is not an existing directory, device, FIFO or socket.
void check_output_path(const std::string& path, const std::string& what);
// Streams text to path through a temporary file in the same directory and renames it into
// place (a crash never leaves a partial file; only regular files are replaced). InputError
// naming path on failure.
void write_stream_atomically(const std::string& path,
                             const std::function<void(std::ostream&)>& write);

void add_bench_milp_command(CLI::App& app, Action* action);  // cmd_bench_milp.cc

}  // namespace formbench::cli
