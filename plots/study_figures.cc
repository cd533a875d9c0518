#include "workbench/plots/study_figures.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"

namespace workbench::plots {
namespace {

using SeriesKey = std::tuple<std::string, int, std::string>;  // scheme,
                                                              // degree,
                                                              // variant
using RowGroups = std::vector<std::pair<SeriesKey, std::vector<KnotStudyRow>>>;

// Converged rows that `keep` accepts, grouped by (scheme, degree, variant)
// in order of first appearance, each sorted by `x`; `unconverged` counts
// the rows left out for not converging.
RowGroups GroupRows(const std::vector<KnotStudyRow>& rows,
                    const std::function<bool(const KnotStudyRow&)>& keep,
                    const std::function<double(const KnotStudyRow&)>& x,
                    int* unconverged) {
  RowGroups groups;
  *unconverged = 0;
  for (const KnotStudyRow& row : rows) {
    if (!row.converged) {
      ++*unconverged;
      continue;
    }
    if (!keep(row)) continue;
    const SeriesKey key{row.scheme, row.degree, row.variant};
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
                     [&](const KnotStudyRow& a, const KnotStudyRow& b) {
                       return x(a) < x(b);
                     });
  }
  return groups;
}

bool PositiveValue(const KnotStudyRow& row) {
  return std::isfinite(row.value) && row.value > 0.0;
}

double KnotsOf(const KnotStudyRow& row) { return row.knots; }
double VariablesOf(const KnotStudyRow& row) { return row.variables; }

// "; 2 unconverged cases left out" (nothing when none were).
std::string LeftOutNote(int unconverged) {
  if (unconverged == 0) return "";
  return "; " + std::to_string(unconverged) + " unconverged case" +
         (unconverged == 1 ? "" : "s") + " left out";
}

std::string FormatOrder(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", p);
  return buffer;
}

std::string SeriesLabel(const SeriesKey& key) {
  KnotStudyRow row;
  std::tie(row.scheme, row.degree, row.variant) = key;
  return SeriesLabel(row);
}

// One lines-points series per group, x from `x`.
Series MeasuredSeries(const SeriesKey& key,
                      const std::vector<KnotStudyRow>& members,
                      const std::string& color,
                      const std::function<double(const KnotStudyRow&)>& x) {
  Series measured;
  measured.title = SeriesLabel(key);
  measured.style = SeriesStyle::kLinesPoints;
  measured.color = color;
  measured.point_size = 0.9;
  for (const KnotStudyRow& row : members) {
    measured.x.push_back(x(row));
    measured.y.push_back(row.value);
  }
  return measured;
}

Figure OnePanelFigure(const std::string& name, const std::string& title,
                      int panel_height, Panel panel) {
  Figure figure;
  figure.name = name;
  figure.title = title;
  figure.width = 1000;
  figure.panel_height = panel_height;
  figure.panels.push_back(std::move(panel));
  return figure;
}

// The grid columns besides scheme, degree and knots that can tell series
// apart: strategy, refine and every override.* column, in table order.
std::vector<std::string> VariantColumns(const CsvTable& table) {
  std::vector<std::string> names;
  for (const char* name : {"strategy", "refine"}) {
    if (table.Has(name)) names.push_back(name);
  }
  for (const std::string& name : table.NamesWithPrefix("override.")) {
    names.push_back(name);
  }
  return names;
}

// How a legend shows a grid value.
std::string VariantText(const std::string& column, const std::string& value) {
  if (column == "strategy") {
    return value == "task" ? "task strategy" : value;
  }
  if (column == "refine") return value == "none" ? "no refinement" : value;
  return column.substr(std::string("override.").size()) + "=" + value;
}

// The distinct values of a text column in order of first appearance.
std::vector<std::string> DistinctValues(const std::vector<std::string>& cells) {
  std::vector<std::string> values;
  for (const std::string& cell : cells) {
    if (std::find(values.begin(), values.end(), cell) == values.end()) {
      values.push_back(cell);
    }
  }
  return values;
}

// A file-name token for a task: its file stem ("tasks/gait.toml" -> "gait"),
// other characters than letters, digits, '_', '-' and '.' replaced by '-'.
std::string TaskToken(const std::string& task) {
  std::string stem = task;
  if (stem.ends_with(".toml")) stem.resize(stem.size() - 5);
  const size_t slash = stem.find_last_of('/');
  if (slash != std::string::npos) stem = stem.substr(slash + 1);
  for (char& ch : stem) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (!std::isalnum(c) && ch != '_' && ch != '-' && ch != '.') ch = '-';
  }
  return stem.empty() ? "task" : stem;
}

