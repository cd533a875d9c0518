# One file per contact strategy (registered in contact/strategy_list.h).
file(GLOB WORKBENCH_CONTACT_STRATEGY_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/contact/*_strategy.cc)
list(REMOVE_ITEM WORKBENCH_CONTACT_STRATEGY_SOURCES
     ${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_strategy.cc)
list(SORT WORKBENCH_CONTACT_STRATEGY_SOURCES)

# Core library: models, autodiff scalars, NLP, collocation, contact and
# transcription.
add_library(workbench_core
  common/input_error.cc
  common/file_output.cc
  common/pi_expression.cc
  common/toml_reader.cc
  model/multibody_model.cc
  model/multibody_algorithms.cc
  model/chain_kinematics.cc
  model/chain_dynamics.cc
  model/model_file.cc
  model/dynamics_model.cc
  nlp/sparse_nlp.cc
  collocation/collocation_scheme.cc
  collocation/backward_euler.cc
  collocation/trapezoidal.cc
  collocation/hermite_simpson.cc
  collocation/radau.cc
  transcription/trajectory.cc
  io/csv_table.cc
  io/trajectory_file.cc
  transcription/multiplier_tracks.cc
  transcription/transcription_options.cc
  transcription/transcription.cc
  transcription/dynamics_blocks.cc
  transcription/dynamics_terms.cc
  transcription/defect_blocks.cc
  transcription/contact_blocks.cc
  transcription/objective_blocks.cc
  transcription/multiplier_rows.cc
  contact/contact_strategy.cc
  ${WORKBENCH_CONTACT_STRATEGY_SOURCES}
  contact/contact_schedule.cc
  contact/mode_schedule.cc
  nlp/ipopt_solver.cc
  nlp/amd_order.cc
  nlp/pivoting_ldl.cc
  nlp/ruiz_scaling.cc
  nlp/sparse_ldl.cc
  nlp/ipopt_ldl_bridge.cc
)
add_library(workbench::core ALIAS workbench_core)
set_target_properties(workbench_core PROPERTIES EXPORT_NAME core)
workbench_include_directories(workbench_core)
target_link_libraries(workbench_core
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE nlohmann_json::nlohmann_json
  PRIVATE workbench_warnings tomlplusplus::tomlplusplus PkgConfig::IPOPT amd dmumps_seq)
target_compile_definitions(workbench_core PRIVATE
  WORKBENCH_SOURCE_DATA_DIR="${WORKBENCH_SOURCE_DATA_DIR}"
  WORKBENCH_INSTALL_DATA_DIR="${WORKBENCH_INSTALL_DATA_DIR}")
if(WORKBENCH_PRECOMPILED_HEADERS)
  target_precompile_headers(workbench_core PRIVATE
                            ${CMAKE_CURRENT_SOURCE_DIR}/common/precompiled.h)
endif()

# Tasks: task files, guesses, staged solves and result folders. Above the
# core and the integrators (physics-based guesses and error measurements
# integrate the dynamics with CVODE).
add_library(workbench_task
  task/solve.cc
  task/polish.cc
  task/task_file.cc
  task/task_file_sections.cc
  guess/physics_guess.cc
  guess/physics_simulation.cc
  guess/physics_guess_report.cc
  task/result_folder.cc
  task/nlp_size_estimate.cc
  analysis/trajectory_analysis.cc
  analysis/contact_phases.cc
  solver/solver.cc
)
add_library(workbench::task ALIAS workbench_task)
set_target_properties(workbench_task PROPERTIES EXPORT_NAME task)
target_link_libraries(workbench_task
  PUBLIC workbench_core workbench_integrators
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
          workbench_warnings)
if(WORKBENCH_PRECOMPILED_HEADERS)
  target_precompile_headers(workbench_task PRIVATE
                            ${CMAKE_CURRENT_SOURCE_DIR}/common/precompiled.h)
endif()
