# The `caging` command-line program: one binary, one file per subcommand.
set(CAGING_APP_SOURCES
  caging/main.cpp
  caging/cli_common.cpp
  caging/progress_display.cpp
  caging/cmd_cages.cpp
  caging/cmd_query.cpp
  caging/cmd_simplify.cpp
  caging/cmd_robust.cpp
  caging/cmd_combined.cpp
  caging/cmd_silhouette.cpp
)
if(CAGING_BUILD_PLANNERS)
  list(APPEND CAGING_APP_SOURCES caging/cmd_check.cpp caging/cmd_crosscheck.cpp)
endif()

add_executable(caging ${CAGING_APP_SOURCES})
target_include_directories(caging PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/caging)
target_link_libraries(caging PRIVATE caging::core CLI11::CLI11 caging_warnings)
if(TARGET caging_validation)
  target_sources(caging PRIVATE caging/cmd_simulate.cpp caging/cmd_validate.cpp)
  target_link_libraries(caging PRIVATE caging::validation)
  target_compile_definitions(caging PRIVATE CAGING_HAVE_VALIDATION=1)
endif()
if(CAGING_BUILD_PLANNERS)
  target_link_libraries(caging PRIVATE caging::planners)
  target_compile_definitions(caging PRIVATE CAGING_HAVE_PLANNERS=1)
endif()
if(TARGET caging_importers)
  target_link_libraries(caging PRIVATE caging::importers)
  target_compile_definitions(caging PRIVATE CAGING_HAVE_IMPORTERS=1)
endif()
if(TARGET caging_reports)
  target_sources(caging PRIVATE caging/cmd_report.cpp)
  target_link_libraries(caging PRIVATE caging::reports)
  target_compile_definitions(caging PRIVATE CAGING_HAVE_REPORTS=1 CAGING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
target_compile_definitions(caging PRIVATE CAGING_VERSION="${PROJECT_VERSION}")
include(${PROJECT_SOURCE_DIR}/cmake/CagingUnity.cmake)
caging_unity_build(caging)
