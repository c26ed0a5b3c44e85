# The `bspline` command-line tool (the Vulkan library bspline::vulkan will live beside it).
find_package(CLI11 CONFIG REQUIRED)          # argument parsing, subcommands, --help
find_package(nlohmann_json CONFIG REQUIRED)  # reading spline JSON files with located errors

# The CLI's logic as a library, so tests can call the readers and writers directly.
add_library(bspline_cli_lib STATIC
  cli/commands.cpp
  cli/demo.cpp
  cli/io.cpp
  cli/npy.cpp
  cli/output.cpp
  cli/spline_json.cpp)
target_include_directories(bspline_cli_lib PUBLIC cli)
target_link_libraries(bspline_cli_lib PUBLIC bspline::core PRIVATE nlohmann_json::nlohmann_json bspline::warnings)

add_executable(bspline cli/main.cpp)
target_link_libraries(bspline PRIVATE bspline_cli_lib CLI11::CLI11 bspline::warnings)
install(TARGETS bspline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
