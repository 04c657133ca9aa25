# formbench::bench — the benchmark harness (study runner, reports, comparison, figures) and the
# `formbench` command line.
# Depends on: lib, milp, baselines, policy; nlohmann-json (records, summaries), fmt (shortest
# round-trip number formatting in runs.csv), CLI11 (command line), Threads (--jobs).

# The git revision is captured on every build (not only at configure time), so summary.json
# names the commit that produced it.
set(FORMBENCH_GIT_REVISION_CC ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cc)
add_custom_target(formbench_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${FORMBENCH_GIT_REVISION_CC}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${FORMBENCH_GIT_REVISION_CC}
  COMMENT "Recording the git revision")

add_library(formbench_bench
  src/study.cc
  src/store.cc
  src/record_check.cc
  src/report.cc
  src/compare.cc
  src/figures.cc
  src/version.cc
  ${FORMBENCH_GIT_REVISION_CC}
)
add_library(formbench::bench ALIAS formbench_bench)
add_dependencies(formbench_bench formbench_git_revision)
target_include_directories(formbench_bench PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_bench PUBLIC cxx_std_17)
target_link_libraries(formbench_bench
  PUBLIC formbench::lib nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE fmt::fmt formbench_warnings)
target_compile_definitions(formbench_bench PRIVATE FORMBENCH_VERSION="${PROJECT_VERSION}")

add_executable(formbench
  src/main.cc
  src/cli_common.cc
  src/cmd_scene.cc
  src/cmd_optimal.cc
  src/cmd_bench_milp.cc
  src/cmd_formation.cc
  src/cmd_policy.cc
  src/cmd_train.cc
  src/cmd_bench.cc
  src/cmd_scenes.cc
  src/cmd_simulate.cc
)
target_include_directories(formbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formbench PRIVATE formbench::bench formbench::lib formbench::milp
  formbench::baselines formbench::policy CLI11::CLI11 fmt::fmt Threads::Threads formbench_warnings)
target_compile_definitions(formbench PRIVATE FORMBENCH_VERSION="${PROJECT_VERSION}")

# bench_baselines: timing and Table IV load metrics of the geometric baselines.
add_executable(bench_baselines src/bench_baselines.cc)
target_link_libraries(bench_baselines PRIVATE formbench::lib formbench::baselines CLI11::CLI11
  formbench_warnings)

# Policy runner benchmark (formbench::policy vs PyTorch); run by hand, never from ctest.
add_executable(formbench_policy_bench policy_bench.cc)
target_link_libraries(formbench_policy_bench PRIVATE formbench::policy fmt::fmt formbench_warnings)
target_compile_definitions(formbench_policy_bench PRIVATE FORMBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(FORMBENCH_POLICY_NATIVE AND FORMBENCH_HAS_MARCH_NATIVE)
  # Its GEMM-peak probe must use the same instruction set as the actor it is compared with.
  target_compile_options(formbench_policy_bench PRIVATE -march=native -Wno-maybe-uninitialized)
  target_compile_definitions(formbench_policy_bench PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
endif()

# The sanitizer build (make test-asan, a CI stage) builds what the test suite runs: the two
# hand-run benchmarks above are not built by default there (`cmake --build build-asan --target
# bench_baselines` still builds one).
if(FORMBENCH_SANITIZE)
  set_target_properties(bench_baselines formbench_policy_bench PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
