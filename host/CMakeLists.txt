# bspline::vulkan, the Vulkan evaluator (the `bspline` tool is in cli/). Needs only Vulkan's
# headers, volk's source and glslang; the loader is opened at run time.
find_path(VULKAN_INCLUDE_DIR vulkan/vulkan.h REQUIRED)
find_path(VOLK_SOURCE_DIR volk.c REQUIRED)   # Debian's libvulkan-volk-dev ships volk.h and volk.c

include(${PROJECT_SOURCE_DIR}/cmake/SpirvHeader.cmake)

# Shaders -> SPIR-V headers in the build folder; one source per shader, precision by a define,
# evaluate.comp's vec4 blocks (evaluate_blocks_*) by another, its packed vec3 stores
# (evaluate_scalar_*, for devices with scalarBlockLayout) by a third, and float32's grids at the
# double t (evaluate_grid_f32) by a fourth.
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated})
set(shader_headers "")
foreach(variant evaluate evaluate_blocks evaluate_scalar evaluate_grid write_only)
  set(shader ${variant})
  set(variant_defines "")
  if(variant STREQUAL "evaluate_blocks")
    set(shader evaluate)
    set(variant_defines BSPLINE_VEC4_BLOCKS)
  elseif(variant STREQUAL "evaluate_scalar")
    set(shader evaluate)
    set(variant_defines BSPLINE_SCALAR_STORES)
  elseif(variant STREQUAL "evaluate_grid")
    set(shader evaluate)
    set(variant_defines BSPLINE_DOUBLE_GRID)
  endif()
  set(precisions f32 f64)
  if(variant STREQUAL "evaluate_grid")
    set(precisions f32)  # float64 computes the grid as the CPU does anyway
  endif()
  foreach(precision ${precisions})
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
  src/chunk_stream.cpp
  src/context.cpp
  src/curve_job.cpp
  src/device_splines.cpp
  src/pipeline_store.cpp
  src/dispatcher.cpp
  src/evaluator.cpp
  src/kernel.cpp
  ${shader_headers})
# shaders/interface.h is the one source of what host and shader agree on; testing/ holds the
# tests' knobs (not installed).
target_include_directories(bspline_vulkan_objects
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${generated} ${VOLK_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_compile_definitions(bspline_vulkan_objects PRIVATE VK_NO_PROTOTYPES)
target_link_libraries(bspline_vulkan_objects PUBLIC bspline::core PRIVATE bspline_warnings)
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

install(TARGETS bspline_vulkan EXPORT bspline-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/bspline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The tests' and benchmarks' knobs (host/testing), which the installed library also holds.
add_library(bspline_vulkan_testing INTERFACE)
target_include_directories(bspline_vulkan_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_link_libraries(bspline_vulkan_testing INTERFACE bspline_vulkan)

if(BSPLINE_BUILD_CLI)
  add_subdirectory(cli)
endif()
