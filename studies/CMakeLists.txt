# Scripted accuracy studies.
add_library(workbench_studies study.cc study_file.cc)
workbench_include_directories(workbench_studies)
target_link_libraries(workbench_studies PUBLIC workbench_task
  PRIVATE nlohmann_json::nlohmann_json workbench_warnings)

# Benchmarks (executables that print figures; not tests).
add_executable(nlp_evaluation_benchmark benchmarks/nlp_evaluation_benchmark.cc)
target_link_libraries(nlp_evaluation_benchmark PRIVATE workbench_task
                      workbench_warnings)

add_executable(ldl_benchmark benchmarks/ldl_benchmark.cc)
target_link_libraries(ldl_benchmark PRIVATE workbench_task workbench_warnings)

# MUMPS phase counter for the benchmarks (LD_PRELOAD; see its header).
add_library(mumps_call_counter MODULE benchmarks/mumps_call_counter.cc)
target_link_libraries(mumps_call_counter PRIVATE ${CMAKE_DL_LIBS}
                      workbench_warnings)
