find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per suite; the suites mirror the module they test.
function(caging_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main caging_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    CAGING_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAGING_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CAGING_BINARY="$<TARGET_FILE:caging>")
  add_dependencies(${name} caging)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# --- suites (each owner adds its line) ---
caging_add_test(test_polytope_distance SOURCES test_polytope_distance.cpp LIBS caging::core)
caging_add_test(test_bottleneck_graph SOURCES test_bottleneck_graph.cpp LIBS caging::core)
caging_add_test(test_two_finger SOURCES test_two_finger.cpp LIBS caging::core)
caging_add_test(test_cli SOURCES test_cli.cpp LIBS caging::core)
caging_add_test(test_cell_complex SOURCES test_cell_complex.cpp LIBS caging::core)
caging_add_test(test_decomposition_3d SOURCES test_decomposition_3d.cpp LIBS caging::core)
caging_add_test(test_decomposition_2d SOURCES test_decomposition_2d.cpp LIBS caging::core)
caging_add_test(test_loaders SOURCES test_loaders.cpp LIBS caging::core)
caging_add_test(test_loaders_meshes SOURCES test_loaders_meshes.cpp LIBS caging::core)
caging_add_test(test_bad_input_table SOURCES test_bad_input_table.cpp LIBS caging::core)
caging_add_test(test_squeeze_roadmap SOURCES test_squeeze_roadmap.cpp LIBS caging::core)
if(TARGET caging_planners)
  caging_add_test(test_planners SOURCES test_planners.cpp LIBS caging::planners)
endif()
if(TARGET caging_planners)
  caging_add_test(test_finger_constraints SOURCES test_finger_constraints.cpp LIBS caging::planners caging::core)
endif()
if(TARGET caging_planners)
  caging_add_test(test_ghost_fingers SOURCES test_ghost_fingers.cpp LIBS caging::planners caging::core)
endif()
if(TARGET caging_planners)
  caging_add_test(test_shape_bounds_escape SOURCES test_shape_bounds_escape.cpp LIBS caging::planners)
endif()
if(TARGET caging_validation)
  caging_add_test(test_validation SOURCES test_validation.cpp LIBS caging::validation)
  caging_add_test(test_validation_heavy SOURCES test_validation_heavy.cpp LIBS caging::validation LABELS heavy)
  caging_add_test(test_validation_n_finger SOURCES test_validation_n_finger.cpp LIBS caging::validation)
  caging_add_test(test_validation_n_finger_heavy SOURCES test_validation_n_finger_heavy.cpp LIBS caging::validation
                  LABELS heavy)
endif()
caging_add_test(test_dispersion SOURCES test_dispersion.cpp LIBS caging::core)
caging_add_test(test_convex_solver SOURCES test_convex_solver.cpp LIBS caging::core)
caging_add_test(test_convex_solver_heavy SOURCES test_convex_solver_heavy.cpp LIBS caging::core LABELS heavy)
caging_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS caging::core)
caging_add_test(test_n_finger SOURCES test_n_finger.cpp LIBS caging::core)
caging_add_test(test_mindist_partitions SOURCES test_mindist_partitions.cpp LIBS caging::core)
caging_add_test(test_golden SOURCES test_golden.cpp LIBS caging::core)
caging_add_test(test_roadmap_size SOURCES test_roadmap_size.cpp LIBS caging::core)
caging_add_test(test_cancellation SOURCES test_cancellation.cpp LIBS caging::core)
caging_add_test(test_caging_run SOURCES test_caging_run.cpp LIBS caging::core)
if(TARGET caging_reports)
  caging_add_test(test_reports SOURCES test_reports.cpp LIBS caging::reports)
endif()
caging_add_test(test_convex_cover SOURCES test_convex_cover.cpp LIBS caging::core)
caging_add_test(test_convex_cover_heavy SOURCES test_convex_cover_heavy.cpp LIBS caging::core LABELS heavy)
caging_add_test(test_shape_bounds SOURCES test_shape_bounds.cpp LIBS caging::core)
caging_add_test(test_shape_bounds_3d SOURCES test_shape_bounds_3d.cpp LIBS caging::core)
caging_add_test(test_shape_bounds_3d_heavy SOURCES test_shape_bounds_3d_heavy.cpp LIBS caging::core LABELS heavy)

# The checks never include the roadmap code they check (DESIGN.md, "Independence of the checks").
add_test(NAME Independence.CheckersReachNoRoadmapHeader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_independence.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR})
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
