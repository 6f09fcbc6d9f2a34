cmake_minimum_required(VERSION 3.25)
project(caging VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAGING_BUILD_PLANNERS "Build the OMPL escape-path checker (planners/)" ON)
option(CAGING_BUILD_VALIDATION "Build the MuJoCo/Bullet physics validation (validation/)" ON)
option(CAGING_BUILD_IMPORTERS "Build the readers of MuJoCo models (importers/; MJCF bodies as objects)" ON)
option(CAGING_BUILD_REPORTS "Build the offscreen snapshots, plots and HTML report (reports/; needs planners and validation)" ON)
option(CAGING_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CAGING_BUILD_BENCH "Build the benchmarks" ON)
set(CAGING_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
if(CAGING_SANITIZE)
  add_compile_options(-fsanitize=${CAGING_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CAGING_SANITIZE})
  if(CAGING_SANITIZE MATCHES "undefined")
    # Every report is fatal, except that vptr stays recoverable so that
    # scripts/ubsan.supp can silence CGAL's arrangement iterators (they
    # static_cast the DCEL's base face to the arrangement's Face, a subclass
    # without members); scripts/sanitize.sh's UBSAN_OPTIONS=halt_on_error=1
    # still stops on any other (a bare ctest would only print those).
    add_compile_options(-fno-sanitize-recover=all -fsanitize-recover=vptr)
    add_link_options(-fno-sanitize-recover=all -fsanitize-recover=vptr)
  endif()
  if(CAGING_SANITIZE MATCHES "address")
    # Under ASan, Eigen stops trusting malloc's alignment and allocates with an
    # offset header, while the uninstrumented libompl frees Eigen storage with
    # plain free(): one weak JacobiSVD instantiation serves both, so they must
    # agree. glibc's and ASan's malloc both align to 16, all Eigen needs with
    # the default flags (not with -mavx, where Eigen wants 32).
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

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
find_package(TBB REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
# TetGen ships no CMake package: an imported target, so that the exported link
# interface names it (cagingConfig.cmake recreates it) rather than a path.
add_library(TetGen::tet UNKNOWN IMPORTED)
set_target_properties(TetGen::tet PROPERTIES IMPORTED_LOCATION "${TETGEN_LIBRARY}")

add_subdirectory(caging)
if(CAGING_BUILD_PLANNERS)
  add_subdirectory(planners)
endif()
if(CAGING_BUILD_VALIDATION AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
if(CAGING_BUILD_IMPORTERS)
  add_subdirectory(importers)
endif()
if(CAGING_BUILD_REPORTS AND TARGET caging_planners AND TARGET caging_validation)
  add_subdirectory(reports)
endif()
add_subdirectory(apps)
option(CAGING_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
if(CAGING_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CAGING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAGING_BUILD_BENCH)
  add_subdirectory(bench)
endif()
option(CAGING_BUILD_PYTHON "Build the Python module caging (pybind11), when python3-dev and pybind11-dev are found" ON)
if(CAGING_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# cmake --install: libraries, headers, the program, find_package(caging) and caging.pc.
include(cmake/CagingInstall.cmake)
