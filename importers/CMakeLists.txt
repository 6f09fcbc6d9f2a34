# Readers of other tools' model formats, through those tools: MuJoCo's MJCF
# (a body's collision geoms as one object). Above the core, beside planners/
# and validation/: the core links no physics library.
find_package(mujoco CONFIG REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/CagingModule.cmake)
caging_add_module(importers
  SOURCES src/mjcf_body.cpp src/model_scene.cpp
  PUBLIC caging::core
  PRIVATE mujoco::mujoco)
