# libFuzzer targets, one per input format formbench reads (scripts/fuzz.sh builds and runs them;
# .ci/run replays the committed corpus). Configured with -DFORMBENCH_FUZZ=ON and clang, in its own
# build directory (build-fuzz). The top-level CMakeLists compiles everything with ASan + UBSan and
# -fsanitize=fuzzer-no-link (coverage feedback from formbench's libraries); each target links
# libFuzzer's main with -fsanitize=fuzzer and only the libraries it needs.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORMBENCH_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

# formbench_add_fuzzer(name libs...): fuzz_<name> from fuzz_<name>.cc.
set(FORMBENCH_FUZZERS "")
function(formbench_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} formbench_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE FORMBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  set(FORMBENCH_FUZZERS ${FORMBENCH_FUZZERS} fuzz_${name} PARENT_SCOPE)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
foreach(t ${FORMBENCH_FUZZ_TARGETS})
  formbench_add_fuzzer(${t} ${FORMBENCH_FUZZ_LIBS_${t}})
endforeach()

add_custom_target(fuzzers DEPENDS ${FORMBENCH_FUZZERS})
