# The independent escape-path checker (OMPL). It links the core library only for
# Object / InputError / the loaders / the dispersion functions (the function a
# cage is stated in, not code that finds cages); it must not use the decomposition, cell
# complex or cage roadmap code it checks.
find_package(ompl REQUIRED)
# OMPL 1.5's config sets variables only; a target named like OMPL 1.6's own, so
# that the exported link interface names it (cagingConfig.cmake recreates it).
if(NOT TARGET ompl::ompl)
  add_library(ompl::ompl INTERFACE IMPORTED)
  set_target_properties(ompl::ompl PROPERTIES INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
find_package(Boost REQUIRED COMPONENTS filesystem serialization system)

include(${PROJECT_SOURCE_DIR}/cmake/CagingModule.cmake)
caging_add_module(planners
  SOURCES src/object_geometry.cpp src/escape_problem.cpp src/find_escape.cpp src/bracket_crosscheck.cpp
          src/check_runs.cpp
  SYSTEM_INCLUDES ${OMPL_INCLUDE_DIRS}
  PUBLIC caging::core Eigen3::Eigen
  PRIVATE ompl::ompl Boost::filesystem Boost::serialization Boost::system)
