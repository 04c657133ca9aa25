# A project outside formbench that uses an installed formbench through its CMake package
# (issue 12). Built by .ci/run against `cmake --install build --prefix <tmp>`:
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<tmp>
cmake_minimum_required(VERSION 3.20)
project(formbench_consumer LANGUAGES CXX)
find_package(formbench 0.1 CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE formbench::milp formbench::baselines formbench::policy)
