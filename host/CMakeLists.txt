# bspline::vulkan (the Vulkan evaluator) and the `bspline` command-line tool.
find_package(CLI11 CONFIG REQUIRED)          # argument parsing, subcommands, --help
find_package(nlohmann_json CONFIG REQUIRED)  # reading spline JSON files with located errors
find_path(VULKAN_INCLUDE_DIR vulkan/vulkan.h REQUIRED)
find_path(VOLK_SOURCE_DIR volk.c REQUIRED)   # Debian's libvulkan-volk-dev ships volk.h and volk.c

include(${PROJECT_SOURCE_DIR}/cmake/SpirvHeader.cmake)

# Shaders -> SPIR-V headers in the build folder; one source per shader, precision by a define,
# and evaluate.comp's vec4 blocks (evaluate_blocks_*) by another.
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated})
set(shader_headers "")
foreach(variant evaluate evaluate_blocks write_only)
  set(shader ${variant})
  set(variant_defines "")
  if(variant STREQUAL "evaluate_blocks")
    set(shader evaluate)
    set(variant_defines BSPLINE_VEC4_BLOCKS)
  endif()
  foreach(precision f32 f64)
    set(defines ${variant_defines})
    if(precision STREQUAL "f64")
      list(APPEND defines BSPLINE_FLOAT64)
    endif()
    bspline_spirv_header(OUTPUT ${generated}/${variant}_${precision}.h
      SOURCE ${PROJECT_SOURCE_DIR}/shaders/${shader}.comp NAME ${variant}_${precision} DEFINES ${defines})
    list(APPEND shader_headers ${generated}/${variant}_${precision}.h)
  endforeach()
endforeach()

# volk, compiled here: the only way this project reaches Vulkan (libvulkan is never linked;
# volk opens the loader at run time). Its globals (vkCreateInstance, ... as function pointers)
# are named like libvulkan's functions, so they must not be visible outside bspline::vulkan: a
# host linking libvulkan, or its own volk, would bind its calls to them. volk is compiled
# hidden, partially linked with the library's objects into one, and its symbols (vk*, volk*;
# no C++ name starts so; and AddressSanitizer's __odr_asan.vk* twins) made local there.
add_library(bspline_volk OBJECT ${VOLK_SOURCE_DIR}/volk.c)
set_target_properties(bspline_volk PROPERTIES C_VISIBILITY_PRESET hidden)
target_include_directories(bspline_volk PRIVATE ${VOLK_SOURCE_DIR} ${VULKAN_INCLUDE_DIR})
target_compile_definitions(bspline_volk PRIVATE VK_NO_PROTOTYPES)

add_library(bspline_vulkan_objects OBJECT
  src/batch.cpp
  src/buffer.cpp
  src/context.cpp
  src/evaluator.cpp
  src/kernel.cpp
  ${shader_headers})
target_include_directories(bspline_vulkan_objects
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${generated} ${VOLK_SOURCE_DIR})
target_compile_definitions(bspline_vulkan_objects PRIVATE VK_NO_PROTOTYPES)
target_link_libraries(bspline_vulkan_objects PUBLIC bspline::core PRIVATE bspline::warnings)
# Vulkan structs are written {sType} and zero the rest, on purpose.
target_compile_options(bspline_vulkan_objects PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>)

set(combined ${CMAKE_CURRENT_BINARY_DIR}/bspline_vulkan_combined.o)
add_custom_command(OUTPUT ${combined}
  COMMAND ${CMAKE_LINKER} -r -o ${combined} $<TARGET_OBJECTS:bspline_vulkan_objects> $<TARGET_OBJECTS:bspline_volk>
  COMMAND ${CMAKE_OBJCOPY} --wildcard --localize-symbol=vk* --localize-symbol=volk* --localize-symbol=__odr_asan.vk*
          --localize-symbol=__odr_asan.volk* ${combined}
  DEPENDS bspline_vulkan_objects bspline_volk $<TARGET_OBJECTS:bspline_vulkan_objects> $<TARGET_OBJECTS:bspline_volk>
  COMMAND_EXPAND_LISTS VERBATIM
  COMMENT "bspline::vulkan with volk inside, volk's symbols local")
set_source_files_properties(${combined} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
add_library(bspline_vulkan STATIC ${combined})
add_library(bspline::vulkan ALIAS bspline_vulkan)
set_target_properties(bspline_vulkan PROPERTIES EXPORT_NAME vulkan OUTPUT_NAME bspline_vulkan LINKER_LANGUAGE CXX)
target_include_directories(bspline_vulkan
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bspline_vulkan PUBLIC bspline::core ${CMAKE_DL_LIBS})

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
find_package(PNG REQUIRED)  # libpng writes the PNG plot

# The CLI's logic as a library, so tests can call the readers and writers directly.
add_library(bspline_cli_lib STATIC
  cli/commands.cpp
  cli/demo.cpp
  cli/devices.cpp
  cli/io.cpp
  cli/npy.cpp
  cli/output.cpp
  cli/plot.cpp
  cli/plot_png.cpp
  cli/spline_json.cpp
  ${generated}/plot_vert.h
  ${generated}/plot_frag.h
  $<TARGET_OBJECTS:bspline_cli_volk>)
set_source_files_properties(cli/plot_png.cpp PROPERTIES COMPILE_DEFINITIONS VK_NO_PROTOTYPES
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>)
target_include_directories(bspline_cli_lib PUBLIC cli PRIVATE ${generated} ${VOLK_SOURCE_DIR})
target_link_libraries(bspline_cli_lib PUBLIC bspline::core bspline::vulkan
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG ${CMAKE_DL_LIBS} bspline::warnings)

add_executable(bspline cli/main.cpp)
target_link_libraries(bspline PRIVATE bspline_cli_lib CLI11::CLI11 bspline::warnings)
install(TARGETS bspline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS bspline_vulkan EXPORT bspline-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/bspline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
