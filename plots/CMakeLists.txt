# gnuplot figures built from result files.
add_library(workbench_plots INTERFACE)
target_link_libraries(workbench_plots INTERFACE workbench_core)
