# bspline_spirv_header(OUTPUT <header> SOURCE <file.comp|.vert|.frag> NAME <c-identifier> [DEFINES D1 D2 ...])
# Compiles a GLSL shader (stage from the extension: .comp, .vert, .frag) to SPIR-V at build time with glslangValidator and writes it as
# a C header (`const uint32_t NAME[]`), tracking #includes through a depfile. Nothing
# generated is committed: the header lives in the build folder.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

function(bspline_spirv_header)
  cmake_parse_arguments(ARG "" "OUTPUT;SOURCE;NAME" "DEFINES" ${ARGN})
  set(defines "")
  foreach(define IN LISTS ARG_DEFINES)
    list(APPEND defines "-D${define}")
  endforeach()
  get_filename_component(source "${ARG_SOURCE}" ABSOLUTE)
  get_filename_component(include_dir "${source}" DIRECTORY)
  add_custom_command(
    OUTPUT "${ARG_OUTPUT}"
    COMMAND "${GLSLANG_VALIDATOR}" -V --target-env vulkan1.1 ${defines} -I${include_dir}
            --vn "${ARG_NAME}" --depfile "${ARG_OUTPUT}.d" -o "${ARG_OUTPUT}" "${source}"
    DEPENDS "${source}"
    DEPFILE "${ARG_OUTPUT}.d"
    COMMENT "glslangValidator ${ARG_NAME}"
    VERBATIM)
endfunction()
