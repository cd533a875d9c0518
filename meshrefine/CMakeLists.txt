# Error-driven mesh refinement: strategies (uniform, h, hp) and the refine
# loop above the task solver.
add_library(workbench_meshrefine STATIC
  refinement_strategy.cc
  refine_loop.cc
  replay_goal.cc
)
add_library(workbench::meshrefine ALIAS workbench_meshrefine)
set_target_properties(workbench_meshrefine PROPERTIES EXPORT_NAME meshrefine)
target_link_libraries(workbench_meshrefine
  PUBLIC workbench_task
  PRIVATE workbench_warnings)
