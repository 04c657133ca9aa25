# Tests of formbench::policy (the CLI tests run build/bin/formbench; the exporter test runs
# /usr/bin/python3 with Debian's python3-torch and skips, saying why, when torch is missing).
formbench_add_test(policy_tests
  safetensors_test.cc
  actor_test.cc
  world_test.cc
  observation_test.cc
  episode_test.cc
  vmas_reference_test.cc
  LIBS formbench::policy)
# MAPPO training: PyTorch-parity fixtures (tests/policy/fixtures/make_ppo_fixtures.py), GAE, Adam,
# determinism, --resume, the two-update smoke training.
formbench_add_test(policy_train_tests
  train_test.cc
  LIBS formbench::policy)
