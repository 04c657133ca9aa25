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

# Policy runner benchmark (formbench::policy vs PyTorch); run by hand, never from ctest.
add_executable(formbench_policy_bench policy_bench.cc)
target_link_libraries(formbench_policy_bench PRIVATE formbench::policy fmt::fmt formbench_warnings)
target_compile_definitions(formbench_policy_bench PRIVATE FORMBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(FORMBENCH_POLICY_NATIVE AND FORMBENCH_HAS_MARCH_NATIVE)
  # Its GEMM-peak probe must use the same instruction set as the actor it is compared with.
  target_compile_options(formbench_policy_bench PRIVATE -march=native -Wno-maybe-uninitialized)
  target_compile_definitions(formbench_policy_bench PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
endif()
