# bspline::vulkan (the Vulkan evaluator) and the `bspline` command-line tool.
find_package(CLI11 CONFIG REQUIRED)          # argument parsing, subcommands, --help
find_package(nlohmann_json CONFIG REQUIRED)  # reading spline JSON files with located errors
find_path(VULKAN_INCLUDE_DIR vulkan/vulkan.h REQUIRED)
find_path(VOLK_SOURCE_DIR volk.c REQUIRED)   # Debian's libvulkan-volk-dev ships volk.h and volk.c

include(${PROJECT_SOURCE_DIR}/cmake/SpirvHeader.cmake)

# Shaders -> SPIR-V headers in the build folder; one source per shader, precision by a define.
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated})
set(shader_headers "")
foreach(shader evaluate write_only)
  foreach(precision f32 f64)
    set(defines "")
    if(precision STREQUAL "f64")
      set(defines BSPLINE_FLOAT64)
    endif()
    bspline_spirv_header(OUTPUT ${generated}/${shader}_${precision}.h
      SOURCE ${PROJECT_SOURCE_DIR}/shaders/${shader}.comp NAME ${shader}_${precision} DEFINES ${defines})
    list(APPEND shader_headers ${generated}/${shader}_${precision}.h)
  endforeach()
endforeach()

# volk, compiled here: the only way this project reaches Vulkan (libvulkan is never linked;
# volk opens the loader at run time).
add_library(bspline_volk STATIC ${VOLK_SOURCE_DIR}/volk.c)
set_target_properties(bspline_volk PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
target_include_directories(bspline_volk PUBLIC $<BUILD_INTERFACE:${VOLK_SOURCE_DIR}> $<BUILD_INTERFACE:${VULKAN_INCLUDE_DIR}>)
target_compile_definitions(bspline_volk PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(bspline_volk PRIVATE ${CMAKE_DL_LIBS})

add_library(bspline_vulkan
  src/buffer.cpp
  src/context.cpp
  src/evaluator.cpp
  ${shader_headers})
add_library(bspline::vulkan ALIAS bspline_vulkan)
set_target_properties(bspline_vulkan PROPERTIES EXPORT_NAME vulkan OUTPUT_NAME bspline_vulkan)
target_include_directories(bspline_vulkan
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${generated})
target_link_libraries(bspline_vulkan PUBLIC bspline::core $<BUILD_INTERFACE:bspline_volk>
  PRIVATE ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:bspline::warnings>)
# Vulkan structs are written {sType} and zero the rest, on purpose.
target_compile_options(bspline_vulkan PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>)

# The CLI's logic as a library, so tests can call the readers and writers directly.
add_library(bspline_cli_lib STATIC
  cli/commands.cpp
  cli/demo.cpp
  cli/devices.cpp
  cli/io.cpp
  cli/npy.cpp
  cli/output.cpp
  cli/spline_json.cpp)
target_include_directories(bspline_cli_lib PUBLIC cli)
target_link_libraries(bspline_cli_lib PUBLIC bspline::core bspline::vulkan PRIVATE nlohmann_json::nlohmann_json bspline::warnings)

add_executable(bspline cli/main.cpp)
target_link_libraries(bspline PRIVATE bspline_cli_lib CLI11::CLI11 bspline::warnings)
install(TARGETS bspline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
