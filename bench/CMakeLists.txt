find_package(benchmark REQUIRED)
add_executable(planning_bench planning_bench.cc)
ecgrasp_set_warnings(planning_bench)
target_link_libraries(planning_bench PRIVATE ecgrasp::ecgrasp benchmark::benchmark)

add_executable(render_bench render_bench.cc)
ecgrasp_set_warnings(render_bench)
target_link_libraries(render_bench PRIVATE ecgrasp::ecgrasp benchmark::benchmark)
target_compile_definitions(render_bench PRIVATE ECGRASP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(perception_bench perception_bench.cc)
target_link_libraries(perception_bench PRIVATE ecgrasp::ecgrasp benchmark::benchmark ${PCL_LIBRARIES})
target_include_directories(perception_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(perception_bench PRIVATE
  ECGRASP_DATA_DIR="${PROJECT_SOURCE_DIR}/data" ECGRASP_BUILD_DIR="${PROJECT_BINARY_DIR}")

add_executable(sim_bench sim_bench.cc)
ecgrasp_set_warnings(sim_bench)
target_link_libraries(sim_bench PRIVATE ecgrasp::ecgrasp benchmark::benchmark)
target_include_directories(sim_bench PRIVATE "${PROJECT_SOURCE_DIR}/test")
target_compile_definitions(sim_bench PRIVATE ECGRASP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(execution_bench execution_bench.cc)
ecgrasp_set_warnings(execution_bench)
target_link_libraries(execution_bench PRIVATE ecgrasp::ecgrasp benchmark::benchmark)
target_include_directories(execution_bench PRIVATE "${PROJECT_SOURCE_DIR}/test")
target_compile_definitions(execution_bench PRIVATE ECGRASP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
