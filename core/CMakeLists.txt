# bspline::core: the math of the seed, pure C++20 (no Vulkan, no I/O).
add_library(bspline_core
  src/array_scan.cpp
  src/batch.cpp
  src/banded.cpp
  src/boundary.cpp
  src/collocation.cpp
  src/cyclic.cpp
  src/derivative.cpp
  src/integral.cpp
  src/roots.cpp
  src/error.cpp
  src/interpolate.cpp
  src/knot_insertion.cpp
  src/knots.cpp
  src/point_bases.cpp
  src/reciprocal_table.cpp
  src/spline.cpp
  src/validate_points.cpp
  src/memory.cpp
  src/parallel.cpp)
add_library(bspline::core ALIAS bspline_core)
set_target_properties(bspline_core PROPERTIES EXPORT_NAME core OUTPUT_NAME bspline_core)
target_include_directories(bspline_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(bspline_core PUBLIC cxx_std_20)
find_package(Threads REQUIRED)  # interpolate_all() solves a batch on several threads
target_link_libraries(bspline_core PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:bspline_warnings>)
# GCC contracts a * b + c into one FMA in C++ by default, where the processor has one (the AVX2
# and AVX-512 clones do): that rounds differently, so a result would depend on the processor.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(bspline_core PRIVATE -ffp-contract=off)
  # -Wpsabi warns that a SIMD block returned by value would pass differently between the AVX
  # clones and the baseline: the evaluation's blocks never cross a call (always inlined).
  target_compile_options(bspline_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)
endif()

install(TARGETS bspline_core EXPORT bspline-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/bspline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
