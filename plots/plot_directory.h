#ifndef PLOTS_PLOT_DIRECTORY_H_
#define PLOTS_PLOT_DIRECTORY_H_

// `workbench plot DIR`: the figures of a result folder (result_figures.h)
// or of a study folder (DIR/study.csv, study_figures.h), written to
// DIR/figures/<name>.<png|pdf|svg> (animations always as .gif).

#include <filesystem>
#include <string>
#include <vector>

#include "workbench/plots/figure.h"
#include "workbench/plots/result_figures.h"

namespace workbench::plots {

struct PlotOptions {
  OutputFormat format = OutputFormat::kPng;
  ResultFigureOptions figures;
};

struct PlotReport {
  std::vector<std::filesystem::path> written;  // in drawing order
  std::vector<std::string> notes;              // figures left out and why
  std::vector<std::string> failures;  // "<figure>: <gnuplot's message>"
};

// Draws `figures` into `directory` (created if needed); animations as GIF,
// the others in `format`. A figure that fails is reported, the others are
// still drawn.
PlotReport WriteFigures(const std::vector<Figure>& figures, OutputFormat format,
                        const std::filesystem::path& directory,
                        const std::string& gnuplot);

// Reads the folder and builds every figure before writing anything: bad
// input throws InputError (naming the file and key or column) and leaves
// the folder as it was. `gnuplot` is the executable from FindGnuplot().
PlotReport PlotDirectory(const std::filesystem::path& directory,
                         const PlotOptions& options,
                         const std::string& gnuplot);

}  // namespace workbench::plots

#endif  // PLOTS_PLOT_DIRECTORY_H_
