# Installs the built project into a fresh prefix, builds examples/consumer against it with
# find_package(bspline), and runs it: it must print 11 samples, f(0) = 0 and f(5) = -1.
# Arguments: -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DGENERATOR= and, for a sanitized build,
# -DCOMPILE_FLAGS= -DLINK_FLAGS= for the consumer.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE result OUTPUT_QUIET)
if(result)
  message(FATAL_ERROR "cmake --install failed: ${result}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${WORK_DIR}/build -G ${GENERATOR}
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix "-DCMAKE_CXX_FLAGS=${COMPILE_FLAGS}"
                        "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}"
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(result)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE result OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(result)
  message(FATAL_ERROR "building the consumer failed:\n${out}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE result OUTPUT_VARIABLE samples
                ERROR_VARIABLE note)
if(result)
  message(FATAL_ERROR "the consumer failed (${result}): ${note}")
endif()
string(REGEX MATCHALL "[^\n]+" lines "${samples}")
list(LENGTH lines count)
list(GET lines 0 first)
list(GET lines 10 last)
if(NOT count EQUAL 11 OR NOT first STREQUAL "0 0" OR NOT last STREQUAL "5 -1")
  message(FATAL_ERROR "unexpected samples:\n${samples}")
endif()
message(STATUS "consumer: ${note}")
