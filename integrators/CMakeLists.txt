# Time integration of the real dynamics (SUNDIALS CVODE).
add_library(workbench_integrators STATIC
  compliant_ground.cc
  cvode_integrator.cc
  multibody_ode.cc
  trajectory_csv.cc
  quadrature.cc
  collocation_error.cc
  replay.cc
  rollout.cc
)
add_library(workbench::integrators ALIAS workbench_integrators)
set_target_properties(workbench_integrators PROPERTIES EXPORT_NAME integrators)
target_link_libraries(workbench_integrators
  PUBLIC workbench_core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
          workbench_warnings)
