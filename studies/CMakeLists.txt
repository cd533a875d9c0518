# Scripted accuracy studies.
add_library(workbench_studies INTERFACE)
target_link_libraries(workbench_studies INTERFACE workbench_core)

# Benchmarks (executables that print figures; not tests).
add_executable(nlp_evaluation_benchmark benchmarks/nlp_evaluation_benchmark.cc)
target_link_libraries(nlp_evaluation_benchmark PRIVATE workbench_task
                      workbench_warnings)
