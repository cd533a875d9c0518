# The workbench command. Each subcommand lives in its own *_command.cc.
add_executable(workbench
  main.cc
  cli_options.cc
  model_info_command.cc
  simulate_command.cc
  solve_command.cc
  analyze_command.cc
  plot_command.cc
  refine_command.cc
  study_command.cc
)
target_link_libraries(workbench PRIVATE workbench_task workbench_integrators
  workbench_plots workbench_meshrefine workbench_studies
  Boost::program_options workbench_warnings ${WORKBENCH_JEMALLOC_LIBRARY})
if(WORKBENCH_JEMALLOC_LIBRARY)
  target_compile_definitions(workbench PRIVATE WORKBENCH_WITH_JEMALLOC)
endif()
