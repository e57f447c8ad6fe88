# libFuzzer targets (JE_FUZZ=ON, clang only): the scene parser from bytes and `--set` overrides.
# The code under test (sim_core, sim_scene, sim_units) gets libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link); the rest of the tree is built as without JE_FUZZ, so one build
# directory serves scripts/sanitize.sh (the test suite) and scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "JE_FUZZ=ON needs clang (libFuzzer); the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
foreach(lib sim_core sim_scene sim_units)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
foreach(t fuzz_scene fuzz_set)
  add_executable(${t} ${t}.cpp)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE sim_units)
  target_compile_definitions(${t} PRIVATE JE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
# Every corpus input (and the shipped scenes) once (the crash regressions among them), with the sanitizers of the build;
# label `fast`, so scripts/sanitize.sh runs them.
add_test(NAME fuzz_scene_corpus COMMAND fuzz_scene -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scene
  ${CMAKE_SOURCE_DIR}/assets/scenes)
add_test(NAME fuzz_set_corpus COMMAND fuzz_set -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/set)
set_tests_properties(fuzz_scene_corpus fuzz_set_corpus PROPERTIES LABELS fast TIMEOUT 600)
