# Fuzz targets. With BSPLINE_FUZZ=ON (clang) each links libFuzzer and is run by hand:
#   build-fuzz/tests/fuzz/fuzz_npy -max_total_time=600 tests/fuzz/corpus/npy
# Otherwise each links replay_main.cpp, and ctest replays its corpus (seconds), so every
# finding that was fixed stays fixed.
set(fuzz_targets text_points npy boundary spline_json fit_evaluate)
foreach(target ${fuzz_targets})
  if(BSPLINE_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE bspline::core bspline_cli_lib bspline_warnings)
  add_test(NAME fuzz_replay.${target}
           COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
endforeach()
