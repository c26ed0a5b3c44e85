# A separate project that uses an installed bspline:
#   cmake --install build --prefix /tmp/bspline
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/bspline && cmake --build /tmp/consumer
cmake_minimum_required(VERSION 3.25)
project(bspline_consumer LANGUAGES CXX)
find_package(bspline 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bspline::core bspline::vulkan)
