# Readers of other tools' model formats, through those tools: MuJoCo's MJCF
# (a body's collision geoms as one object). Above the core, beside planners/
# and validation/: the core links no physics library.
find_package(mujoco CONFIG REQUIRED)
add_library(caging_importers src/mjcf_body.cpp)
add_library(caging::importers ALIAS caging_importers)
target_include_directories(caging_importers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caging_importers PUBLIC caging::core PRIVATE mujoco::mujoco $<BUILD_INTERFACE:caging_warnings>)
set_target_properties(caging_importers PROPERTIES POSITION_INDEPENDENT_CODE ON)
