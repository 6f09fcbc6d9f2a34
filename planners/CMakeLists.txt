# The independent escape-path checker (OMPL). It links the core library only for
# Object / InputError / the loaders / the dispersion functions (the function a
# cage is stated in, not code that finds cages); it must not use the decomposition, cell
# complex or cage roadmap code it checks.
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS filesystem serialization system)

add_library(caging_planners
  src/object_geometry.cpp
  src/escape_problem.cpp
  src/find_escape.cpp
  src/bracket_crosscheck.cpp
  src/check_runs.cpp
)
add_library(caging::planners ALIAS caging_planners)
target_include_directories(caging_planners PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(caging_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(caging_planners
  PUBLIC caging::core Eigen3::Eigen
  PRIVATE ${OMPL_LIBRARIES} Boost::filesystem Boost::serialization Boost::system caging_warnings)
set_target_properties(caging_planners PROPERTIES POSITION_INDEPENDENT_CODE ON)
