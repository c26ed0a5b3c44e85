cmake_minimum_required(VERSION 3.25)
project(bspline VERSION 0.1.0 DESCRIPTION "Interpolating B-splines: CPU solve, Vulkan evaluation" LANGUAGES C CXX)

option(BSPLINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BSPLINE_BUILD_BENCH "Build the benchmark programs" ON)
option(BSPLINE_BUILD_VULKAN "Build bspline::vulkan, the Vulkan evaluator" ON)
option(BSPLINE_BUILD_CLI "Build the bspline command-line tool (needs the Vulkan layer, CLI11, nlohmann-json, libpng)" ON)
option(BSPLINE_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BSPLINE_FUZZ "Build the fuzz targets with libFuzzer (clang; implies the sanitizers)" OFF)
# Default ON: python/CMakeLists.txt builds the module where pybind11, the interpreter and numpy
# are found and says plainly when it skips it.
option(BSPLINE_BUILD_PYTHON "Build the bspline_vk Python module (needs pybind11, python3-dev, numpy)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)

if(BSPLINE_SANITIZE OR BSPLINE_FUZZ)
  # Every object, so that a report points into the project's code wherever it starts.
  # -UNDEBUG: the kernels' assertions run too, whatever the build type. float-cast-overflow is
  # not part of "undefined": a double too large for its integer (a span guess from a huge t).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -UNDEBUG)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(BSPLINE_SANITIZE)
  # -O1 with line tables only (-g1), whatever the build type: the sanitizers' advice, and their
  # reports keep every file and line, at about a third of the compile time of -O2 -g.
  add_compile_options(-O1 -g1)
endif()
if(BSPLINE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BSPLINE_FUZZ needs clang (CXX=clang++ CC=clang) for libFuzzer")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer; main() from the targets
endif()

if(BSPLINE_BUILD_CLI AND NOT BSPLINE_BUILD_VULKAN)
  message(STATUS "BSPLINE_BUILD_VULKAN is OFF: the command-line tool, its tests and the benchmarks are skipped")
  set(BSPLINE_BUILD_CLI OFF)
endif()

# One place for the warning flags every target of the project builds with (never exported).
add_library(bspline_warnings INTERFACE)
target_compile_options(bspline_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast>)

add_subdirectory(core)
if(BSPLINE_BUILD_VULKAN)
  add_subdirectory(host)  # and host/cli with BSPLINE_BUILD_CLI
endif()
# The suite covers the library and the tool together.
if(BSPLINE_BUILD_TESTS AND BSPLINE_BUILD_CLI)
  enable_testing()
  add_subdirectory(tests)
endif()
if((BSPLINE_BUILD_TESTS OR BSPLINE_FUZZ) AND BSPLINE_BUILD_CLI)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(BSPLINE_BUILD_BENCH AND BSPLINE_BUILD_CLI)
  add_subdirectory(bench)
endif()
if(BSPLINE_BUILD_PYTHON AND BSPLINE_BUILD_VULKAN)
  add_subdirectory(python)
elseif(BSPLINE_BUILD_PYTHON)
  message(STATUS "bspline_vk (Python): skipped, it needs the Vulkan layer (BSPLINE_BUILD_VULKAN is OFF)")
endif()

# find_package(bspline) support: bspline::core (and, with the Vulkan layer, bspline::vulkan).
include(CMakePackageConfigHelpers)
install(EXPORT bspline-targets NAMESPACE bspline:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bspline)
configure_package_config_file(cmake/bsplineConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bsplineConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bspline)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bsplineConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bsplineConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/bsplineConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bspline)
