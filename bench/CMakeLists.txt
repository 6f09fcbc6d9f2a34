find_package(benchmark REQUIRED)

# caging_add_bench(NAME LIBS libs... [WITH_TESTS_SUPPORT]): bench/NAME.cpp,
# linked with google benchmark; CAGING_SOURCE_DIR names the source tree (the
# shipped objects). WITH_TESTS_SUPPORT: it shares the test suites' helpers
# (tests/support/*.h).
function(caging_add_bench name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "WITH_TESTS_SUPPORT" "" "LIBS")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark caging_warnings)
  target_compile_definitions(${name} PRIVATE CAGING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_WITH_TESTS_SUPPORT)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  endif()
endfunction()

caging_add_bench(bench_two_finger LIBS caging::core)
caging_add_bench(bench_convex_solver LIBS caging::core WITH_TESTS_SUPPORT)
if(TARGET caging_validation)
  caging_add_bench(bench_validation LIBS caging::validation)
endif()
if(TARGET caging_planners)
  caging_add_bench(bench_escape LIBS caging::planners)
endif()
caging_add_bench(bench_n_finger LIBS caging::core WITH_TESTS_SUPPORT)
caging_add_bench(bench_shape_bounds LIBS caging::core WITH_TESTS_SUPPORT)
if(TARGET caging_importers)
  caging_add_bench(bench_real_objects LIBS caging::importers)
endif()
caging_add_bench(bench_robust LIBS caging::core WITH_TESTS_SUPPORT)
caging_add_bench(bench_combined LIBS caging::core)
