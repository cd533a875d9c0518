# Error-driven mesh refinement.
add_library(workbench_meshrefine INTERFACE)
target_link_libraries(workbench_meshrefine INTERFACE workbench_core)
