# gnuplot figures built from result files (they read results, never solve).
# gnuplot-iostream is header-only (Debian: libgnuplot-iostream-dev) and
# pipes through Boost.Iostreams; gnuplot itself is found at run time.
find_path(GNUPLOT_IOSTREAM_INCLUDE_DIR gnuplot-iostream.h REQUIRED)
add_library(workbench_plots
  figure.cc
  gnuplot_runner.cc
  plot_directory.cc
  result_data.cc
  result_figures.cc
  stick_figure.cc
  study_figures.cc
)
add_library(workbench::plots ALIAS workbench_plots)
target_include_directories(workbench_plots SYSTEM PRIVATE
  ${GNUPLOT_IOSTREAM_INCLUDE_DIR})
target_link_libraries(workbench_plots
  PUBLIC workbench_task
  PRIVATE Boost::iostreams Boost::filesystem nlohmann_json::nlohmann_json
          workbench_warnings)
