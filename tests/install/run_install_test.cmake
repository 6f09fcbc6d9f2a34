# ctest install_package (tests/CMakeLists.txt): installs the build into
# BUILD_DIR/install-test, then uses it as another project would:
#   1. the installed files are there, and the CMake package files name no path
#      of the source or build tree (no caging_warnings either);
#   2. consumer/ (find_package(caging); caging::core, and every other library
#      installed) configures, builds, prints the number of two-finger solution
#      sets of OBJECT, which must be EXPECTED_SETS and what the installed
#      `caging cages OBJECT --json` reports, and uses each other library;
#   3. `pkg-config --cflags --libs caging` (PKG_CONFIG_PATH = the install's
#      lib/pkgconfig) compiles and links consumer/main.cpp, which prints the same.
# Any failure is a FATAL_ERROR (non-zero exit). Arguments (-D): BUILD_DIR,
# CONFIG, CONSUMER_DIR, OBJECT, EXPECTED_SETS, VERSION, GENERATOR, CXX_COMPILER,
# CXX_LAUNCHER (may be empty), CXX_FLAGS, LINKER_FLAGS (the build's global
# flags, e.g. sanitizers, so that the consumer matches the libraries), PKG_CONFIG.

foreach(var BUILD_DIR CONSUMER_DIR OBJECT EXPECTED_SETS VERSION GENERATOR CXX_COMPILER PKG_CONFIG)
  if("${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... missing")
  endif()
endforeach()
if("${CONFIG}" STREQUAL "")
  set(CONFIG Release)
endif()

set(prefix "${BUILD_DIR}/install-test")
set(work "${BUILD_DIR}/install-test-work")
file(REMOVE_RECURSE "${prefix}" "${work}")
file(MAKE_DIRECTORY "${work}")

# run(NAME OUT_VAR command...): runs the command, FATAL_ERROR with its output unless it exits 0.
function(run name out)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "${name} failed (exit ${rc}): ${command}\n--- stdout\n${stdout}\n--- stderr\n${stderr}")
  endif()
  set(${out} "${stdout}" PARENT_SCOPE)
endfunction()

# solution_sets(OUT_VAR TEXT WHAT): the N of "solution_sets N" in TEXT.
function(solution_sets out text what)
  if(NOT text MATCHES "solution_sets ([0-9]+)")
    message(FATAL_ERROR "${what}: no 'solution_sets N' line in its output:\n${text}")
  endif()
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

# --- 1. install
run("cmake --install" out "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" --config "${CONFIG}")
foreach(file lib/libcaging_core.a include/caging/roadmaps/two_finger.h include/caging/geometry/loaders.h bin/caging
             lib/cmake/caging/cagingConfig.cmake lib/cmake/caging/cagingConfigVersion.cmake
             lib/cmake/caging/cagingCoreTargets.cmake lib/pkgconfig/caging.pc)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "not installed: ${prefix}/${file}")
  endif()
endforeach()
file(GLOB package_files "${prefix}/lib/cmake/caging/*.cmake")
get_filename_component(source_dir "${CONSUMER_DIR}/../../.." ABSOLUTE)
foreach(file IN LISTS package_files)
  file(READ "${file}" text)
  foreach(tree "${source_dir}" "${BUILD_DIR}")
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names a path of the build or source tree (${tree})")
    endif()
  endforeach()
  if(text MATCHES "caging_warnings")
    message(FATAL_ERROR "${file} exports caging_warnings")
  endif()
endforeach()
file(GLOB installed_components RELATIVE "${prefix}/lib/cmake/caging" "${prefix}/lib/cmake/caging/caging*Targets.cmake")
message(STATUS "installed into ${prefix}: ${installed_components}")

