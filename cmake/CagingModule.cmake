# caging_add_module(NAME SOURCES src... [PUBLIC deps...] [PRIVATE deps...] [SYSTEM_INCLUDES dirs...])
#
# The library caging_NAME (alias caging::NAME) of a module beside the core
# (planners/, validation/, reports/), made in the calling module's directory:
# its public headers are that directory's include/ ("caging/NAME/x.h"), our
# warnings apply to it alone, and its code is position independent (the
# Python module links it). cmake/CagingInstall.cmake installs it as the
# component NAME. Included from each module's CMakeLists.txt.
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/CagingUnity.cmake)

function(caging_add_module name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;PUBLIC;PRIVATE;SYSTEM_INCLUDES")
  if(ARG_UNPARSED_ARGUMENTS OR NOT ARG_SOURCES)
    message(FATAL_ERROR "caging_add_module(${name}): expected SOURCES and optional PUBLIC, PRIVATE, SYSTEM_INCLUDES")
  endif()
  set(target caging_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(caging::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${target} SYSTEM PRIVATE ${ARG_SYSTEM_INCLUDES})
  endif()
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:caging_warnings>)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  caging_unity_build(${target})
endfunction()
