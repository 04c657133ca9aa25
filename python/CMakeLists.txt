# The Python package `formbench` (issue 12): a pybind11 extension formbench._core over lib, milp,
# baselines, policy and the harness's seeds/scorer, plus the pure-Python package around it.
# Built when Python 3's headers and pybind11 (Debian python3-dev, pybind11-dev) are found; the
# package is assembled in ${CMAKE_BINARY_DIR}/python, so
#     PYTHONPATH=build/python /usr/bin/python3 -c "import formbench"
# works from the build tree, and that folder is also what pip installs (python/README.md).
#
# The interpreter is /usr/bin/python3 by default (Debian's, with numpy and pytest): the python3
# first on PATH may be another one. Override with -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter of the Python package")
endif()
if(NOT DEFINED PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "formbench Python package: skipped (no Python 3 headers)")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "formbench Python package: skipped (pybind11 not found)")
  return()
endif()
message(STATUS "formbench Python package: ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
               "pybind11 ${pybind11_VERSION})")

set(FORMBENCH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(formbench_python MODULE
  src/module.cc
  src/bind_solvers.cc
  src/bind_policy.cc
  src/vec_env.cc
)
set_target_properties(formbench_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${FORMBENCH_PYTHON_DIR}/formbench)
target_link_libraries(formbench_python PRIVATE formbench::lib formbench::milp formbench::baselines
  formbench::policy formbench::bench fmt::fmt formbench_warnings)

# The pure-Python files, copied into the build tree (configure_file re-copies on change).
set(FORMBENCH_PYTHON_FILES
  formbench/__init__.py formbench/__init__.pyi formbench/py.typed formbench/studies.py
  setup.py pyproject.toml README.md)
foreach(f ${FORMBENCH_PYTHON_FILES})
  configure_file(${f} ${FORMBENCH_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# pytest suites (Debian python3-pytest), one ctest entry per file so ctest -j runs them apart.
# They import the package from the build tree and drive the real `formbench` binary for the
# Python-vs-CLI parity checks.
if(FORMBENCH_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
    RESULT_VARIABLE FORMBENCH_HAVE_PYTEST OUTPUT_QUIET ERROR_QUIET)
  if(FORMBENCH_HAVE_PYTEST EQUAL 0)
    file(GLOB FORMBENCH_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(t ${FORMBENCH_PYTESTS})
      get_filename_component(name ${t} NAME_WE)
      add_test(NAME python_${name}
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
      set_tests_properties(python_${name} PROPERTIES TIMEOUT 600
        ENVIRONMENT "PYTHONPATH=${FORMBENCH_PYTHON_DIR};FORMBENCH_BIN=$<TARGET_FILE:formbench>")
    endforeach()
  else()
    message(STATUS "formbench Python tests: skipped (${Python3_EXECUTABLE} lacks pytest or numpy)")
  endif()
endif()
