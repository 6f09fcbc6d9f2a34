# Reports: offscreen snapshots (MuJoCo's renderer on an OSMesa context), Cairo
# plots, and the HTML/JSON report of the whole pipeline. No libGL or libEGL may
# be linked into a process that renders: MuJoCo's GL loader takes the first of
# eglGetProcAddress / OSMesaGetProcAddress / glXGetProcAddressARB it finds in
# the process (shared/DEPENDENCIES.md), and only OSMesa works headless here.
find_package(mujoco CONFIG REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

add_library(caging_reports
  src/image.cpp
  src/offscreen_renderer.cpp
  src/scene_views.cpp
  src/finger_regions.cpp
  src/plot_2d.cpp
  src/progress.cpp
  src/object_report.cpp
  src/report_writer.cpp
  src/report_run.cpp
)
add_library(caging::reports ALIAS caging_reports)
target_include_directories(caging_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(caging_reports
  PUBLIC caging::core caging::planners caging::validation
  PRIVATE mujoco::mujoco PkgConfig::OSMESA PkgConfig::CAIRO PkgConfig::LIBPNG caging_warnings)
set_target_properties(caging_reports PROPERTIES POSITION_INDEPENDENT_CODE ON)
