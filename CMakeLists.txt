cmake_minimum_required(VERSION 3.25)
project(jamflow VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes its C library

# Release unless the caller chose otherwise: jamflow is a number cruncher.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JAMFLOW_NATIVE "Optimise for this machine's CPU (-march=native); binaries then run only on similar CPUs" OFF)
option(JAMFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JAMFLOW_BUILD_TESTS "Build the GoogleTest suites" ON)
option(JAMFLOW_BUILD_BENCH "Build the Google Benchmark programs" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# One interface target carries the warning and optimisation flags for every jamflow target.
add_library(jamflow_options INTERFACE)
target_compile_options(jamflow_options INTERFACE -Wall -Wextra -Wpedantic)
if(JAMFLOW_NATIVE)
  target_compile_options(jamflow_options INTERFACE -march=native)
endif()
if(JAMFLOW_SANITIZE)
  target_compile_options(jamflow_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(jamflow_options INTERFACE -fsanitize=address,undefined)
endif()

# HDF5's CMake module gives variables, not a target: wrap them once.
add_library(jamflow_hdf5 INTERFACE)
target_include_directories(jamflow_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(jamflow_hdf5 INTERFACE ${HDF5_LIBRARIES})
target_compile_definitions(jamflow_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# Version, git commit and build type for `jamflow --version` and for the engine record of
# every run. The header is written at every build (cmake/write_version.cmake), before anything
# that links jamflow_version compiles, so a build after a commit names that commit.
set(JAMFLOW_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/jamflow/version.hpp)
set(JAMFLOW_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${JAMFLOW_VERSION_HEADER}
    -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
add_custom_target(jamflow_version_header
  COMMAND ${CMAKE_COMMAND} ${JAMFLOW_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${JAMFLOW_VERSION_HEADER}
  VERBATIM)
add_library(jamflow_version INTERFACE)
target_include_directories(jamflow_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(jamflow_version jamflow_version_header)  # (propagates to every target linking it)

# Data flows one way: sim -> campaign -> fits -> reports -> app.
add_subdirectory(sim)
add_subdirectory(campaign)
add_subdirectory(fits)
add_subdirectory(reports)
add_subdirectory(app)

if(JAMFLOW_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(JAMFLOW_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
