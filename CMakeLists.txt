cmake_minimum_required(VERSION 3.20)
project(formbench VERSION 0.1.0 LANGUAGES CXX)

# Tests, tools and benchmarks build only when formbench is the top-level project.
set(FORMBENCH_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FORMBENCH_TOP_LEVEL ON)
endif()
option(FORMBENCH_BUILD_TESTS "Build the GoogleTest suite" ${FORMBENCH_TOP_LEVEL})
option(FORMBENCH_EXPENSIVE_CHECKS "Enable expensive postconditions (brute-force checks)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, when installed, makes rebuilds in several checkouts cheap (set CCACHE_BASEDIR to the
# folder above them to share hits); FORMBENCH_CCACHE=OFF turns it off.
option(FORMBENCH_CCACHE "Compile through ccache when it is installed" ON)
find_program(FORMBENCH_CCACHE_PROGRAM ccache)
if(FORMBENCH_CCACHE AND FORMBENCH_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FORMBENCH_CCACHE_PROGRAM})
endif()

# Sanitizer build (AddressSanitizer + UndefinedBehaviorSanitizer) of everything: formbench's
# libraries, the binary, the tests. Any UB report aborts (-fno-sanitize-recover), so ctest sees a
# failure. Build it in its own directory: `make test-asan` (build-asan/). FORMBENCH_FUZZ builds the
# libFuzzer targets of fuzz/ (clang only; `scripts/fuzz.sh`, build-fuzz/).
option(FORMBENCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(FORMBENCH_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(FORMBENCH_SANITIZE OR FORMBENCH_FUZZ)
  set(FORMBENCH_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  # -g1: line tables only, so reports name file:line without the cost of full debug info.
  add_compile_options(${FORMBENCH_SANITIZER_FLAGS} -g1)
  add_link_options(${FORMBENCH_SANITIZER_FLAGS})
endif()
if(FORMBENCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent code everywhere: the static module libraries are linked into the Python
# extension (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(FORMBENCH_PYTHON "Build the Python package when Python 3 headers and pybind11 are found" ON)
# Not in the sanitizer and fuzz builds: an ASan-instrumented extension module can only be loaded
# into a process whose first loaded library is the ASan runtime, and Debian's /usr/bin/python3 is
# not instrumented ("ASan runtime does not come first in initial library list"). Forcing it in with
# LD_PRELOAD would put the whole interpreter, numpy and torch under LeakSanitizer and report their
# allocations, not formbench's. The extension's C++ (lib, milp, baselines, policy, bench) is what
# the sanitized GoogleTest suite exercises; the Python bindings are tested by the normal build.
if(FORMBENCH_SANITIZE OR FORMBENCH_FUZZ)
  if(FORMBENCH_PYTHON)
    message(STATUS "formbench Python package: skipped in the sanitizer/fuzz build (see CMakeLists)")
  endif()
  set(FORMBENCH_PYTHON OFF)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# Warnings for formbench's own targets.
add_library(formbench_warnings INTERFACE)
target_compile_options(formbench_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(FORMBENCH_EXPENSIVE_CHECKS)
  target_compile_definitions(formbench_warnings INTERFACE FORMBENCH_EXPENSIVE_CHECKS=1)
endif()

# Module dependency graph (checked by the targets themselves):
#   lib       <- geometry, mass and load model, instances, SVG, RNG
#   milp      <- lib
#   baselines <- lib
#   policy    <- lib            (policy does not need milp)
#   bench     <- lib, milp, baselines, policy; builds the `formbench` binary
add_subdirectory(lib)
add_subdirectory(milp)
add_subdirectory(baselines)
add_subdirectory(policy)
add_subdirectory(bench)
include(cmake/install.cmake)

if(FORMBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package (python/); its pytest suites register with ctest when tests are on.
if(FORMBENCH_PYTHON)
  add_subdirectory(python)
endif()

if(FORMBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
