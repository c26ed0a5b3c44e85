# bspline_vk, the Python module: pybind11 bindings (src/) over bspline::core and bspline::vulkan,
# and a thin pure-Python layer (bspline_vk/) for SciPy's conventions. The build puts the package
# in build/python/bspline_vk, so `PYTHONPATH=build/python python3 -c "import bspline_vk"` works.
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND AND NOT DEFINED CACHE{BSPLINE_PYTHON_RETRIED} AND EXISTS /usr/bin/python3)
  # The first python3 on PATH (a pyenv or venv one, say) may lack numpy: try Debian's own.
  set(BSPLINE_PYTHON_RETRIED ON CACHE INTERNAL "")
  get_cmake_property(cached CACHE_VARIABLES)
  get_cmake_property(scoped VARIABLES)
  foreach(variable ${cached} ${scoped})
    if(variable MATCHES "^_?Python3_")
      unset(${variable} CACHE)
      unset(${variable})
    endif()
  endforeach()
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter bspline_vk is built for")
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
endif()
if(NOT Python3_FOUND)
  message(STATUS "bspline_vk (Python): skipped, no interpreter with headers and numpy was found "
                 "(python3-dev, python3-numpy; or -DPython3_EXECUTABLE=...)")
  return()
endif()
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND)
  message(STATUS "bspline_vk (Python): skipped, pybind11 was not found (pybind11-dev)")
  return()
endif()
message(STATUS "bspline_vk (Python): building for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/bspline_vk)
pybind11_add_module(bspline_vk_core MODULE NO_EXTRAS  # no LTO: the libraries it links are not LTO objects
  src/module.cpp
  src/arrays.cpp
  src/py_spline.cpp
  src/py_batch.cpp
  src/py_sample.cpp
  src/devices.cpp)
set_target_properties(bspline_vk_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(bspline_vk_core PRIVATE bspline::core bspline::vulkan bspline_warnings)

# The pure-Python files sit beside the extension in the build folder (copied when they change).
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bspline_vk/*.py)
set(copied "")
foreach(source ${python_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${package_dir}/${name}
    DEPENDS ${source} VERBATIM)
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(bspline_vk ALL DEPENDS ${copied} bspline_vk_core)

# cmake --install: the interpreter's site-packages under the install prefix (Debian:
# <prefix>/lib/python3.X/dist-packages, which /usr/local's python3 reads).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '/P', 'base': '/P'})[3:]; print(p[6:] if p.startswith('local/') else p)"
  OUTPUT_VARIABLE site_relative OUTPUT_STRIP_TRAILING_WHITESPACE)
set(BSPLINE_PYTHON_INSTALL_DIR ${site_relative} CACHE STRING "Where cmake --install puts bspline_vk, under the prefix")
install(TARGETS bspline_vk_core LIBRARY DESTINATION ${BSPLINE_PYTHON_INSTALL_DIR}/bspline_vk)
install(FILES ${python_sources} DESTINATION ${BSPLINE_PYTHON_INSTALL_DIR}/bspline_vk)

# The pytest suite, through ctest (and so through the README's test command).
if(BSPLINE_BUILD_TESTS AND BSPLINE_BUILD_CLI)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    message(WARNING "bspline_vk (Python): pytest is missing (python3-pytest): its tests are not run")
    return()
  endif()
  file(GLOB lavapipe_icd /usr/share/vulkan/icd.d/lvp_icd.*.json)
  list(GET lavapipe_icd 0 lavapipe_icd)
  set(environment "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "VK_DRIVER_FILES=${lavapipe_icd}"
    "BSPLINE_EXE=$<TARGET_FILE:bspline>" "PYTHONDONTWRITEBYTECODE=1" "BSPLINE_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "BSPLINE_PYTHON_INSTALL_DIR=${BSPLINE_PYTHON_INSTALL_DIR}")
  if(BSPLINE_SANITIZE)
    # The interpreter is not built with the sanitizers: their runtime is preloaded into it, and
    # leak checking is off (CPython keeps its arenas to the end).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND environment "LD_PRELOAD=${asan}:${ubsan}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${test_files})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME Python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${environment}" TIMEOUT 600)
  endforeach()
endif()
