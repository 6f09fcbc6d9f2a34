# Physics validation (MuJoCo and Bullet scenes, the perturbation protocol).
# Independent of the caging roadmap: it takes only the object geometry, a
# finger placement, the dispersion (two fingers: their distance) and the
# critical value and mode. It must not include caging/decomposition/, caging/roadmaps/
# or caging/run/ (tests/architecture/check_independence.sh). The n-finger control's escape paths come from the OMPL checker
# (planners/, which itself never uses the roadmap).
if(NOT TARGET caging::planners)
  message(FATAL_ERROR "validation/ needs planners/ (CAGING_BUILD_PLANNERS=ON) for the n-finger control")
endif()
find_package(mujoco CONFIG REQUIRED)
# Bullet: its shipped BulletConfig.cmake is broken, so pkg-config. We take the
# double-precision build (bullet-float64, defines BT_USE_DOUBLE_PRECISION):
# MuJoCo integrates in double, the caging numbers are doubles, and with
# float the contact depths we compare against a finger radius of ~1e-2 of
# the object would carry ~1e-7 relative rounding of positions far from the
# origin; double costs little on scenes this small.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

include(${PROJECT_SOURCE_DIR}/cmake/CagingModule.cmake)
# Imported targets (mujoco::mujoco, PkgConfig::BULLET, which also carries
# -DBT_USE_DOUBLE_PRECISION) are SYSTEM includes for us; TetGen is found by path.
caging_add_module(validation
  SOURCES src/geometry.cpp src/scene.cpp src/trajectory.cpp src/mujoco_engine.cpp src/bullet_engine.cpp
          src/protocol.cpp src/escape_search.cpp src/formation.cpp src/formation_measure.cpp src/campaign.cpp
          src/hole_protocol.cpp
  SYSTEM_INCLUDES ${TETGEN_INCLUDE_DIR}
  PUBLIC caging::core
  PRIVATE caging::planners mujoco::mujoco PkgConfig::BULLET TetGen::tet)