bool IsGridColumn(const std::string& name) {
  return name == "index" || name == "scheme" || name == "knots" ||
         name == "degree" || name.starts_with("override.");
}

// Columns that are sizes or counts of the solve, not errors.
bool IsErrorColumn(const ColumnName& c) {
  static const std::set<std::string> not_errors = {
      "variables", "knots_final", "iterations", "index", "degree", "knots"};
  return c.unit != "s" && !not_errors.count(c.name) && !IsGridColumn(c.name);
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

std::string SeriesLabel(const KnotStudyRow& row) {
  const std::string scheme = SchemeLabel(row.scheme, row.degree);
  return row.variant.empty() ? scheme : scheme + ", " + row.variant;
}

namespace {

// An empty panel with log-log axes.
Panel LogLogPanel(const std::string& title, const std::string& x_label,
                  const std::string& y_label) {
  Panel panel;
  panel.title = title;
  panel.x_label = x_label;
  panel.y_label = y_label;
  panel.log_x = true;
  panel.log_y = true;
  return panel;
}

}  // namespace

Figure ErrorVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                              const std::string& name, const std::string& title,
                              const std::string& value_label,
                              const ReferenceOrder& reference) {
  int unconverged = 0;
  const RowGroups groups =
      GroupRows(rows, PositiveValue, KnotsOf, &unconverged);
  Panel panel =
      LogLogPanel("dots: measured; dashed: reference slope h^p, h = T/(N-1)" +
                      LeftOutNote(unconverged),
                  "knot count N", value_label);
  int index = 0;
  double fewest = 0.0, most = 0.0;
  for (const auto& [key, members] : groups) {
    const std::string color = CycleColor(index++);
    fewest = index == 1 ? members.front().knots
                        : std::min<double>(fewest, members.front().knots);
    most = std::max<double>(most, members.back().knots);
    panel.series.push_back(MeasuredSeries(key, members, color, KnotsOf));
    const std::optional<double> p =
        reference ? reference(std::get<0>(key), std::get<1>(key))
                  : std::nullopt;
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
  return OnePanelFigure(name, title, 600, std::move(panel));
}

Figure SolveTimeVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                                  const std::string& name,
                                  const std::string& title) {
  int unconverged = 0;
  const RowGroups groups = GroupRows(
      rows, [](const KnotStudyRow& row) { return std::isfinite(row.value); },
      KnotsOf, &unconverged);
  Panel panel;
  panel.title = "wall time of the solve against the knot count" +
                LeftOutNote(unconverged);
  panel.x_label = "knot count N";
  panel.y_label = "solve time [s]";
  int index = 0;
  for (const auto& [key, members] : groups) {
    panel.series.push_back(
        MeasuredSeries(key, members, CycleColor(index++), KnotsOf));
  }
  return OnePanelFigure(name, title, 500, std::move(panel));
}

