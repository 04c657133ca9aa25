# formbench::baselines — Random, DUD+EM, equal-mass CVT. Depends on: formbench::lib.
add_library(formbench_baselines
  src/formation.cc
  src/random_formation.cc
  src/raster.cc
  src/dud_em.cc
  src/ccvt.cc
  src/figure.cc
)
add_library(formbench::baselines ALIAS formbench_baselines)
target_include_directories(formbench_baselines PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_baselines PUBLIC cxx_std_17)
target_link_libraries(formbench_baselines PUBLIC formbench::lib PRIVATE formbench_warnings)
