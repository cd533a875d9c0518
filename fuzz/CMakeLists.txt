# Readers of user files as fuzz targets (fuzz_targets.h): the study reader
# (above the studies library) apart from the others, so that each fuzzer
# links only what its reader needs. With WORKBENCH_FUZZ, one libFuzzer
# executable per reader, <target>_fuzzer (clang, in the sanitizer build);
# scripts/fuzz.sh builds the seed corpora and runs them.
add_library(workbench_fuzz_readers STATIC reader_targets.cc)
target_include_directories(workbench_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(workbench_fuzz_readers PUBLIC workbench_task
                      PRIVATE workbench_warnings)
add_library(workbench_fuzz_study STATIC study_target.cc)
target_link_libraries(workbench_fuzz_study PUBLIC workbench_fuzz_readers
                      workbench_studies PRIVATE workbench_warnings)
add_library(workbench_fuzz_targets STATIC fuzz_targets.cc)
target_link_libraries(workbench_fuzz_targets PUBLIC workbench_fuzz_study
                      PRIVATE workbench_warnings)

if(WORKBENCH_FUZZ)
  set(fuzzers "")
  foreach(pair model_toml:ReadModelToml task_toml:ReadTaskToml
               study_toml:ReadStudyToml trajectory_csv:ReadTrajectoryCsv
               multipliers_csv:ReadMultipliersCsv summary_json:ReadSummaryJson
               pi_expression:ReadPiExpression)
    string(REPLACE ":" ";" parts ${pair})
    list(GET parts 0 target)
    list(GET parts 1 reader)
    add_executable(${target}_fuzzer fuzzer_main.cc)
    target_compile_definitions(${target}_fuzzer PRIVATE
                               WORKBENCH_FUZZ_READ=workbench::fuzz::${reader})
    if(target STREQUAL "study_toml")
      target_link_libraries(${target}_fuzzer PRIVATE workbench_fuzz_study)
    else()
      target_link_libraries(${target}_fuzzer PRIVATE workbench_fuzz_readers)
    endif()
    target_link_libraries(${target}_fuzzer PRIVATE workbench_warnings)
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzzers ${target}_fuzzer)
  endforeach()
  add_custom_target(fuzz_targets DEPENDS ${fuzzers})
endif()
