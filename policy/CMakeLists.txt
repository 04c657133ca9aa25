# formbench::policy — VMAS-replica simulator, observations, MAPPO actor inference, scripted
# controllers. Depends on: formbench::lib (not milp); Eigen (actor GEMMs, float32);
# nlohmann-json (safetensors header, metadata); Threads (parallel evaluation); NLopt (derivative-
# free tuning of the scripted controller's gains, `formbench tune`).
option(FORMBENCH_POLICY_NATIVE
  "Compile the actor's GEMM translation unit for this machine's vector instructions (-march=native)" ON)

add_library(formbench_policy
  src/safetensors.cc
  src/actor.cc
  src/policy_file.cc
  src/world.cc
  src/observation.cc
  src/episode.cc
  src/scripted.cc
  src/tune.cc
  src/ppo.cc
  src/train.cc
  src/vmas_case.cc
)
add_library(formbench::policy ALIAS formbench_policy)
target_include_directories(formbench_policy PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_policy PUBLIC cxx_std_17)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
target_link_libraries(formbench_policy PUBLIC formbench::lib Threads::Threads
  PRIVATE PkgConfig::NLOPT fmt::fmt formbench_warnings)
# Only actor.cc touches float32 Eigen; it alone is built for the host's SIMD width. Pinning
# EIGEN_MAX_ALIGN_BYTES to 16 keeps its heap-alignment convention identical to the other
# translation units (which are built for the baseline x86-64 ISA), so no ODR-visible Eigen
# allocation routine differs between them. GCC 12 warns falsely (maybe-uninitialized) inside its
# own avx512fintrin.h when Eigen uses AVX-512, so that warning is off for this file only.
if(FORMBENCH_POLICY_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native FORMBENCH_HAS_MARCH_NATIVE)
  if(FORMBENCH_HAS_MARCH_NATIVE)
    set_source_files_properties(src/actor.cc src/ppo.cc PROPERTIES
      COMPILE_OPTIONS "-march=native;-Wno-maybe-uninitialized" COMPILE_DEFINITIONS "EIGEN_MAX_ALIGN_BYTES=16")
  endif()
endif()