Figure ErrorVersusVariablesFigure(const std::vector<KnotStudyRow>& rows,
                                  const std::string& name,
                                  const std::string& title,
                                  const std::string& value_label) {
  int unconverged = 0;
  const RowGroups groups = GroupRows(
      rows,
      [](const KnotStudyRow& row) {
        return PositiveValue(row) && row.variables > 0;
      },
      VariablesOf, &unconverged);
  Panel panel = LogLogPanel(
      "error against the NLP size of the last solve" + LeftOutNote(unconverged),
      "NLP variables [1]", value_label);
  int index = 0;
  double fewest = 0.0, most = 0.0;
  for (const auto& [key, members] : groups) {
    fewest = index == 0 ? members.front().variables
                        : std::min<double>(fewest, members.front().variables);
    most = std::max<double>(most, members.back().variables);
    panel.series.push_back(
        MeasuredSeries(key, members, CycleColor(index++), VariablesOf));
  }
  if (index > 0) panel.x_range = std::pair(0.8 * fewest, 1.25 * most);
  return OnePanelFigure(name, title, 600, std::move(panel));
}

std::vector<KnotStudyRow> KnotStudyRows(const CsvTable& table,
                                        const std::string& value_column) {
  const std::vector<std::string> schemes = table.Text("scheme");
  const std::vector<double>& knots = table.FiniteNumbers("knots");
  const std::vector<double>& values = table.Numbers(value_column);
  const std::vector<double>* degrees =
      table.Has("degree") ? &table.FiniteNumbers("degree") : nullptr;
  const std::vector<double>* variables =
      table.Has("variables") ? &table.Numbers("variables") : nullptr;
  const std::vector<std::string> tasks =
      table.Has("task") ? table.Text("task") : std::vector<std::string>{};
  const std::vector<std::string> converged = table.Has("converged")
                                                 ? table.Text("converged")
                                                 : std::vector<std::string>{};
  // Only the grid columns that take more than one value name a series.
  std::vector<std::pair<std::string, std::vector<std::string>>> varying;
  for (const std::string& name : VariantColumns(table)) {
    std::vector<std::string> cells = table.Text(name);
    if (DistinctValues(cells).size() > 1) {
      varying.emplace_back(name, std::move(cells));
    }
  }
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
    for (const auto& [name, cells] : varying) {
      if (!row.variant.empty()) row.variant += ", ";
      row.variant += VariantText(name, cells[i]);
    }
    if (!tasks.empty()) row.task = tasks[i];
    if (variables != nullptr && std::isfinite((*variables)[i])) {
      const double n = (*variables)[i];
      if (n < 0 || n != std::floor(n) || n > 1e9) {
        ThrowInputError(table.source(), 0, "variables",
                        "expected integer NLP variable counts >= 0");
      }
      row.variables = static_cast<int>(n);
    }
    if (!converged.empty()) {
      if (converged[i] != "true" && converged[i] != "false") {
        ThrowInputError(table.source(), 0, "converged",
                        "expected true or false, got '" + converged[i] + "'");
      }
      row.converged = converged[i] == "true";
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

// The literature column drawn beside a measured one: "thesis_Y [U]" for the
// measured column whose name ends in Y and whose unit is U (solve_time and
// thesis_time [s], objective and thesis_objective), as Table E.1 compares
// them; nullptr when there is none. Units must match: thesis_max_eta
// [m or rad] mixes rows and is drawn only on its own.
const ColumnName* ReferenceFor(const CsvTable& table,
                               const ColumnName& measured) {
  const std::string prefix = "thesis_";
  if (measured.name.rfind(prefix, 0) == 0) return nullptr;
  for (const ColumnName& c : table.columns()) {
    if (c.name.rfind(prefix, 0) != 0 || c.unit != measured.unit) continue;
    const std::string tail = c.name.substr(prefix.size());
    if (measured.name.size() >= tail.size() &&
        measured.name.compare(measured.name.size() - tail.size(), tail.size(),
                              tail) == 0) {
      return &c;
    }
  }
  return nullptr;
}

// Adds `reference` against the knot count (one point per distinct N) to
// the first panel of `figure`.
void AddReferenceSeries(const CsvTable& table, const ColumnName& reference,
                        bool log_y, Figure* figure) {
  Series series;
  series.title = reference.name + " (literature)";
  series.style = SeriesStyle::kLinesPoints;
  series.color = "#000000";
  series.dash = 2;
  series.point_size = 0.9;
  const std::vector<std::string> knots = table.Text("knots");
  const std::vector<std::string> values = table.Text(reference.name);
  std::map<double, double> by_knots;
  for (size_t r = 0; r < knots.size(); ++r) {
    const double n = std::strtod(knots[r].c_str(), nullptr);
    const double v = std::strtod(values[r].c_str(), nullptr);
    if (std::isfinite(n) && std::isfinite(v) && (!log_y || v > 0.0)) {
      by_knots[n] = v;
    }
  }
  if (by_knots.empty() || figure->panels.empty()) return;
  for (const auto& [n, v] : by_knots) {
    series.x.push_back(n);
    series.y.push_back(v);
  }
  figure->panels.front().series.push_back(std::move(series));
}

}  // namespace

std::vector<Figure> StudyTableFigures(const CsvTable& table,
                                      const std::string& study_name) {
  std::vector<Figure> figures;
  if (!table.Has("scheme") || !table.Has("knots")) {
    ThrowInputError(table.source(), 0, table.Has("scheme") ? "knots" : "scheme",
                    "expected the columns scheme and knots in the header");
  }
  if (table.rows() == 0) return figures;
  // One figure per task when the table holds several; its name suffix is
  // the task's token, made unique by a counter if two tasks share a stem.
  struct TaskGroup {
    std::string task, suffix;
  };
  std::vector<TaskGroup> task_groups = {{"", ""}};
  if (table.Has("task")) {
    const std::vector<std::string> tasks = DistinctValues(table.Text("task"));
    if (tasks.size() > 1) {
      task_groups.clear();
      std::set<std::string> suffixes;
      for (const std::string& task : tasks) {
        std::string suffix = "_" + TaskToken(task);
        for (int n = 2; suffixes.count(suffix); ++n) {
          suffix = "_" + TaskToken(task) + "-" + std::to_string(n);
        }
        suffixes.insert(suffix);
        task_groups.push_back({task, suffix});
      }
    }
  }
  bool refinement = false;
  if (table.Has("refine")) {
    for (const std::string& r : table.Text("refine")) refinement |= r != "none";
  }
  const bool per_task = task_groups.size() > 1;
  for (const ColumnName& c : table.columns()) {
    if (IsGridColumn(c.name) || !table.IsNumeric(c.name)) continue;
    const std::vector<KnotStudyRow> rows = KnotStudyRows(table, c.name);
    const std::string label = c.unit.empty()
                                  ? c.name + " [1]"
                                  : c.name + " [" + DisplayUnit(c.unit) + "]";
    for (int pass = 0; pass < 2; ++pass) {
      const bool versus_variables = pass == 1;
      if (versus_variables && !(refinement && IsErrorColumn(c))) continue;
      for (const TaskGroup& group : task_groups) {
        std::vector<KnotStudyRow> members;
        for (const KnotStudyRow& row : rows) {
          if (!per_task || row.task == group.task) members.push_back(row);
        }
        const std::string title =
            study_name + ": " + c.name +
            (per_task ? ", task " + group.task : std::string());
        if (versus_variables) {
          figures.push_back(ErrorVersusVariablesFigure(
              members, c.name + "_vs_variables" + group.suffix, title, label));
          continue;
        }
        if (c.unit == "s") {
          figures.push_back(SolveTimeVersusKnotsFigure(
              members, c.name + "_vs_knots" + group.suffix, title));
        } else {
          figures.push_back(ErrorVersusKnotsFigure(
              members, c.name + "_vs_knots" + group.suffix, title, label));
        }
        if (const ColumnName* reference = ReferenceFor(table, c)) {
          AddReferenceSeries(table, *reference, c.unit != "s", &figures.back());
        }
      }
    }
  }
  return figures;
}

}  // namespace workbench::plots
