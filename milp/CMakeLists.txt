# formbench::milp — the L1-closest balanced formation: own LP solver and branch-and-bound.
# Depends on: formbench::lib; Eigen (dense basis inverse of the dual simplex); GMP/gmpxx
# (exact rational certification: re-solve of the incumbent's basis, Neumaier-Shcherbina bounds).
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
# Ipopt (coinor-libipopt-dev): the local NLP solver of the Euclidean polish (euclidean_polish.h).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(formbench_milp
  src/dual_simplex.cc
  src/formation.cc
  src/search.cc
  src/cluster_cuts.cc
  src/symmetry.cc
  src/node_lp.cc
  src/parallel.cc
  src/branching.cc
  src/certification.cc
  src/debug_solution.cc
  src/heuristics.cc
  src/cuts.cc
  src/packing.cc
  src/lattice.cc
  src/propagation.cc
  src/exact.cc
  src/exact_lp.cc
  src/rounding.cc
  src/export.cc
  src/cbc.cc
  src/instances.cc
  src/euclidean_polish.cc
)
add_library(formbench::milp ALIAS formbench_milp)
target_include_directories(formbench_milp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_milp PUBLIC cxx_std_17)
target_link_libraries(formbench_milp PUBLIC formbench::lib Eigen3::Eigen
  PRIVATE PkgConfig::GMPXX PkgConfig::IPOPT Threads::Threads formbench_warnings)