# --- 2. find_package(caging) from another project
set(consumer_args -S "${CONSUMER_DIR}" -B "${work}/cmake" -G "${GENERATOR}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
if(CXX_LAUNCHER)
  list(APPEND consumer_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER}")
endif()
run("configuring the consumer" out "${CMAKE_COMMAND}" ${consumer_args})
if(NOT out MATCHES "caging ${VERSION} from ${prefix}/lib/cmake/caging")
  message(FATAL_ERROR "the consumer did not find caging ${VERSION} in ${prefix}:\n${out}")
endif()
string(REGEX MATCH "caging ${VERSION} from [^\n]*" found "${out}")
message(STATUS "consumer: ${found}")
run("building the consumer" out "${CMAKE_COMMAND}" --build "${work}/cmake" --config "${CONFIG}")
run("the consumer (CMake)" consumer_out "${work}/cmake/consumer" "${OBJECT}")
message(STATUS "consumer (CMake):\n${consumer_out}")
solution_sets(consumer_sets "${consumer_out}" "the consumer (CMake)")
if(NOT consumer_sets EQUAL EXPECTED_SETS)
  message(FATAL_ERROR "the consumer found ${consumer_sets} solution sets, expected ${EXPECTED_SETS}")
endif()
foreach(component IN ITEMS Planners Validation Reports)
  string(TOLOWER ${component} lower)
  if(EXISTS "${prefix}/lib/cmake/caging/caging${component}Targets.cmake" AND NOT consumer_out MATCHES "\n${lower}: ")
    message(FATAL_ERROR "caging::${lower} is installed but the consumer did not use it")
  endif()
endforeach()

run("the installed caging cages" out "${prefix}/bin/caging" cages "${OBJECT}" --json "${work}/cages.json")
file(READ "${work}/cages.json" json)
string(JSON program_sets LENGTH "${json}" solution_sets)
if(NOT program_sets EQUAL consumer_sets)
  message(FATAL_ERROR "the installed caging cages reports ${program_sets} solution sets, the consumer ${consumer_sets}")
endif()

# --- 3. pkg-config
set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
run("pkg-config --modversion caging" pc_version "${PKG_CONFIG}" --modversion caging)
string(STRIP "${pc_version}" pc_version)
if(NOT pc_version STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config --modversion caging: ${pc_version}, expected ${VERSION}")
endif()
run("pkg-config --cflags --libs caging" pc_flags "${PKG_CONFIG}" --cflags --libs caging)
string(STRIP "${pc_flags}" pc_flags)
message(STATUS "pkg-config --cflags --libs caging: ${pc_flags}")
separate_arguments(pc_args UNIX_COMMAND "${pc_flags}")
separate_arguments(extra_compile UNIX_COMMAND "${CXX_FLAGS}")
separate_arguments(extra_link UNIX_COMMAND "${LINKER_FLAGS}")
set(compile "${CXX_COMPILER}" -std=c++20 -O1 ${extra_compile} "${CONSUMER_DIR}/main.cpp" -o "${work}/consumer-pc"
    ${pc_args} ${extra_link})
if(CXX_LAUNCHER)
  list(PREPEND compile "${CXX_LAUNCHER}")
endif()
run("compiling and linking with pkg-config's flags" out ${compile})
run("the consumer (pkg-config)" pc_out "${work}/consumer-pc" "${OBJECT}")
solution_sets(pc_sets "${pc_out}" "the consumer (pkg-config)")
if(NOT pc_sets EQUAL EXPECTED_SETS)
  message(FATAL_ERROR "the pkg-config consumer found ${pc_sets} solution sets, expected ${EXPECTED_SETS}")
endif()

# --- 4. the Python module from the install prefix (when the build has it),
# with the interpreter the build found
load_cache("${BUILD_DIR}" READ_WITH_PREFIX BUILD_ CAGING_PYTHON_EXECUTABLE)
set(PYTHON "${BUILD_CAGING_PYTHON_EXECUTABLE}")
if(PYTHON AND EXISTS "${prefix}/lib/python3/dist-packages/caging/__init__.py")
  set(ENV{PYTHONPATH} "${prefix}/lib/python3/dist-packages")
  # (no ';' in the code: CMake would split it into several arguments)
  run("import caging from the install prefix" py_out "${PYTHON}" -c
      "import caging, sys\nr = caging.cages(sys.argv[1])\nprint(caging.__file__)\nprint('python_sets', len(r.solution_sets))"
      "${OBJECT}")
  if(NOT py_out MATCHES "^${prefix}/lib/python3/dist-packages/caging/__init__.py" OR NOT py_out MATCHES "python_sets ${EXPECTED_SETS}")
    message(FATAL_ERROR "the installed Python module: ${py_out}, expected ${EXPECTED_SETS} sets from ${prefix}")
  endif()
  message(STATUS "python from the install prefix: ${py_out}")
endif()
if(PYTHON)
  message(STATUS "install_package: ${EXPECTED_SETS} solution sets through find_package, pkg-config, bin/caging and Python")
else()
  message(STATUS "install_package: ${EXPECTED_SETS} solution sets through find_package, pkg-config and bin/caging")
endif()
