# libFuzzer targets, one per parser (configure with -DCAGING_BUILD_FUZZ=ON and clang;
# scripts/fuzz.sh does it in build-fuzz). The readers (caging_readers: the
# core's support, geometry and io readers, not its roadmaps) are instrumented
# for coverage and built with ASan + UBSan; the targets link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CAGING_BUILD_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14; "
                      "this is ${CMAKE_CXX_COMPILER_ID}")
endif()

set(CAGING_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers of the fuzz build")
# Without the vptr check: CGAL's arrangements (the 2D union of polygon pieces)
# downcast their DCEL records by design (scripts/ubsan.supp says why it is
# harmless), and clang's runtime does not match those suppressions here.
set(CAGING_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link,${CAGING_FUZZ_SANITIZERS} -fno-sanitize=vptr
    -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only)

# The code under test: coverage instrumentation and sanitizers (consumers link the runtimes).
target_compile_options(caging_readers PRIVATE ${CAGING_FUZZ_COMPILE_FLAGS})
target_link_options(caging_readers INTERFACE -fsanitize=${CAGING_FUZZ_SANITIZERS})

function(caging_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;INCLUDES;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${CAGING_FUZZ_COMPILE_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${CAGING_FUZZ_SANITIZERS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_link_libraries(${name} PRIVATE caging_readers caging_warnings ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

caging_add_fuzzer(fuzz_polygon_json SOURCES fuzz_polygon_json.cpp)
# Polygons with holes: the readers and the hole geometry of the run (its source on the instrumented readers).
caging_add_fuzzer(fuzz_polygon_holes SOURCES fuzz_polygon_holes.cpp ${PROJECT_SOURCE_DIR}/caging/src/geometry/holes.cpp
  LIBS CGAL::CGAL DEFINITIONS CGAL_DISABLE_ROUNDING_MATH_CHECK)
caging_add_fuzzer(fuzz_off SOURCES fuzz_off.cpp)
caging_add_fuzzer(fuzz_obj SOURCES fuzz_obj.cpp)
caging_add_fuzzer(fuzz_stl SOURCES fuzz_stl.cpp)
caging_add_fuzzer(fuzz_scene_json SOURCES fuzz_scene_json.cpp
  DEFINITIONS CAGING_FUZZ_OBJECTS_DIR="${PROJECT_SOURCE_DIR}/tests/data/good")
caging_add_fuzzer(fuzz_placements_json SOURCES fuzz_placements_json.cpp)

# MJCF through MuJoCo's loader (MuJoCo itself is not instrumented): the
# importer's source on the instrumented readers.
set(caging_fuzz_targets fuzz_polygon_json fuzz_polygon_holes fuzz_off fuzz_obj fuzz_stl fuzz_scene_json fuzz_placements_json)
find_package(mujoco CONFIG QUIET)
if(TARGET mujoco::mujoco)
  caging_add_fuzzer(fuzz_mjcf SOURCES fuzz_mjcf.cpp ${PROJECT_SOURCE_DIR}/importers/src/mjcf_body.cpp
    INCLUDES ${PROJECT_SOURCE_DIR}/importers/include LIBS mujoco::mujoco)
  list(APPEND caging_fuzz_targets fuzz_mjcf)
endif()
add_custom_target(fuzz_all DEPENDS ${caging_fuzz_targets})
