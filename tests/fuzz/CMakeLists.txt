# Fuzzing (docs/development.md). fuzz_replay runs the seed corpus and the regression files through the fuzz
# entry points without libFuzzer: part of the normal test suite. With MAVRISK_FUZZ (preset `fuzz`,
# clang) the libFuzzer executables fuzz_project and fuzz_cli are built as well.
add_library(mavrisk_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(mavrisk_fuzz_targets PUBLIC mavrisk_cli mavrisk_options)
target_compile_definitions(mavrisk_fuzz_targets PRIVATE MAVRISK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fuzz_replay fuzz_replay.cpp)
target_link_libraries(fuzz_replay PRIVATE mavrisk_fuzz_targets mavrisk_options)
set(MAVRISK_FUZZ_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
if(TARGET mavrisk)  # not in the fuzz build, which has no test suite
  add_test(NAME fuzz_replay_project COMMAND fuzz_replay project "${MAVRISK_FUZZ_DIR}/corpus/project"
                                            "${MAVRISK_FUZZ_DIR}/regressions")
  add_test(NAME fuzz_replay_cli COMMAND fuzz_replay cli "${MAVRISK_FUZZ_DIR}/corpus/cli")
  set_tests_properties(fuzz_replay_project fuzz_replay_cli PROPERTIES LABELS "core;fuzz")
endif()

if(MAVRISK_FUZZ)
  foreach(t project cli)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE mavrisk_fuzz_targets mavrisk_options)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
