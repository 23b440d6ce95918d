find_package(benchmark REQUIRED)
add_executable(planning_bench planning_bench.cc)
ecgrasp_set_warnings(planning_bench)
target_link_libraries(planning_bench PRIVATE ecgrasp::ecgrasp benchmark::benchmark)
