#ifndef PLOTS_FIGURE_H_
#define PLOTS_FIGURE_H_

// A figure as data: panels of series with titles, axis labels (each with
// its unit) and legends, turned into one gnuplot script. Building a figure
// never runs gnuplot (gnuplot_runner.h does), so figures are tested as
// values and scripts as text.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace workbench::plots {

enum class OutputFormat { kPng, kPdf, kSvg, kGif };

// "png", "pdf", "svg" (and "gif" for animations); nullopt otherwise.
std::optional<OutputFormat> ParseOutputFormat(const std::string& name);
// The file extension without the dot.
const char* FormatExtension(OutputFormat format);

enum class SeriesStyle {
  kLines,        // (x, y) joined; a NaN x breaks the line
  kPoints,       // filled circles
  kLinesPoints,  // both
  kRectangles,   // filled boxes [x, x2] x [y, y2], one per sample
};

struct Series {
  std::string title;  // legend entry; empty = not in the legend
  SeriesStyle style = SeriesStyle::kLines;
  std::vector<double> x, y;
  std::vector<double> x2, y2;  // kRectangles: the opposite corners
  std::string color;           // "#rrggbb"; empty = the panel's cycle
  double line_width = 1.5;     // points
  int dash = 1;                // gnuplot dash type, 1 = solid
  double point_size = 0.6;
};

struct Panel {
  std::string title;
  std::string x_label;  // with its unit, e.g. "t [s]"
  std::string y_label;  // with its unit, e.g. "angle [rad]"
  bool log_x = false, log_y = false;
  std::optional<std::pair<double, double>> x_range, y_range;
  std::optional<double> x_tic_step;  // e.g. 1 for pass numbers
  // Fixed y tic labels (categorical axes such as contact points).
  std::vector<std::pair<double, std::string>> y_tics;
  bool equal_aspect = false;  // 1 m on x as long as 1 m on y
  bool legend = true;
  std::vector<Series> series;
};

struct Figure {
  std::string name;        // file name without extension
  std::string title;       // over all panels
  int width = 1200;        // px (PNG, SVG, GIF); PDF at 120 px per inch
  int panel_height = 300;  // px per panel, stacked in one column
  // Width reserved right of every panel for its legend, fraction of the
  // width, at least what the longest legend entry needs; the same for all
  // panels so that their x axes line up.
  double legend_width = 0.1;
  int left_margin = 86;  // px left of every panel, for the y tics and label
  std::vector<Panel> panels;
  // An animation: each panel is one frame of the GIF (format kGif), shown
  // `frame_delay_cs` hundredths of a second.
  bool animation = false;
  int frame_delay_cs = 4;
};

// Colours: a qualitative cycle for the series of a panel, and the thesis's
// time gradient from cobalt blue (#0047ab, fraction 0) to raspberry red
// (#e30b5c, fraction 1), linear in sRGB.
std::string CycleColor(int index);
std::string TimeGradientColor(double fraction);

// The gnuplot script that draws `figure` into `output` in `format`, data
// inline as datablocks; deterministic (same figure, same text).
std::string GnuplotScript(const Figure& figure, OutputFormat format,
                          const std::string& output);

// Unit text for labels: "m/s^2" -> "m/s²" (the figures use plain text, no
// gnuplot markup, so names such as hip_r print as written).
std::string DisplayUnit(const std::string& unit);

}  // namespace workbench::plots

#endif  // PLOTS_FIGURE_H_
