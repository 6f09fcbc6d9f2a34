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
caging_add_test(test_squeeze_roadmap SOURCES test_squeeze_roadmap.cpp LIBS caging::core)
if(TARGET caging_planners)
  caging_add_test(test_planners SOURCES test_planners.cpp LIBS caging::planners)
endif()
if(TARGET caging_validation)
  caging_add_test(test_validation SOURCES test_validation.cpp LIBS caging::validation)
endif()
caging_add_test(test_dispersion SOURCES test_dispersion.cpp LIBS caging::core)
caging_add_test(test_convex_solver SOURCES test_convex_solver.cpp LIBS caging::core)
caging_add_test(test_convex_solver_heavy SOURCES test_convex_solver_heavy.cpp LIBS caging::core LABELS heavy)
caging_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS caging::core)
caging_add_test(test_n_finger SOURCES test_n_finger.cpp LIBS caging::core)
caging_add_test(test_shape_bounds SOURCES test_shape_bounds.cpp LIBS caging::core)
