# Reports: offscreen snapshots (MuJoCo's renderer on an OSMesa context), Cairo
# plots, and the HTML/JSON report of the whole pipeline. No libGL or libEGL may
# be linked into a process that renders: MuJoCo's GL loader takes the first of
# eglGetProcAddress / OSMesaGetProcAddress / glXGetProcAddressARB it finds in
# the process (shared/DEPENDENCIES.md), and only OSMesa works headless here.
find_package(mujoco CONFIG REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

include(${PROJECT_SOURCE_DIR}/cmake/CagingModule.cmake)
caging_add_module(reports
  SOURCES src/image.cpp src/offscreen_renderer.cpp src/scene_views.cpp src/finger_regions.cpp src/plot_2d.cpp
          src/progress.cpp src/object_report.cpp src/formation_figures.cpp src/formation_report.cpp src/report_writer.cpp src/report_run.cpp
  PUBLIC caging::core caging::planners caging::validation
  PRIVATE caging::importers mujoco::mujoco PkgConfig::OSMESA PkgConfig::CAIRO PkgConfig::LIBPNG)
