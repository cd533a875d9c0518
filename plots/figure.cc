#include "workbench/plots/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "workbench/common/name_table.h"
#include "workbench/common/number_format.h"

namespace workbench::plots {
namespace {

constexpr const char* kFont = "DejaVu Sans";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kFontSize = 10;
// pngcairo draws a 10 pt font about 1.25 times as large (relative to the
// canvas) as the svg terminal, and 1.7 times as large as pdfcairo at 72 px
// per inch: these keep the three formats alike.
constexpr int kSvgFontSize = 12;
constexpr double kPdfPxPerInch = 120.0;
// Vertical space (px) of the figure title, and inside each panel of its
// title (top) and of its x tics and label (bottom); left margin for the y
// tics and label.
constexpr int kFigureTitlePx = 34;
constexpr int kPanelTopPx = 30;
constexpr int kPanelBottomPx = 62;
// Legend text: about this many pixels per character at kFontSize, plus
// the line sample and the box.
constexpr double kLegendPxPerChar = 7.6;
constexpr double kLegendSamplePx = 64.0;

std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') quoted += '\'';
    if (c == '\n') {
      quoted += ' ';
      continue;
    }
    quoted += c;
  }
  return quoted + "'";
}

std::string Number(double value) {
  if (!std::isfinite(value)) return "NaN";
  return FormatSignificant(value, 9);
}

// Characters of UTF-8 text (continuation bytes not counted).
size_t DisplayWidth(const std::string& text) {
  size_t width = 0;
  for (unsigned char c : text) width += (c & 0xc0) != 0x80;
  return width;
}

bool Plottable(double v, bool log_axis) {
  return std::isfinite(v) && (!log_axis || v > 0.0);
}

// True when the series has at least one point the axes can show.
bool HasPlottablePoint(const Series& s, const Panel& p) {
  for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!Plottable(s.x[i], p.log_x) || !Plottable(s.y[i], p.log_y)) continue;
    if (s.style == SeriesStyle::kRectangles &&
        (i >= s.x2.size() || i >= s.y2.size())) {
      continue;
    }
    return true;
  }
  return false;
}

void WriteDatablock(const std::string& name, const Series& s,
                    const Panel& panel, std::ostringstream* out) {
  *out << name << " << EOD\n";
  for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (s.style == SeriesStyle::kRectangles) {
      if (i >= s.x2.size() || i >= s.y2.size()) break;
      *out << Number(s.x[i]) << ' ' << Number(s.x2[i]) << ' ' << Number(s.y[i])
           << ' ' << Number(s.y2[i]) << '\n';
      continue;
    }
    if (std::isnan(s.x[i])) {  // a break in the line
      *out << '\n';
      continue;
    }
    const double x = Plottable(s.x[i], panel.log_x) ? s.x[i] : kNaN;
    const double y = Plottable(s.y[i], panel.log_y) ? s.y[i] : kNaN;
    *out << Number(x) << ' ' << Number(y) << '\n';
  }
  *out << "EOD\n";
}

std::string SeriesPlotClause(const std::string& block, const Series& s,
                             int index) {
  const std::string color = s.color.empty() ? CycleColor(index) : s.color;
  const int dash = s.color.empty() && index >= 10 ? 2 : s.dash;
  std::ostringstream clause;
  clause << block;
  switch (s.style) {
    case SeriesStyle::kLines:
      clause << " using 1:2 with lines lw " << Number(s.line_width) << " dt "
             << dash;
      break;
    case SeriesStyle::kPoints:
      clause << " using 1:2 with points pt 7 ps " << Number(s.point_size);
      break;
    case SeriesStyle::kLinesPoints:
      clause << " using 1:2 with linespoints lw " << Number(s.line_width)
             << " dt " << dash << " pt 7 ps " << Number(s.point_size);
      break;
    case SeriesStyle::kRectangles:
      clause << " using (($1+$2)/2):(($3+$4)/2):(($2-$1)/2):(($4-$3)/2)"
                " with boxxyerror fs solid 1.0 noborder";
      break;
  }
  clause << " lc rgb " << Quote(color);
  clause << (s.title.empty() ? " notitle" : " title " + Quote(s.title));
  return clause.str();
}

