# Scripted accuracy studies.
add_library(workbench_studies INTERFACE)
target_link_libraries(workbench_studies INTERFACE workbench_core)
