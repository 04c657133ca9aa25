# formbench::bench — the `formbench` command line and the benchmark harness.
# Depends on: lib, milp, baselines, policy; CLI11 and fmt.
add_executable(formbench
  src/main.cc
  src/cli_common.cc
  src/cmd_scene.cc
  src/cmd_optimal.cc
  src/cmd_formation.cc
  src/cmd_policy.cc
  src/cmd_bench.cc
)
target_include_directories(formbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formbench PRIVATE formbench::lib formbench::milp formbench::baselines
  formbench::policy CLI11::CLI11 fmt::fmt Threads::Threads formbench_warnings)
target_compile_definitions(formbench PRIVATE FORMBENCH_VERSION="${PROJECT_VERSION}")

# bench_baselines: timing and Table IV load metrics of the geometric baselines.
add_executable(bench_baselines src/bench_baselines.cc)
target_link_libraries(bench_baselines PRIVATE formbench::lib formbench::baselines CLI11::CLI11
  formbench_warnings)
