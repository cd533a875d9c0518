#ifndef PLOTS_GNUPLOT_RUNNER_H_
#define PLOTS_GNUPLOT_RUNNER_H_

// Runs gnuplot (through gnuplot-iostream's pipe) on the script of a figure.
// Every figure is drawn into "<name>.<ext>.tmp" beside its destination and
// renamed only when gnuplot exits with status 0 and the file is not empty,
// so a failed figure leaves nothing behind.

#include <filesystem>
#include <optional>
#include <string>

#include "workbench/plots/figure.h"

namespace workbench::plots {

// The gnuplot executable: $WORKBENCH_GNUPLOT when set and non-empty (it
// must then name an executable file), else the first "gnuplot" on $PATH;
// nullopt when there is none.
std::optional<std::string> FindGnuplot();

// The message printed when FindGnuplot() finds nothing.
std::string GnuplotMissingMessage();

struct RenderStatus {
  bool ok = false;
  std::filesystem::path file;  // the figure written (when ok)
  std::string message;         // why not (gnuplot's first error line)
};

// Draws `figure` into `directory`/<figure.name>.<ext of format>. Never
// throws for gnuplot failures (they are the status); the directory must
// exist. `gnuplot` is the executable from FindGnuplot().
RenderStatus RenderFigure(const Figure& figure, OutputFormat format,
                          const std::filesystem::path& directory,
                          const std::string& gnuplot);

}  // namespace workbench::plots

#endif  // PLOTS_GNUPLOT_RUNNER_H_
