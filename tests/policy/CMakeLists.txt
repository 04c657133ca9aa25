# Tests of formbench::policy.
formbench_add_test(policy_tests
  safetensors_test.cc
  actor_test.cc
  LIBS formbench::policy)
