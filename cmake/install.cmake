# `cmake --install` (issue 12): the module libraries, their public headers, the `formbench`
# binary and a CMake package, so that another project can
#     find_package(formbench CONFIG REQUIRED)
#     target_link_libraries(app PRIVATE formbench::milp formbench::policy)
# The libraries are static; their private dependencies (CGAL, GMP, Ipopt, NLopt, fmt) are
# link-only entries of the exported targets, so formbench-config.cmake finds them again
# (find_dependency, pkg-config). tests/consumer/ is the example project CI builds (.ci/run).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FORMBENCH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/formbench)
set_target_properties(formbench_lib PROPERTIES EXPORT_NAME lib)
set_target_properties(formbench_milp PROPERTIES EXPORT_NAME milp)
set_target_properties(formbench_baselines PROPERTIES EXPORT_NAME baselines)
set_target_properties(formbench_policy PROPERTIES EXPORT_NAME policy)
set_target_properties(formbench_bench PROPERTIES EXPORT_NAME bench)
# The warning flags are an INTERFACE target linked privately; static libraries list it as a
# link-only dependency, so it is exported too (it carries no link items).
set_target_properties(formbench_warnings PROPERTIES EXPORT_NAME warnings)

install(TARGETS formbench_warnings formbench_lib formbench_milp formbench_baselines
                formbench_policy formbench_bench
  EXPORT formbenchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS formbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(module lib milp baselines policy bench)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT formbenchTargets NAMESPACE formbench:: DESTINATION ${FORMBENCH_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/formbench-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/formbench-config.cmake
  INSTALL_DESTINATION ${FORMBENCH_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/formbench-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/formbench-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/formbench-config-version.cmake
  DESTINATION ${FORMBENCH_INSTALL_CMAKEDIR})
