find_package(GTest REQUIRED)
include(GoogleTest)

# formbench_add_test(name sources... LIBS libs...): one GoogleTest executable, its tests
# registered with ctest individually.
function(formbench_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main formbench_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    FORMBENCH_BINARY="$<TARGET_FILE:formbench>"
    FORMBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} formbench)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(lib)
add_subdirectory(milp)
add_subdirectory(baselines)
add_subdirectory(policy)
add_subdirectory(bench)
add_subdirectory(fuzz)