std::string Terminal(const Figure& figure, OutputFormat format, int height) {
  std::ostringstream t;
  const std::string font =
      Quote(std::string(kFont) + "," + std::to_string(kFontSize));
  switch (format) {
    case OutputFormat::kPng:
      t << "set terminal pngcairo size " << figure.width << "," << height
        << " noenhanced font " << font << " background rgb 'white'";
      break;
    case OutputFormat::kPdf:
      t << "set terminal pdfcairo size " << Number(figure.width / kPdfPxPerInch)
        << "in," << Number(height / kPdfPxPerInch) << "in noenhanced font "
        << font << " background rgb 'white'";
      break;
    case OutputFormat::kSvg:
      t << "set terminal svg size " << figure.width << "," << height
        << " noenhanced font "
        << Quote(std::string(kFont) + "," + std::to_string(kSvgFontSize))
        << " background rgb 'white'";
      break;
    case OutputFormat::kGif:
      t << "set terminal gif " << (figure.animation ? "animate delay " : "")
        << (figure.animation ? std::to_string(figure.frame_delay_cs) + " " : "")
        << (figure.animation ? "loop 0 " : "") << "size " << figure.width << ","
        << height << " noenhanced font " << font << " background rgb 'white'";
      break;
  }
  return t.str();
}

// Widens one of the two ranges so that one unit on x spans as many pixels
// as one unit on y in a plot area of `width_px` x `height_px`.
void EqualizeAspect(double width_px, double height_px,
                    std::pair<double, double>* x,
                    std::pair<double, double>* y) {
  const double dx = x->second - x->first, dy = y->second - y->first;
  if (!(dx > 0.0) || !(dy > 0.0) || !(width_px > 0.0) || !(height_px > 0.0)) {
    return;
  }
  const double scale = std::max(dx / width_px, dy / height_px);  // m per px
  const double grow_x = scale * width_px - dx, grow_y = scale * height_px - dy;
  x->first -= grow_x / 2;
  x->second += grow_x / 2;
  y->first -= grow_y / 2;
  y->second += grow_y / 2;
}

struct PanelBox {  // screen fractions of the plot area
  double left, right, bottom, top;
};

