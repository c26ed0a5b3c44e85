find_package(GTest REQUIRED)
include(GoogleTest)

# One file per concept of the core and the CLI; one executable so the build stays small.
add_executable(bspline_tests
  test_knots.cpp
  test_knot_insertion.cpp
  test_span.cpp
  test_basis.cpp
  test_banded.cpp
  test_boundary.cpp
  test_not_a_knot.cpp
  test_calculus.cpp
  test_roots.cpp
  test_interpolate.cpp
  test_spline.cpp
  test_io.cpp
  test_cli.cpp
  test_cli_calculus.cpp
  test_scipy.cpp
  test_malformed_jobs.cpp
  test_vulkan.cpp
  test_vector_stores.cpp
  test_batch.cpp
  test_float32.cpp
  test_float32_grids.cpp
  test_plot.cpp
  test_limits.cpp
  test_long_runs.cpp
  test_resources.cpp
  test_parallel.cpp)
target_link_libraries(bspline_tests PRIVATE bspline::core bspline::vulkan bspline_vulkan_testing bspline_cli_lib GTest::gtest_main bspline_warnings)
target_compile_definitions(bspline_tests PRIVATE BSPLINE_EXE="$<TARGET_FILE:bspline>"
  BSPLINE_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(bspline_tests bspline)
# The Vulkan tests (and the CLI's default --device auto) run on Mesa's lavapipe.
file(GLOB lavapipe_icd /usr/share/vulkan/icd.d/lvp_icd.*.json)
if(NOT lavapipe_icd)
  message(WARNING "lavapipe (mesa-vulkan-drivers) not found: the Vulkan tests will fail")
  set(lavapipe_icd /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
endif()
list(GET lavapipe_icd 0 lavapipe_icd)
gtest_discover_tests(bspline_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=${lavapipe_icd}")

# The embedding host: links libvulkan itself (the one place that does) and calls Vulkan through
# its prototypes beside bspline::vulkan, which adopts its device.
find_library(VULKAN_LIBRARY NAMES vulkan REQUIRED)
add_executable(bspline_embedding_tests test_embedding.cpp)
target_link_libraries(bspline_embedding_tests PRIVATE bspline::core bspline::vulkan ${VULKAN_LIBRARY}
  GTest::gtest_main bspline_warnings)
target_compile_options(bspline_embedding_tests PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>)
gtest_discover_tests(bspline_embedding_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=${lavapipe_icd}")

# Sanitizer build: Vulkan's driver and layer stay mapped for LeakSanitizer, and its one
# suppression, for the validation layer's own teardown (see sanitizer_hooks.cpp).
if(BSPLINE_SANITIZE)
  target_compile_definitions(bspline_tests PRIVATE BSPLINE_TESTS_SANITIZED=1)  # helpers::sanitizer_build
  add_library(bspline_sanitizer_hooks OBJECT sanitizer_hooks.cpp)
  foreach(program bspline_tests bspline_embedding_tests bspline)
    target_link_libraries(${program} PRIVATE bspline_sanitizer_hooks ${CMAKE_DL_LIBS})
    target_link_options(${program} PRIVATE -Wl,--export-dynamic-symbol=dlclose)  # the loader's calls bind to it
  endforeach()
endif()

# volk's symbols must not be visible outside the library (see host/CMakeLists.txt).
add_test(NAME VulkanLibrary.ExportsNoVolkSymbols
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_no_volk_symbols.sh $<TARGET_FILE:bspline_vulkan>)

# find_package(bspline) from a fresh install: examples/consumer builds and runs. A sanitized
# install needs the sanitizers' runtime (and the hooks above) in the consumer too.
set(consumer_compile_flags "")
set(consumer_link_flags "")
if(BSPLINE_SANITIZE)
  set(consumer_compile_flags "-fsanitize=address,undefined")
  set(consumer_link_flags
      "-fsanitize=address,undefined $<TARGET_OBJECTS:bspline_sanitizer_hooks> -ldl -Wl,--export-dynamic-symbol=dlclose")
endif()
add_test(NAME Package.ConsumerBuildsAgainstAFreshInstall
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
          "-DCOMPILE_FLAGS=${consumer_compile_flags}" "-DLINK_FLAGS=${consumer_link_flags}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(Package.ConsumerBuildsAgainstAFreshInstall PROPERTIES
  ENVIRONMENT "VK_DRIVER_FILES=${lavapipe_icd}" TIMEOUT 300)
