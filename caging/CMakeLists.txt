# The core library: objects, decomposition, roadmaps, queries. No physics, no OMPL, no rendering.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(caging_core
  src/error.cpp
  src/cancellation.cpp
  src/run_in_child.cpp
  src/object.cpp
  src/loaders_polygon.cpp
  src/loaders_mesh.cpp
  src/mesh_validation.cpp
  src/normalization.cpp
  src/cell_complex.cpp
  src/convex_merge.cpp
  src/convex_cover.cpp
  src/finger_constraints.cpp
  src/decomposition_2d.cpp
  src/decomposition_3d.cpp
  src/polytope_distance.cpp
  src/convex_polygon_distance.cpp
  src/bottleneck_graph.cpp
  src/two_finger.cpp
  src/squeeze_roadmap.cpp
  src/roadmap_size.cpp
  src/workspace.cpp
  src/n_finger_caging.cpp
  src/result_json.cpp
  src/scene.cpp
  src/shape_bounds.cpp
  src/mesh_bounds.cpp
  src/offset_3d.cpp
  src/simplify_3d.cpp
  src/offset.cpp
  src/simplify.cpp
  src/dispersion.cpp
  src/convex_solver.cpp
  src/ipopt_solver.cpp
  src/caging_run.cpp
)
add_library(caging::core ALIAS caging_core)
# The default object of the main job is compiled in, so `caging cages` (and
# caging.cages() in Python) work anywhere.
set(CAGING_DEFAULT_OBJECT maze.json)
file(READ ${PROJECT_SOURCE_DIR}/scenes/objects/${CAGING_DEFAULT_OBJECT} CAGING_DEFAULT_OBJECT_TEXT)
configure_file(src/embedded_object.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_object.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/objects/${CAGING_DEFAULT_OBJECT})
target_include_directories(caging_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(caging_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(caging_core SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
target_link_libraries(caging_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL ${TETGEN_LIBRARY} TBB::tbb PkgConfig::IPOPT caging_warnings)
target_compile_definitions(caging_core PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
set_target_properties(caging_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
