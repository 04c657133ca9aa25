# formbench::milp — the L1-closest balanced formation: own LP solver and branch-and-bound.
# Depends on: formbench::lib.
add_library(formbench_milp src/milp_placeholder.cc)
add_library(formbench::milp ALIAS formbench_milp)
target_include_directories(formbench_milp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_milp PUBLIC cxx_std_17)
target_link_libraries(formbench_milp PUBLIC formbench::lib PRIVATE formbench_warnings)
