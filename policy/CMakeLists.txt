# formbench::policy — VMAS-replica simulator, observations, MAPPO actor inference.
# Depends on: formbench::lib (not milp).
add_library(formbench_policy src/policy_placeholder.cc)
add_library(formbench::policy ALIAS formbench_policy)
target_include_directories(formbench_policy PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_policy PUBLIC cxx_std_17)
target_link_libraries(formbench_policy PUBLIC formbench::lib PRIVATE formbench_warnings)
