# `cmake --install build --prefix DIR`: the library for other CMake projects
# (find_package(workbench) then workbench::workbench), the workbench command,
# the shipped models and tasks.
#   DIR/include/workbench/...        headers of the installed libraries
#   DIR/lib/libworkbench_*.a         core, integrators, task, meshrefine
#   DIR/lib/cmake/workbench/         workbenchConfig.cmake and its targets
#   DIR/share/workbench/workbench/   models/ and tasks/ (DataDirectory)
#   DIR/bin/workbench                the command
include(CMakePackageConfigHelpers)

# One target for users: everything the library offers.
add_library(workbench_library INTERFACE)
set_target_properties(workbench_library PROPERTIES EXPORT_NAME workbench)
target_link_libraries(workbench_library INTERFACE workbench_core
  workbench_integrators workbench_task workbench_meshrefine)

install(TARGETS workbench_library workbench_core workbench_integrators
                workbench_task workbench_meshrefine workbench_warnings
        EXPORT workbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS workbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY workbench/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/workbench
        FILES_MATCHING PATTERN "*.h"
        PATTERN "cli" EXCLUDE PATTERN "models" EXCLUDE PATTERN "tasks" EXCLUDE
        PATTERN "task_file_parser.h" EXCLUDE)
foreach(folder integrators meshrefine)
  install(DIRECTORY ${folder}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/workbench/${folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY workbench/models workbench/tasks
        DESTINATION ${CMAKE_INSTALL_DATADIR}/workbench/workbench)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/workbench)
install(EXPORT workbenchTargets NAMESPACE workbench::
        DESTINATION ${config_dir})
configure_package_config_file(cmake/workbenchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/workbenchConfig.cmake INSTALL_DESTINATION ${config_dir}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/workbenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/workbenchConfig.cmake
              ${PROJECT_BINARY_DIR}/workbenchConfigVersion.cmake
        DESTINATION ${config_dir})
