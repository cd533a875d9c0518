# Core library: models, (later) collocation, contact, transcription, NLP, tasks.
add_library(workbench_core
  common/input_error.cc
  model/multibody_model.cc
  model/multibody_algorithms.cc
  model/model_file.cc
  model/dynamics_model.cc
)
add_library(workbench::core ALIAS workbench_core)
target_include_directories(workbench_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(workbench_core
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE workbench_warnings tomlplusplus::tomlplusplus)
target_compile_definitions(workbench_core PUBLIC
  WORKBENCH_SOURCE_DATA_DIR="${WORKBENCH_SOURCE_DATA_DIR}")
