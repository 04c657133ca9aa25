# Replays of the fuzz corpora (fuzz/corpus/TARGET/) with every compiler, through the fuzz
# targets' own entry points (fuzz/fuzz_TARGET.cc) and tests/fuzz/replay_main.cc instead of
# libFuzzer. In the sanitizer build (make test-asan) these run under ASan + UBSan too.
function(formbench_add_fuzz_replay name)
  add_executable(fuzz_replay_${name} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${name}.cc replay_main.cc)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${ARGN} formbench_warnings)
  target_include_directories(fuzz_replay_${name} PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  target_compile_definitions(fuzz_replay_${name} PRIVATE FORMBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_replay.${name}
           COMMAND fuzz_replay_${name} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
  set_tests_properties(fuzz_replay.${name} PROPERTIES TIMEOUT 300)
endfunction()

include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
foreach(t ${FORMBENCH_FUZZ_TARGETS})
  formbench_add_fuzz_replay(${t} ${FORMBENCH_FUZZ_LIBS_${t}})
endforeach()
