# The core library: objects, decomposition, roadmaps, queries. No physics, no OMPL, no rendering.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Sources by folder, in the order data flows (ARCHITECTURE.md). The readers
# (support, geometry, the scene and placement files) are a list of their own:
# the fuzz build instruments and links only them.
include(${PROJECT_SOURCE_DIR}/cmake/CagingUnity.cmake)
set(caging_reader_sources
  src/support/error.cpp src/support/cancellation.cpp src/support/progress.cpp src/support/run_in_child.cpp
  src/geometry/object.cpp src/geometry/loaders_polygon.cpp src/geometry/loaders_mesh.cpp
  src/geometry/mesh_validation.cpp src/geometry/normalization.cpp src/geometry/shape_bounds.cpp
  src/geometry/mesh_bounds.cpp src/geometry/planar_patches.cpp src/geometry/pieces.cpp src/geometry/polygon_union.cpp
  src/geometry/polygon_nesting.cpp
  src/io/scene.cpp src/io/placements.cpp)
set(caging_core_sources
  ${caging_reader_sources}
  src/geometry/holes.cpp src/geometry/voids.cpp src/geometry/silhouette.cpp
  src/decomposition/cell_complex.cpp src/decomposition/convex_merge.cpp src/decomposition/convex_cover.cpp
  src/decomposition/decomposition_2d.cpp src/decomposition/decomposition_3d.cpp src/decomposition/workspace.cpp
  src/solvers/finger_constraints.cpp src/solvers/polytope_distance.cpp src/solvers/convex_polygon_distance.cpp
  src/solvers/dispersion.cpp src/solvers/convex_solver.cpp src/solvers/ipopt_solver.cpp
  src/solvers/deformation.cpp src/solvers/deformation_subproblem.cpp src/solvers/formation_dispersion.cpp
  src/roadmaps/bottleneck_graph.cpp src/roadmaps/two_finger.cpp src/roadmaps/squeeze_roadmap.cpp
  src/roadmaps/roadmap_size.cpp src/roadmaps/n_finger_caging.cpp src/roadmaps/robust_caging.cpp
  src/roadmaps/combined_caging.cpp
  src/bounds/offset.cpp src/bounds/offset_3d.cpp src/bounds/simplify.cpp src/bounds/simplify_3d.cpp src/bounds/scan_bounds.cpp
  src/io/result_json.cpp src/io/robust_json.cpp src/io/combined_json.cpp src/io/kept_formation_scene.cpp
  src/run/caging_run.cpp src/run/scan_scene.cpp)

# Include paths, dependencies and flags of a library built from core sources.
function(caging_setup_core_library target)
  # Public headers as "caging/<folder>/x.h"; the core's private headers as "<folder>/x.h".
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_include_directories(${target} SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(${target}
    PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
    PRIVATE CGAL::CGAL TetGen::tet TBB::tbb PkgConfig::IPOPT $<BUILD_INTERFACE:caging_warnings>)
  target_compile_definitions(${target} PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  caging_unity_build_by_folder(${target})
endfunction()

add_library(caging_core ${caging_core_sources})
caging_setup_core_library(caging_core)
add_library(caging::core ALIAS caging_core)
# The default object of the main job is compiled in, so `caging cages` (and
# caging.cages() in Python) work anywhere.
set(CAGING_DEFAULT_OBJECT maze.json)
file(READ ${PROJECT_SOURCE_DIR}/scenes/objects/${CAGING_DEFAULT_OBJECT} CAGING_DEFAULT_OBJECT_TEXT)
configure_file(src/run/embedded_object.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_object.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/objects/${CAGING_DEFAULT_OBJECT})

# The readers alone (fuzz/ links them instead of the whole core).
if(CAGING_BUILD_FUZZ)
  add_library(caging_readers STATIC EXCLUDE_FROM_ALL ${caging_reader_sources})
  caging_setup_core_library(caging_readers)
endif()
