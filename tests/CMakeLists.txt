find_package(GTest REQUIRED)
include(GoogleTest)

# workbench_add_test(NAME SOURCE... [LIBS lib...]): one GoogleTest executable,
# its tests registered with CTest and run from the source tree's root so that
# shipped files are found by relative path. Every test carries the CTest
# label "unit", or "sanitize" when its executable is in
# WORKBENCH_SANITIZE_TESTS (the sanitizer stage of CI, scripts/sanitize.sh).
function(workbench_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE workbench_test_support workbench_task
                        ${ARG_LIBS} GTest::gtest_main workbench_warnings)
  # The tests' own code (set-up and assertions) at -O1: the solves they run
  # are the libraries' optimized code, and -O3 costs a third more compile
  # time for no test-time gain.
  target_compile_options(${name} PRIVATE -O1)
  # One precompiled header for every test (tests/support/precompiled.h):
  # GoogleTest, Eigen and the task interfaces are parsed once, not in each
  # test object (about 1.7 s of CPU each at -O1).
  if(WORKBENCH_PRECOMPILED_HEADERS)
    get_property(pch_owner GLOBAL PROPERTY WORKBENCH_TEST_PCH_OWNER)
    if(pch_owner)
      target_precompile_headers(${name} REUSE_FROM ${pch_owner})
    else()
      target_precompile_headers(${name} PRIVATE
                                ${CMAKE_CURRENT_SOURCE_DIR}/support/precompiled.h)
      set_property(GLOBAL PROPERTY WORKBENCH_TEST_PCH_OWNER ${name})
    endif()
  endif()
  set(labels unit)
  if(name IN_LIST WORKBENCH_SANITIZE_TESTS)
    set(labels sanitize)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

# The tests of the sanitizer stage: file readers, model, collocation, NLP
# assembly and the command line (scripts/sanitize.sh builds only these and
# the fuzz targets). The long solver tests are left to the full run.
set(WORKBENCH_SANITIZE_TESTS
  dual_test
  multibody_properties_test
  dynamics_model_test
  chain_dynamics_test
  sparse_nlp_test
  sparse_ldl_test
  ipopt_ldl_bridge_test
  model_file_test
  cli_errors_test
  collocation_scheme_test
  trajectory_csv_test
  trajectory_file_test
  task_file_test
  transcription_derivatives_test
  fuzz_regression_test
  memory_guard_test
  solver_failure_test
)

add_library(workbench_test_support INTERFACE)
target_include_directories(workbench_test_support INTERFACE ${PROJECT_SOURCE_DIR}
                           ${WORKBENCH_BUILD_INCLUDE_DIR})
target_compile_definitions(workbench_test_support INTERFACE
  WORKBENCH_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WORKBENCH_BINARY="$<TARGET_FILE:workbench>")

# Autodiff
workbench_add_test(dual_test autodiff/dual_test.cc)
workbench_add_test(taped_dual_test autodiff/taped_dual_test.cc)

# Model
workbench_add_test(multibody_properties_test model/multibody_properties_test.cc)
workbench_add_test(dynamics_model_test model/dynamics_model_test.cc)
workbench_add_test(chain_dynamics_test model/chain_dynamics_test.cc)

# NLP
workbench_add_test(sparse_nlp_test nlp/sparse_nlp_test.cc)
workbench_add_test(sparse_ldl_test nlp/sparse_ldl_test.cc)
workbench_add_test(pivoting_ldl_test nlp/pivoting_ldl_test.cc)
workbench_add_test(ipopt_ldl_bridge_test nlp/ipopt_ldl_bridge_test.cc)

# Model file
workbench_add_test(model_file_test model/model_file_test.cc)
workbench_add_test(cli_errors_test cli/cli_errors_test.cc)
workbench_add_test(solve_command_test cli/solve_command_test.cc)
add_dependencies(cli_errors_test workbench)
add_dependencies(solve_command_test workbench)

# Collocation
workbench_add_test(collocation_scheme_test collocation/collocation_scheme_test.cc)

# Integrators
workbench_add_test(cvode_integrator_test integrators/cvode_integrator_test.cc LIBS workbench_integrators)
workbench_add_test(multibody_ode_test integrators/multibody_ode_test.cc LIBS workbench_integrators)
workbench_add_test(compliant_ground_test integrators/compliant_ground_test.cc LIBS workbench_integrators)
workbench_add_test(physics_guess_test guess/physics_guess_test.cc)
workbench_add_test(energy_test integrators/energy_test.cc LIBS workbench_integrators)
workbench_add_test(closed_form_test integrators/closed_form_test.cc LIBS workbench_integrators)
workbench_add_test(trajectory_csv_test integrators/trajectory_csv_test.cc LIBS workbench_integrators)
workbench_add_test(collocation_error_test integrators/collocation_error_test.cc LIBS workbench_integrators)
workbench_add_test(replay_test integrators/replay_test.cc LIBS workbench_integrators)
workbench_add_test(convergence_order_test integrators/convergence_order_test.cc LIBS workbench_integrators)
workbench_add_test(analyze_command_test integrators/analyze_command_test.cc LIBS workbench_integrators)
add_dependencies(analyze_command_test workbench)
workbench_add_test(simulate_command_test integrators/simulate_command_test.cc LIBS workbench_integrators)
add_dependencies(simulate_command_test workbench)

