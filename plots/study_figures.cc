#include "plots/study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <utility>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"

namespace workbench::plots {
namespace {

using SeriesKey = std::pair<std::string, int>;  // scheme, degree

// Rows grouped by (scheme, degree) in order of first appearance, each
// sorted by knot count.
std::vector<std::pair<SeriesKey, std::vector<KnotStudyRow>>> GroupRows(
    const std::vector<KnotStudyRow>& rows, bool positive_only) {
  std::vector<std::pair<SeriesKey, std::vector<KnotStudyRow>>> groups;
  for (const KnotStudyRow& row : rows) {
    if (!std::isfinite(row.value) || (positive_only && row.value <= 0.0)) {
      continue;
    }
    const SeriesKey key{row.scheme, row.degree};
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.first == key; });
    if (it == groups.end()) {
      groups.push_back({key, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(row);
  }
  for (auto& group : groups) {
    std::stable_sort(group.second.begin(), group.second.end(),
                     [](const KnotStudyRow& a, const KnotStudyRow& b) {
                       return a.knots < b.knots;
                     });
  }
  return groups;
}

std::string FormatOrder(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", p);
  return buffer;
}

bool LooksNumeric(const std::string& cell) {
  if (cell.empty()) return false;
  char* end = nullptr;
  std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

}  // namespace

std::optional<double> SchemeOrder(const std::string& scheme, int degree) {
  const auto found = FindScheme(scheme);
  if (found == nullptr) return std::nullopt;
  return found->order(std::max(degree, 1));
}

std::string SchemeLabel(const std::string& scheme, int degree) {
  return degree > 0 ? scheme + " (degree " + std::to_string(degree) + ")"
                    : scheme;
}

Figure ErrorVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                              const std::string& name, const std::string& title,
                              const std::string& value_label,
                              const ReferenceOrder& reference) {
  Panel panel;
  panel.title = "dots: measured; dashed: reference slope h^p, h = T/(N-1)";
  panel.x_label = "knot count N";
  panel.y_label = value_label;
  panel.log_x = true;
  panel.log_y = true;
  int index = 0;
  double fewest = 0.0, most = 0.0;
  for (const auto& [key, members] : GroupRows(rows, true)) {
    const std::string color = CycleColor(index++);
    fewest = index == 1 ? members.front().knots
                        : std::min<double>(fewest, members.front().knots);
    most = std::max<double>(most, members.back().knots);
    Series measured;
    measured.title = SchemeLabel(key.first, key.second);
    measured.style = SeriesStyle::kLinesPoints;
    measured.color = color;
    measured.point_size = 0.9;
    for (const KnotStudyRow& row : members) {
      measured.x.push_back(row.knots);
      measured.y.push_back(row.value);
    }
    panel.series.push_back(measured);
    const std::optional<double> p =
        reference ? reference(key.first, key.second) : std::nullopt;
    const KnotStudyRow& coarsest = members.front();
    if (!p || members.size() < 2 || coarsest.knots < 2) continue;
    Series slope;
    slope.title =
        "slope -" + FormatOrder(*p) + " (order " + FormatOrder(*p) + ")";
    slope.color = color;
    slope.dash = 2;
    slope.line_width = 1.0;
    for (const KnotStudyRow& row : members) {
      const double n = row.knots;
      slope.x.push_back(n);
      slope.y.push_back(coarsest.value *
                        std::pow((coarsest.knots - 1.0) / (n - 1.0), *p));
    }
    panel.series.push_back(std::move(slope));
  }
  if (index > 0) panel.x_range = std::pair(0.8 * fewest, 1.25 * most);
  Figure figure;
  figure.name = name;
  figure.title = title;
  figure.width = 1000;
  figure.panel_height = 600;
  figure.panels.push_back(std::move(panel));
  return figure;
}

Figure SolveTimeVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                                  const std::string& name,
                                  const std::string& title) {
  Panel panel;
  panel.title = "wall time of the solve against the knot count";
  panel.x_label = "knot count N";
  panel.y_label = "solve time [s]";
  int index = 0;
  for (const auto& [key, members] : GroupRows(rows, false)) {
    Series s;
    s.title = SchemeLabel(key.first, key.second);
    s.style = SeriesStyle::kLinesPoints;
    s.color = CycleColor(index++);
    s.point_size = 0.9;
    for (const KnotStudyRow& row : members) {
      s.x.push_back(row.knots);
      s.y.push_back(row.value);
    }
    panel.series.push_back(std::move(s));
  }
  Figure figure;
  figure.name = name;
  figure.title = title;
  figure.width = 1000;
  figure.panel_height = 500;
  figure.panels.push_back(std::move(panel));
  return figure;
}

std::vector<KnotStudyRow> KnotStudyRows(const CsvTable& table,
                                        const std::string& value_column) {
  const std::vector<std::string> schemes = table.Text("scheme");
  const std::vector<double>& knots = table.FiniteNumbers("knots");
  const std::vector<double>& values = table.Numbers(value_column);
  const std::vector<double>* degrees =
      table.Has("degree") ? &table.FiniteNumbers("degree") : nullptr;
  std::vector<KnotStudyRow> rows;
  for (int i = 0; i < table.rows(); ++i) {
    if (knots[i] < 2 || knots[i] != std::floor(knots[i])) {
      ThrowInputError(table.source(), 0, "knots",
                      "expected integer knot counts >= 2");
    }
    KnotStudyRow row;
    row.scheme = schemes[i];
    row.degree = degrees ? static_cast<int>((*degrees)[i]) : 0;
    row.knots = static_cast<int>(knots[i]);
    row.value = values[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<Figure> StudyTableFigures(const CsvTable& table,
                                      const std::string& study_name) {
  std::vector<Figure> figures;
  if (!table.Has("scheme") || !table.Has("knots")) {
    ThrowInputError(table.source(), 0, table.Has("scheme") ? "knots" : "scheme",
                    "expected the columns scheme and knots in the header");
  }
  for (const ColumnName& c : table.columns()) {
    if (c.name == "scheme" || c.name == "knots" || c.name == "degree") {
      continue;
    }
    const std::vector<std::string> cells = table.Text(c.name);
    if (cells.empty() || !LooksNumeric(cells.front())) continue;
    const std::vector<KnotStudyRow> rows = KnotStudyRows(table, c.name);
    const std::string label = c.unit.empty()
                                  ? c.name + " [1]"
                                  : c.name + " [" + DisplayUnit(c.unit) + "]";
    if (c.unit == "s") {
      figures.push_back(SolveTimeVersusKnotsFigure(rows, c.name + "_vs_knots",
                                                   study_name + ": " + c.name));
    } else {
      figures.push_back(ErrorVersusKnotsFigure(
          rows, c.name + "_vs_knots", study_name + ": " + c.name, label));
    }
  }
  return figures;
}

}  // namespace workbench::plots