void WritePanel(const Panel& panel, int panel_index, const PanelBox& box,
                double width_px, double height_px, std::ostringstream* out) {
  std::ostringstream& s = *out;
  s << "set lmargin at screen " << Number(box.left) << "\n"
    << "set rmargin at screen " << Number(box.right) << "\n"
    << "set tmargin at screen " << Number(box.top) << "\n"
    << "set bmargin at screen " << Number(box.bottom) << "\n";
  s << "set title " << Quote(panel.title) << "\n"
    << "set xlabel " << Quote(panel.x_label) << "\n"
    << "set ylabel " << Quote(panel.y_label) << "\n";
  s << (panel.log_x ? "set logscale x\n" : "unset logscale x\n")
    << (panel.log_y ? "set logscale y\n" : "unset logscale y\n");
  s << "set format x '%g'\n"
    << (panel.log_y ? "set format y '%.0e'\n" : "set format y '%g'\n");
  std::optional<std::pair<double, double>> x_range = panel.x_range;
  std::optional<std::pair<double, double>> y_range = panel.y_range;
  if (panel.equal_aspect && x_range && y_range) {
    EqualizeAspect((box.right - box.left) * width_px,
                   (box.top - box.bottom) * height_px, &*x_range, &*y_range);
  }
  bool any_plottable = false;
  for (const Series& series : panel.series) {
    any_plottable = any_plottable || HasPlottablePoint(series, panel);
  }
  if (!any_plottable) {
    // gnuplot cannot autoscale an axis without data.
    if (!x_range) {
      x_range = panel.log_x ? std::pair(1.0, 10.0) : std::pair(0.0, 1.0);
    }
    if (!y_range) {
      y_range = panel.log_y ? std::pair(1.0, 10.0) : std::pair(0.0, 1.0);
    }
  }
  if (x_range) {
    s << "set xrange [" << Number(x_range->first) << ":"
      << Number(x_range->second) << "]\n";
  } else {
    s << "set autoscale x\n";
  }
  if (y_range) {
    s << "set yrange [" << Number(y_range->first) << ":"
      << Number(y_range->second) << "]\n";
  } else {
    s << "set autoscale y\n";
  }
  if (panel.x_tic_step) {
    s << "set xtics " << Number(*panel.x_tic_step) << "\n";
  } else {
    s << "set xtics autofreq\n";
    if (panel.log_x && x_range && x_range->first > 0.0) {
      // gnuplot labels only powers of ten on log axes: an axis spanning
      // less than a few decades also gets 2 and 5 times those.
      const double lo = x_range->first, hi = x_range->second;
      std::string extra;
      if (hi / lo < 1e3) {
        for (int e = static_cast<int>(std::floor(std::log10(lo)));
             e <= static_cast<int>(std::ceil(std::log10(hi))); ++e) {
          for (double m : {1.0, 2.0, 5.0}) {
            const double v = m * std::pow(10.0, e);
            if (v < lo || v > hi) continue;
            extra += (extra.empty() ? "" : ", ") + Number(v);
          }
        }
      }
      if (!extra.empty()) s << "set xtics add (" << extra << ")\n";
    }
  }
  if (panel.y_tics.empty()) {
    s << "set ytics autofreq\n";
  } else {
    s << "set ytics (";
    for (size_t i = 0; i < panel.y_tics.size(); ++i) {
      s << (i ? ", " : "") << Quote(panel.y_tics[i].second) << " "
        << Number(panel.y_tics[i].first);
    }
    s << ")\n";
  }
  if (panel.legend) {
    s << "set key at screen " << Number(box.right + 0.008) << ", screen "
      << Number(box.top) << " left top vertical Left reverse samplen 2 "
      << "spacing 1.1 box lc rgb '#cccccc'\n";
  } else {
    s << "unset key\n";
  }
  s << "unset label 1\n";
  std::vector<std::string> clauses;
  for (size_t i = 0; i < panel.series.size(); ++i) {
    const Series& series = panel.series[i];
    if (!HasPlottablePoint(series, panel)) continue;
    clauses.push_back(SeriesPlotClause(
        "$d" + std::to_string(panel_index) + "_" + std::to_string(i), series,
        static_cast<int>(i)));
  }
  if (clauses.empty()) {
    s << "set label 1 'no finite data to show' at graph 0.5, graph 0.5 "
         "center\n";
    clauses.push_back("NaN notitle");
  }
  s << "plot ";
  for (size_t i = 0; i < clauses.size(); ++i) {
    s << (i ? ", \\\n     " : "") << clauses[i];
  }
  s << "\n";
}

}  // namespace

namespace {

// The formats by their file extensions.
const NameTable<OutputFormat>& FormatNames() {
  static const NameTable<OutputFormat> names({{OutputFormat::kPng, "png"},
                                              {OutputFormat::kPdf, "pdf"},
                                              {OutputFormat::kSvg, "svg"},
                                              {OutputFormat::kGif, "gif"}});
  return names;
}

}  // namespace

std::optional<OutputFormat> ParseOutputFormat(const std::string& name) {
  return FormatNames().Find(name);
}

const char* FormatExtension(OutputFormat format) {
  return FormatNames().Name(format, "png");
}

std::string CycleColor(int index) {
  static const char* const kCycle[] = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kCycle[((index % 10) + 10) % 10];
}

