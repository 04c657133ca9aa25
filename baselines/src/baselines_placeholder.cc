// Placeholder until the baselines module lands; keeps the target non-empty.
namespace formbench {
int baselines_module_placeholder = 0;
}
