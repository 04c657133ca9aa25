// Subcommands of this group arrive with their module; none is registered yet.
#include "cli_common.h"

namespace formbench::cli {

void add_milp_commands(CLI::App& /*app*/, Action* /*action*/) {}

}  // namespace formbench::cli
