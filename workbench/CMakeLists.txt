# Core library: models, autodiff scalars, NLP, collocation, contact and
# transcription.
add_library(workbench_core
  common/input_error.cc
  common/file_output.cc
  common/pi_expression.cc
  common/toml_reader.cc
  model/multibody_model.cc
  model/multibody_algorithms.cc
  model/model_file.cc
  model/dynamics_model.cc
  nlp/sparse_nlp.cc
  collocation/collocation_scheme.cc
  collocation/backward_euler.cc
  collocation/trapezoidal.cc
  collocation/hermite_simpson.cc
  collocation/radau.cc
  transcription/trajectory.cc
  transcription/multiplier_tracks.cc
  transcription/transcription.cc
  nlp/ipopt_solver.cc
)
add_library(workbench::core ALIAS workbench_core)
target_include_directories(workbench_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(workbench_core
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE nlohmann_json::nlohmann_json
  PRIVATE workbench_warnings tomlplusplus::tomlplusplus PkgConfig::IPOPT)
target_compile_definitions(workbench_core PUBLIC
  WORKBENCH_SOURCE_DATA_DIR="${WORKBENCH_SOURCE_DATA_DIR}")

# Tasks: task files, guesses, staged solves and result folders. Above the
# core and the integrators (physics-based guesses and error measurements
# integrate the dynamics with CVODE).
add_library(workbench_task
  task/solve.cc
  task/task_file.cc
  guess/physics_guess.cc
  task/result_reader.cc
  task/nlp_size_estimate.cc
)
add_library(workbench::task ALIAS workbench_task)
target_link_libraries(workbench_task
  PUBLIC workbench_core workbench_integrators
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
          workbench_warnings)
