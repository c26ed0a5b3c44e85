# The `bspline` command-line tool, over bspline::core and bspline::vulkan.
find_package(CLI11 CONFIG REQUIRED)          # argument parsing, subcommands, --help
find_package(nlohmann_json CONFIG REQUIRED)  # reading spline JSON files with located errors
find_package(PNG REQUIRED)                   # libpng writes the PNG plot
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated})

# The PNG plot's graphics shaders.
foreach(stage vert frag)
  bspline_spirv_header(OUTPUT ${generated}/plot_${stage}.h SOURCE ${PROJECT_SOURCE_DIR}/shaders/plot.${stage}
    NAME plot_${stage})
endforeach()
# The plot's renderer reaches Vulkan through a volk of its own (the library's is private to
# it): the CLI is a host that owns its device and lends it to the evaluator.
add_library(bspline_cli_volk OBJECT ${VOLK_SOURCE_DIR}/volk.c)
target_include_directories(bspline_cli_volk PRIVATE ${VOLK_SOURCE_DIR} ${VULKAN_INCLUDE_DIR})
target_compile_definitions(bspline_cli_volk PRIVATE VK_NO_PROTOTYPES)

# The CLI's logic as a library, so tests can call the readers and writers directly.
add_library(bspline_cli_lib STATIC
  calculus.cpp
  commands.cpp
  demo.cpp
  devices.cpp
  io.cpp
  npy.cpp
  output.cpp
  plot.cpp
  plot_device.cpp
  plot_png.cpp
  spline_json.cpp
  ${generated}/plot_vert.h
  ${generated}/plot_frag.h
  $<TARGET_OBJECTS:bspline_cli_volk>)
set_source_files_properties(plot_png.cpp plot_device.cpp PROPERTIES COMPILE_DEFINITIONS VK_NO_PROTOTYPES
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>)
target_include_directories(bspline_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${generated} ${VOLK_SOURCE_DIR})
target_link_libraries(bspline_cli_lib PUBLIC bspline::core bspline::vulkan
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG ${CMAKE_DL_LIBS} bspline_warnings)

add_executable(bspline main.cpp)
set_target_properties(bspline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host)  # build/host/bspline
target_link_libraries(bspline PRIVATE bspline_cli_lib CLI11::CLI11 bspline_warnings)
install(TARGETS bspline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