# Transcription
workbench_add_test(block_move_test transcription/block_move_test.cc)
workbench_add_test(sliding_block_test transcription/sliding_block_test.cc)
workbench_add_test(contact_strategy_test contact/contact_strategy_test.cc)
workbench_add_test(mode_schedule_test contact/mode_schedule_test.cc)
workbench_add_test(scheduled_strategy_test contact/scheduled_strategy_test.cc)
workbench_add_test(contact_constraints_test contact/contact_constraints_test.cc)
workbench_add_test(transcription_options_test transcription/transcription_options_test.cc)
workbench_add_test(multiplier_transfer_test transcription/multiplier_transfer_test.cc)

# Poses
workbench_add_test(kneeling_pose_test model/kneeling_pose_test.cc)

# Plots
workbench_add_test(plot_data_test plots/plot_data_test.cc LIBS workbench_plots)
workbench_add_test(study_figures_test plots/study_figures_test.cc LIBS workbench_plots)
workbench_add_test(plot_command_test plots/plot_command_test.cc)
add_dependencies(plot_command_test workbench)

# Mesh refinement
workbench_add_test(refinement_strategy_test meshrefine/refinement_strategy_test.cc LIBS workbench_meshrefine)
workbench_add_test(solve_task_on_mesh_test meshrefine/solve_task_on_mesh_test.cc)
workbench_add_test(refine_loop_test meshrefine/refine_loop_test.cc LIBS workbench_meshrefine)
workbench_add_test(replay_goal_test meshrefine/replay_goal_test.cc LIBS workbench_meshrefine)
workbench_add_test(refine_command_test meshrefine/refine_command_test.cc)
add_dependencies(refine_command_test workbench)
workbench_add_test(refine_task_file_test meshrefine/refine_task_file_test.cc LIBS workbench_meshrefine)

# Task file
workbench_add_test(task_file_test task/task_file_test.cc)
workbench_add_test(polish_test task/polish_test.cc LIBS workbench_meshrefine)
workbench_add_test(polish_order_test task/polish_order_test.cc LIBS workbench_meshrefine workbench_integrators)
workbench_add_test(transcription_derivatives_test transcription/transcription_derivatives_test.cc)
workbench_add_test(dynamics_terms_test transcription/dynamics_terms_test.cc)

# Studies and error-threshold regression tests
workbench_add_test(study_test studies/study_test.cc LIBS workbench_studies workbench_plots)
add_dependencies(study_test workbench)
workbench_add_test(error_threshold_test regression/error_threshold_test.cc LIBS workbench_integrators)

# I/O layer, enum names and the library entry point
workbench_add_test(trajectory_file_test io/trajectory_file_test.cc)
workbench_add_test(name_table_test common/name_table_test.cc)
workbench_add_test(solver_test solver/solver_test.cc)

# Reliability: the fuzz targets' regression inputs, the memory guard, solver
# failures as exit 3, and reproducible studies.
workbench_add_test(fuzz_regression_test reliability/fuzz_regression_test.cc
                   LIBS workbench_fuzz_targets)
workbench_add_test(memory_guard_test reliability/memory_guard_test.cc)
add_dependencies(memory_guard_test workbench)
workbench_add_test(solver_failure_test reliability/solver_failure_test.cc)
add_dependencies(solver_failure_test workbench)
workbench_add_test(study_determinism_test
                   reliability/study_determinism_test.cc)
add_dependencies(study_determinism_test workbench)

# What scripts/sanitize.sh builds for the "sanitize" label.
add_custom_target(sanitize_tests DEPENDS ${WORKBENCH_SANITIZE_TESTS} workbench)

# scripts/slurm_study.sh on a single-node Slurm started by the test (label
# "slurm"; skipped when slurm-wlm or munge is not installed).
add_test(NAME slurm_study_test
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_study_test.sh
                 $<TARGET_FILE:workbench>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_study_test PROPERTIES LABELS slurm
                     SKIP_RETURN_CODE 77 TIMEOUT 300)

# The results page script (docs/results.md)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME results_page_test
           COMMAND ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/tests/scripts/results_page_test.py)
  # compare_builds.py's seed copies of task files.
  add_test(NAME compare_builds_test
           COMMAND ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/tests/scripts/compare_builds_test.py)
  # Source sizes: no file over 800 lines, no function outside tests/ over 120.
  add_test(NAME code_size_test
           COMMAND ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/scripts/code_size.py
                   ${PROJECT_SOURCE_DIR})
endif()
