find_package(GTest REQUIRED)
include(GoogleTest)

# A suite's own code needs no -O3 (the libraries it tests keep their flags),
# and parsing GoogleTest, Eigen and nlohmann/json is most of a suite's compile
# time: every suite is built at -O1 with one shared precompiled header.
# (GCC 12 at -O1 warns -Warray-bounds, -Wstringop-overflow and
# -Wmaybe-uninitialized inside libstdc++'s std::string operator+ and Eigen's
# storage: false positives of its partial inlining; off for the suites only.)
set(caging_test_options -O1
    "$<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds;-Wno-stringop-overflow;-Wno-maybe-uninitialized>")
function(caging_test_definitions target)
  target_compile_definitions(${target} PRIVATE
    CAGING_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAGING_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CAGING_BINARY="$<TARGET_FILE:caging>")
endfunction()
add_library(caging_test_pch OBJECT support/precompiled.cpp)
target_link_libraries(caging_test_pch PRIVATE GTest::gtest caging::core caging_warnings)
target_compile_options(caging_test_pch PRIVATE ${caging_test_options})
caging_test_definitions(caging_test_pch)
target_precompile_headers(caging_test_pch PRIVATE
  <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> <filesystem> <fstream> <map> <sstream> <string> <vector>)

# One executable per suite, named after its source file; the folders mirror
# the source tree (tests/caging/roadmaps/ tests caging/src/roadmaps/, and so
# on). A name ending in _heavy gets the label heavy (left out of the fast
# suite, ctest -LE heavy).
function(caging_add_tests)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  # The suites of a module that is not built (-DCAGING_BUILD_PLANNERS=OFF, ...) are skipped.
  foreach(lib IN LISTS ARG_LIBS)
    if(NOT TARGET ${lib})
      return()
    endif()
  endforeach()
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(name ${source} NAME_WE)
    set(labels "")
    if(name MATCHES "_heavy$")
      set(labels heavy)
    endif()
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE GTest::gtest_main caging_warnings ${ARG_LIBS})
    # Shared helpers as "support/x.h", a folder's own as "validation/x.h".
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    caging_test_definitions(${name})
    target_compile_options(${name} PRIVATE ${caging_test_options})
    target_precompile_headers(${name} REUSE_FROM caging_test_pch)
    add_dependencies(${name} caging)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
  endforeach()
endfunction()

# --- suites, by the libraries they need, in the order of the source tree ---
caging_add_tests(LIBS caging::core SOURCES
  caging/support/test_cancellation.cpp
  caging/support/test_progress.cpp
  caging/geometry/test_loaders.cpp
  caging/geometry/test_loaders_meshes.cpp
  caging/geometry/test_fuzz_regressions.cpp
  caging/geometry/test_pieces.cpp
  caging/geometry/test_holes.cpp
  caging/geometry/test_silhouette.cpp
  caging/decomposition/test_cell_complex.cpp
  caging/decomposition/test_convex_cover.cpp
  caging/decomposition/test_convex_cover_heavy.cpp
  caging/decomposition/test_decomposition_2d.cpp
  caging/decomposition/test_decomposition_3d.cpp
  caging/solvers/test_convex_solver.cpp
  caging/solvers/test_convex_solver_heavy.cpp
  caging/solvers/test_dispersion.cpp
  caging/solvers/test_polytope_distance.cpp
  caging/solvers/test_deformation.cpp
  caging/solvers/test_deformation_axis.cpp
  caging/roadmaps/test_bottleneck_graph.cpp
  caging/roadmaps/test_two_finger.cpp
  caging/roadmaps/test_cage_states.cpp
  caging/roadmaps/test_squeeze_roadmap.cpp
  caging/roadmaps/test_n_finger.cpp
  caging/roadmaps/test_mindist_partitions.cpp
  caging/roadmaps/test_roadmap_size.cpp
  caging/roadmaps/test_robust_caging.cpp
  caging/roadmaps/test_robust_caging_3d.cpp
  caging/roadmaps/test_robust_caging_3d_heavy.cpp
  caging/roadmaps/test_combined_caging.cpp
  caging/bounds/test_shape_bounds.cpp
  caging/bounds/test_shape_bounds_3d.cpp
  caging/bounds/test_shape_bounds_3d_heavy.cpp
  caging/bounds/test_scan_bounds.cpp
  caging/bounds/test_simplify_holes.cpp
  caging/run/test_caging_run.cpp
  caging/run/test_hole_cages.cpp
  caging/run/test_void_cages.cpp
  apps/test_cli.cpp
  apps/test_bad_input_table.cpp
  apps/test_cli_robust.cpp
  apps/test_golden_robust.cpp
  apps/test_cli_combined.cpp
  apps/test_golden_combined.cpp
  apps/test_golden.cpp)
