# caging_unity_build(target)
#
# With CAGING_UNITY_BUILD (the default) the target's sources are compiled as
# one translation unit. The modules beside the core, the program and the
# Python module are many small files over the same heavy headers (CLI11,
# nlohmann/json, Eigen, OMPL, pybind11): parsing those and generating their
# inline code once instead of once per file took the program from 125 s to
# 19 s of compile time. The core is built as one unit per layer folder
# (caging_unity_build_by_folder): its geometry files instantiate the same
# CGAL kernels and mesh algorithms, and compiling them together took 123 s
# instead of 191 s.
# The debug-checks presets turn it off, so that every file still compiles on
# its own (no file may rely on an include of the file before it). So does the
# fuzz preset: it builds only the readers, and their files compiled two at a
# time (166 s) beat the geometry folder as one unit on one core (228 s).
include_guard(GLOBAL)

option(CAGING_UNITY_BUILD "Compile the sources of each module, the program and the Python module as one translation unit" ON)

function(caging_unity_build target)
  if(CAGING_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH UNITY_BUILD_BATCH_SIZE 0)
  endif()
endfunction()

# One unit per folder of the target's sources ("src/<folder>/x.cpp"), so that
# a unit stays within one layer of the core.
function(caging_unity_build_by_folder target)
  if(NOT CAGING_UNITY_BUILD)
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  foreach(source IN LISTS sources)
    if(source MATCHES "^src/([a-z_]+)/")
      set_source_files_properties(${source} PROPERTIES UNITY_GROUP ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  # A roadmap engine (in namespace caging) holds types of its file's anonymous
  # namespace; GCC warns about that when the file is not the main file of the
  # unit, which it never is in a unity build. Each unit is still one folder of
  # one library, so nothing else can see those types.
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
endfunction()
