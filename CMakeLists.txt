cmake_minimum_required(VERSION 3.22)
project(pgdvio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(PGDVIO_CCACHE ccache)
if(PGDVIO_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PGDVIO_CCACHE})
endif()

# ROS1 bag packages pull ament through pluginlib, which needs Debian's own Python.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian python for ament" FORCE)
endif()

option(PGDVIO_BUILD_TESTS "Build the test suite" ON)
option(PGDVIO_BUILD_BENCH "Build the benchmarks" ON)
# Asserts stay on in every build type: PGDVIO_ASSERT is the project's own macro.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(OpenCVModules)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Shared compile settings for every project target.
add_library(pgdvio_warnings INTERFACE)
target_compile_options(pgdvio_warnings INTERFACE -Wall -Wextra)
add_library(pgdvio::warnings ALIAS pgdvio_warnings)

# Libraries follow the pipeline's arrows: core <- imu <- state <- points/planes <- drift <- estimator;
# io, sim, eval, report depend on core only.
add_subdirectory(src/core)
add_subdirectory(src/imu)
add_subdirectory(src/state)
add_subdirectory(src/points)
add_subdirectory(src/planes)
add_subdirectory(src/drift)
add_subdirectory(src/estimator)
add_subdirectory(src/io)
add_subdirectory(src/sim)
add_subdirectory(src/eval)
add_subdirectory(src/report)
add_subdirectory(src/suite)
add_subdirectory(src/app)

if(PGDVIO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(PGDVIO_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
