// Placeholder until the policy module lands; keeps the target non-empty.
namespace formbench {
int policy_module_placeholder = 0;
}
