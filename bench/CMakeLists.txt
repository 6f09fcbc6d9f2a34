find_package(benchmark REQUIRED)
add_executable(bench_two_finger bench_two_finger.cpp)
target_link_libraries(bench_two_finger PRIVATE caging::core benchmark::benchmark caging_warnings)
target_compile_definitions(bench_two_finger PRIVATE CAGING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
