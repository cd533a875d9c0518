// workbench plot DIR: the figures of a result or study folder, drawn with
// gnuplot into DIR/figures.

#include <boost/program_options.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/common/input_error.h"
#include "workbench/plots/gnuplot_runner.h"
#include "workbench/plots/plot_directory.h"

namespace workbench::cli {

int RunPlot(const std::string& program, const std::vector<std::string>& args) {
  namespace po = boost::program_options;
  po::options_description options("options");
  std::string format = "png";
  options.add_options()("help,h", "show this help")(
      "format", po::value(&format), "png | pdf | svg (default png)")(
      "no-animation", "skip motion.gif");
  std::string directory;
  const po::variables_map vm = ParseCommandLine(
      program, args, options, "directory", po::value(&directory), "");
  if (vm.count("help")) {
    PrintHelp("usage: " + program +
                  " RESULT_OR_STUDY_DIR [--format png|pdf|svg] "
                  "[--no-animation]\n"
                  "Draws the figures of a result folder (`workbench solve`, "
                  "`workbench analyze`) or a study folder (study.csv) into "
                  "DIR/figures: stick frames, motion.gif, contact modes, "
                  "ground reaction forces, q, v, u, collocation error, "
                  "replay drift, refinement history.\n",
              options);
    return kExitOk;
  }
  if (directory.empty()) {
    ThrowInputError(program, 0, "RESULT_OR_STUDY_DIR",
                    "expected a result or study directory");
  }
  const auto parsed = plots::ParseOutputFormat(format);
  if (!parsed || *parsed == plots::OutputFormat::kGif) {
    ThrowInputError(program, 0, "--format",
                    "expected png, pdf or svg, got '" + format + "'");
  }
  plots::PlotOptions plot_options;
  plot_options.format = *parsed;
  plot_options.figures.animation = vm.count("no-animation") == 0;
  const auto gnuplot = plots::FindGnuplot();
  if (!gnuplot) {
    std::fprintf(stderr, "error: %s\n", plots::GnuplotMissingMessage().c_str());
    return kExitRuntimeFailure;
  }
  const plots::PlotReport report =
      plots::PlotDirectory(directory, plot_options, *gnuplot);
  for (const std::string& note : report.notes) {
    std::printf("note: %s\n", note.c_str());
  }
  for (const auto& file : report.written) {
    std::printf("wrote %s\n", file.string().c_str());
  }
  for (const std::string& failure : report.failures) {
    std::fprintf(stderr, "error: figure %s\n", failure.c_str());
  }
  std::printf("%zu figures written, %zu failed\n", report.written.size(),
              report.failures.size());
  return report.failures.empty() ? kExitOk : kExitRuntimeFailure;
}

}  // namespace workbench::cli
