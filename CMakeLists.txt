cmake_minimum_required(VERSION 3.25)
project(caging VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAGING_BUILD_PLANNERS "Build the OMPL escape-path checker (planners/)" ON)
option(CAGING_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CAGING_BUILD_BENCH "Build the benchmarks" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings for our own targets only (third-party headers are included as SYSTEM).
add_library(caging_warnings INTERFACE)
target_compile_options(caging_warnings INTERFACE -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)

add_subdirectory(caging)
if(CAGING_BUILD_PLANNERS)
  add_subdirectory(planners)
endif()
add_subdirectory(apps)

if(CAGING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAGING_BUILD_BENCH)
  add_subdirectory(bench)
endif()
