# Readers of user files as fuzz targets (fuzz_targets.h), and with
# WORKBENCH_FUZZ one libFuzzer executable per target, <name>_fuzzer
# (clang, in the sanitizer build). scripts/fuzz.sh builds the seed corpora
# from the shipped files and runs them.
add_library(workbench_fuzz_targets STATIC fuzz_targets.cc)
target_include_directories(workbench_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(workbench_fuzz_targets
  PUBLIC workbench_task workbench_studies
  PRIVATE workbench_warnings)

if(WORKBENCH_FUZZ)
  # In the order of Targets().
  set(targets model_toml task_toml study_toml trajectory_csv multipliers_csv
              summary_json pi_expression)
  set(fuzzers "")
  set(index 0)
  foreach(target ${targets})
    add_executable(${target}_fuzzer fuzzer_main.cc)
    target_compile_definitions(${target}_fuzzer PRIVATE
                               WORKBENCH_FUZZ_TARGET=${index})
    target_link_libraries(${target}_fuzzer PRIVATE workbench_fuzz_targets
                          workbench_warnings)
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzzers ${target}_fuzzer)
    math(EXPR index "${index} + 1")
  endforeach()
  add_custom_target(fuzz_targets DEPENDS ${fuzzers})
endif()
