# Benchmark programs, run by hand (bench/run.sh); never part of ctest.
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE bspline::core bspline_warnings)
add_executable(bench_vulkan bench_vulkan.cpp)
target_link_libraries(bench_vulkan PRIVATE bspline::core bspline::vulkan bspline_vulkan_testing bspline_warnings)
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE bspline::core bspline::vulkan bspline_warnings)
