# A project outside the build that uses the installed package
# (tests/install/run_install_test.cmake configures it with CMAKE_PREFIX_PATH).
# caging::core always; each other library when this installation has it.
cmake_minimum_required(VERSION 3.16)
project(caging_consumer LANGUAGES CXX)

find_package(caging 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE caging::core)
foreach(component IN ITEMS planners validation reports)
  if(TARGET caging::${component})
    string(TOUPPER ${component} upper)
    target_link_libraries(consumer PRIVATE caging::${component})
    target_compile_definitions(consumer PRIVATE CONSUMER_HAVE_${upper}=1)
  endif()
endforeach()
message(STATUS "caging ${caging_VERSION} from ${caging_DIR}, components: ${caging_COMPONENTS}")
