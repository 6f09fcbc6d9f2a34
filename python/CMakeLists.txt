# The Python module `caging` (pybind11): the extension caging._caging over the
# libraries' facades, and the pure-Python package around it (caging.batch).
# The importable package is assembled in ${CMAKE_BINARY_DIR}/python/caging.
#
# Debian's pybind11 and numpy belong to Debian's interpreter (/usr/bin/python3);
# another python3 earlier on PATH (pyenv, a venv) could not import them, so
# that interpreter is preferred unless Python3_EXECUTABLE is given.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})  # pybind11 2.10's FindPythonLibsNew
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "caging: Python bindings off (need python3-dev and pybind11-dev)")
  return()
endif()

set(CAGING_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/caging)
# For tests/install: the interpreter the module is built for.
set(CAGING_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "interpreter of the caging module")
pybind11_add_module(_caging MODULE NO_EXTRAS src/module.cpp src/objects.cpp src/cages.cpp src/checks.cpp src/robust.cpp)
target_include_directories(_caging PRIVATE src)
target_link_libraries(_caging PRIVATE caging::core caging_warnings)
foreach(module planners validation reports importers)
  if(TARGET caging_${module})
    target_link_libraries(_caging PRIVATE caging::${module})
    string(TOUPPER ${module} upper)
    target_compile_definitions(_caging PRIVATE CAGING_HAVE_${upper}=1)
  endif()
endforeach()
target_compile_definitions(_caging PRIVATE CAGING_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CAGING_VERSION="${PROJECT_VERSION}")
set_target_properties(_caging PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CAGING_PYTHON_DIR})
include(${PROJECT_SOURCE_DIR}/cmake/CagingUnity.cmake)
caging_unity_build(_caging)

# The pure-Python files beside the extension, copied on every build that changes them.
file(GLOB CAGING_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/caging/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/caging/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/caging/py.typed)
set(copied)
foreach(file ${CAGING_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${CAGING_PYTHON_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${file} ${CAGING_PYTHON_DIR}/${name}
                     DEPENDS ${file} COMMENT "python/caging/${name}")
  list(APPEND copied ${CAGING_PYTHON_DIR}/${name})
endforeach()
add_custom_target(caging_python ALL DEPENDS ${copied} _caging)

# Installed beside the libraries: PREFIX/lib/python3/dist-packages/caging (Debian's layout).
set(CAGING_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "where `cmake --install` puts the caging package")
install(TARGETS _caging LIBRARY DESTINATION ${CAGING_PYTHON_INSTALL_DIR}/caging)
install(FILES ${CAGING_PYTHON_FILES} DESTINATION ${CAGING_PYTHON_INSTALL_DIR}/caging)

if(CAGING_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    message(STATUS "caging: Python tests off (need python3-pytest and python3-numpy)")
  else()
    file(GLOB CAGING_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(test ${CAGING_PYTHON_TESTS})
      get_filename_component(name ${test} NAME_WE)
      add_test(NAME python_${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
      set_tests_properties(python_${name} PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CAGING_BINARY=$<TARGET_FILE:caging>;CAGING_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
        LABELS python TIMEOUT 900)
      if(name STREQUAL "test_batch")
        # A local Dask cluster of two worker processes: two of ctest's -j slots.
        set_tests_properties(python_${name} PROPERTIES PROCESSORS 2)
      endif()
    endforeach()
  endif()
endif()