# The core suites that compare with the OMPL checker, and the checker's own.
caging_add_tests(LIBS caging::planners caging::core SOURCES
  caging/solvers/test_finger_constraints.cpp
  caging/roadmaps/test_ghost_fingers.cpp
  caging/bounds/test_shape_bounds_escape.cpp
  caging/bounds/test_scan_bounds_escape_heavy.cpp
  planners/test_planners.cpp
  planners/test_formation_escape.cpp)
caging_add_tests(LIBS caging::validation SOURCES
  validation/test_validation.cpp
  validation/test_validation_heavy.cpp
  validation/test_validation_n_finger.cpp
  validation/test_validation_n_finger_heavy.cpp
  validation/test_validation_kept_formation.cpp
  validation/test_validation_kept_formation_heavy.cpp
  validation/test_validation_holes.cpp)
caging_add_tests(LIBS caging::validation SOURCES validation/test_untestable.cpp)
caging_add_tests(LIBS caging::validation SOURCES apps/test_cli_kept_formation_validate.cpp)
caging_add_tests(LIBS caging::importers SOURCES importers/test_mjcf_body.cpp)
caging_add_tests(LIBS caging::reports SOURCES reports/test_reports.cpp reports/test_formation_report.cpp)

# The core's folders are layers: no file includes a later one (ARCHITECTURE.md).
add_test(NAME Architecture.CoreFoldersAreLayers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.sh ${PROJECT_SOURCE_DIR})
# The checks never include the roadmap code they check (DESIGN.md, "Independence of the checks").
add_test(NAME Independence.CheckersReachNoRoadmapHeader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_independence.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR})
# cmake --install into build/install-test, then tests/install/consumer/ uses the
# package (find_package(caging), pkg-config caging) and must find the star's
# solution sets as `caging cages scenes/objects/star.json` does. The consumer is
# built with the flags the whole build adds (sanitizers), to match the libraries.
get_directory_property(caging_global_options DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
get_directory_property(caging_global_definitions DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_DEFINITIONS)
get_directory_property(caging_global_link_options DIRECTORY ${PROJECT_SOURCE_DIR} LINK_OPTIONS)
list(TRANSFORM caging_global_definitions PREPEND -D)
list(JOIN caging_global_options " " caging_consumer_cxx_flags)
list(JOIN caging_global_definitions " " caging_consumer_definitions)
list(JOIN caging_global_link_options " " caging_consumer_linker_flags)
string(STRIP "${CMAKE_CXX_FLAGS} ${caging_consumer_cxx_flags} ${caging_consumer_definitions}" caging_consumer_cxx_flags)
string(STRIP "${CMAKE_EXE_LINKER_FLAGS} ${caging_consumer_linker_flags}" caging_consumer_linker_flags)
add_test(NAME install_package COMMAND ${CMAKE_COMMAND}
  -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONFIG=$<CONFIG> -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
  -DOBJECT=${PROJECT_SOURCE_DIR}/scenes/objects/star.json -DEXPECTED_SETS=14 -DVERSION=${PROJECT_VERSION}
  "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
  "-DCXX_FLAGS=${caging_consumer_cxx_flags}" "-DLINKER_FLAGS=${caging_consumer_linker_flags}"
  -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_package PROPERTIES TIMEOUT 300 LABELS install RESOURCE_LOCK caging_install_test)
