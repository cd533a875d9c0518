#include "workbench/plots/plot_directory.h"

#include <system_error>

#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/plots/gnuplot_runner.h"
#include "workbench/plots/result_data.h"
#include "workbench/plots/study_figures.h"

namespace workbench::plots {
namespace {

namespace fs = std::filesystem;

}  // namespace

PlotReport WriteFigures(const std::vector<Figure>& figures, OutputFormat format,
                        const fs::path& directory, const std::string& gnuplot) {
  PlotReport report;
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    ThrowInputError(
        directory.string(), 0, "",
        "expected a directory that can be created (" + error.message() + ")");
  }
  for (const Figure& figure : figures) {
    const RenderStatus status =
        RenderFigure(figure, figure.animation ? OutputFormat::kGif : format,
                     directory, gnuplot);
    if (status.ok) {
      report.written.push_back(status.file);
    } else {
      report.failures.push_back(figure.name + ": " + status.message);
    }
  }
  return report;
}

PlotReport PlotDirectory(const fs::path& directory, const PlotOptions& options,
                         const std::string& gnuplot) {
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    ThrowInputError(directory.string(), 0, "",
                    "expected a result directory (summary.json, "
                    "trajectory.csv, dense.csv) or a study directory "
                    "(study.csv)");
  }
  std::vector<Figure> figures;
  std::vector<std::string> notes;
  if (IsResultDirectory(directory)) {
    const ResultData result = LoadResult(directory);
    notes = result.notes;
    figures = ResultFigures(result, options.figures, &notes);
  } else if (fs::is_regular_file(directory / "study.csv", error)) {
    const CsvTable table = CsvTable::Read(directory / "study.csv");
    // DIR/selected (a study's chosen columns) is titled by the study DIR.
    const fs::path named = directory.filename() == "selected"
                               ? directory.parent_path()
                               : directory;
    figures = StudyTableFigures(table, named.filename().string());
    if (figures.empty()) {
      notes.push_back(
          "study.csv has no numeric columns besides scheme, "
          "degree and knots");
    }
  } else {
    ThrowInputError(directory.string(), 0, "",
                    "expected summary.json (a result of `workbench solve`) "
                    "or study.csv (a study) in this directory");
  }
  PlotReport report =
      WriteFigures(figures, options.format, directory / "figures", gnuplot);
  report.notes.insert(report.notes.begin(), notes.begin(), notes.end());
  return report;
}

}  // namespace workbench::plots
