# One libFuzzer harness per file reader: NAME_fuzzer.cc feeds its input to
# the reader NAME of fuzz/readers.h, which states the contract it checks.
# scripts/fuzz builds and runs them.
add_library(tetrabot_fuzz_readers STATIC readers.cc)
target_include_directories(tetrabot_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tetrabot_fuzz_readers PUBLIC tetrabot PRIVATE tetrabot_warnings)
add_custom_target(fuzzers)
foreach(_reader robot_spec evolve_config experiment conditions controller replay checkpoint
        run_result experiment_result robustness)
  add_executable(${_reader}_fuzzer ${_reader}_fuzzer.cc)
  target_link_libraries(${_reader}_fuzzer PRIVATE tetrabot_fuzz_readers tetrabot_warnings)
  target_link_options(${_reader}_fuzzer PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${_reader}_fuzzer)
endforeach()
