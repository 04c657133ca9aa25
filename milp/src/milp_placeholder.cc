// Placeholder until the milp module lands; keeps the target non-empty.
namespace formbench {
int milp_module_placeholder = 0;
}