std::string TimeGradientColor(double fraction) {
  const double f =
      std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  const int from[3] = {0x00, 0x47, 0xab}, to[3] = {0xe3, 0x0b, 0x5c};
  char buffer[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(from[c] + f * (to[c] - from[c])));
  }
  std::snprintf(buffer, sizeof(buffer), "#%02x%02x%02x", rgb[0], rgb[1],
                rgb[2]);
  return buffer;
}

std::string DisplayUnit(const std::string& unit) {
  std::string shown;
  for (size_t i = 0; i < unit.size(); ++i) {
    if (unit[i] == '^' && i + 1 < unit.size()) {
      if (unit[i + 1] == '2') {
        shown += "\u00b2";
        ++i;
        continue;
      }
      if (unit[i + 1] == '3') {
        shown += "\u00b3";
        ++i;
        continue;
      }
    }
    shown += unit[i];
  }
  return shown;
}

std::string GnuplotScript(const Figure& figure, OutputFormat format,
                          const std::string& output) {
  const bool frames = figure.animation && format == OutputFormat::kGif;
  const int panels = std::max<int>(1, static_cast<int>(figure.panels.size()));
  const int height = frames ? figure.panel_height + kFigureTitlePx
                            : kFigureTitlePx + panels * figure.panel_height;
  const double width_px = figure.width, height_px = height;
  std::ostringstream s;
  s << "# " << figure.name << ": " << figure.title << "\n";
  s << Terminal(figure, format, height) << "\n";
  s << "set output " << Quote(output) << "\n";
  s << "set encoding utf8\n"
       "set grid lc rgb '#dddddd' lw 0.5\n"
       "set border lw 1\n"
       "set tics nomirror out\n"
       "set title offset 0,-0.3\n";
  for (size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    for (size_t i = 0; i < panel.series.size(); ++i) {
      WriteDatablock("$d" + std::to_string(p) + "_" + std::to_string(i),
                     panel.series[i], panel, &s);
    }
  }
  // The legend column: wide enough for the longest legend entry.
  size_t longest = 0;
  for (const Panel& panel : figure.panels) {
    if (!panel.legend) continue;
    for (const Series& series : panel.series) {
      longest = std::max(longest, DisplayWidth(series.title));
    }
  }
  const double legend_px =
      longest == 0 ? 0.0 : kLegendSamplePx + kLegendPxPerChar * longest;
  const double left = figure.left_margin / width_px;
  const double right =
      1.0 - std::clamp(std::max(figure.legend_width, legend_px / width_px),
                       0.02, 0.5);
  if (frames) {
    const PanelBox box{left, right, kPanelBottomPx / height_px,
                       1.0 - (kFigureTitlePx + kPanelTopPx) / height_px};
    s << "set label 2 " << Quote(figure.title)
      << " at screen 0.5, screen 0.985 center font "
      << Quote(std::string(kFont) + "," + std::to_string(kFontSize + 2))
      << "\n";
    for (size_t p = 0; p < figure.panels.size(); ++p) {
      WritePanel(figure.panels[p], static_cast<int>(p), box, width_px,
                 height_px, &s);
    }
  } else {
    s << "set multiplot title " << Quote(figure.title) << " font "
      << Quote(std::string(kFont) + "," + std::to_string(kFontSize + 2))
      << "\n";
    for (size_t p = 0; p < figure.panels.size(); ++p) {
      const double top_px = kFigureTitlePx + p * figure.panel_height;
      const PanelBox box{
          left, right,
          1.0 - (top_px + figure.panel_height - kPanelBottomPx) / height_px,
          1.0 - (top_px + kPanelTopPx) / height_px};
      WritePanel(figure.panels[p], static_cast<int>(p), box, width_px,
                 height_px, &s);
    }
    s << "unset multiplot\n";
  }
  s << "unset output\n";
  return s.str();
}

}  // namespace workbench::plots
