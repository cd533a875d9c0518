#include "workbench/plots/result_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "workbench/plots/stick_figure.h"

namespace workbench::plots {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kBlack = "#000000";
constexpr const char* kGoalGreen = "#2ca02c";
constexpr const char* kFloorGray = "#555555";

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string Caption(const ResultData& r) {
  std::string caption = r.task_name.empty() ? r.model_name : r.task_name;
  std::string details = r.model_name;
  if (!r.scheme.empty()) details += ", " + r.scheme;
  if (!r.status.empty()) details += ", " + r.status;
  return caption + " (" + details + ")";
}

std::string Suffix(const std::string& name, const std::string& prefix) {
  return name.substr(std::min(prefix.size(), name.size()));
}

// Columns grouped by (family, kind, unit) in order of first appearance:
// the family is the name up to its first '.' (or the whole name), the kind
// the next part when two more follow ("eta.q.x": family eta, kind q), so
// that position and velocity rows get panels of their own.
struct ColumnGroup {
  std::string family, kind, unit;
  std::vector<std::string> names;
};

std::vector<ColumnGroup> GroupByFamilyAndUnit(
    const CsvTable& table, const std::vector<std::string>& names) {
  std::vector<ColumnGroup> groups;
  for (const std::string& name : names) {
    const size_t dot = name.find('.');
    const std::string family =
        dot == std::string::npos ? name : name.substr(0, dot);
    const size_t second =
        dot == std::string::npos ? dot : name.find('.', dot + 1);
    const std::string kind = second == std::string::npos
                                 ? ""
                                 : name.substr(dot + 1, second - dot - 1);
    const std::string& unit = table.Unit(name);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return g.family == family && g.kind == kind && g.unit == unit;
    });
    if (it == groups.end()) {
      groups.push_back({family, kind, unit, {}});
      it = groups.end() - 1;
    }
    it->names.push_back(name);
  }
  return groups;
}

// The series label of a column in its group: the name after the family.
std::string MemberLabel(const ColumnGroup& group, const std::string& name) {
  if (name.size() > group.family.size() + 1 &&
      name.compare(0, group.family.size() + 1, group.family + ".") == 0) {
    return name.substr(group.family.size() + 1);
  }
  return name;
}

// True when the positive finite values span more than `ratio` (a log axis
// shows them better).
bool SpansDecades(const std::vector<const std::vector<double>*>& columns,
                  double ratio) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  int positive = 0;
  for (const std::vector<double>* column : columns) {
    for (double v : *column) {
      if (std::isfinite(v) && v > 0.0) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        ++positive;
      }
    }
  }
  return positive >= 2 && hi > ratio * lo;
}

std::string ColumnLabel(const std::string& name, const std::string& unit) {
  if (!unit.empty()) return name + " [" + DisplayUnit(unit) + "]";
  if (name.size() > 2 && name.compare(name.size() - 2, 2, "_s") == 0) {
    return name.substr(0, name.size() - 2) + " [s]";
  }
  return name;
}

Series Line(const std::string& title, std::vector<double> x,
            std::vector<double> y, const std::string& color) {
  Series s;
  s.title = title;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  return s;
}

Series Dots(std::vector<double> x, std::vector<double> y,
            const std::string& color) {
  Series s = Line("", std::move(x), std::move(y), color);
  s.style = SeriesStyle::kPoints;
  s.point_size = 0.45;
  return s;
}

// Lines of dense.csv and dots of trajectory.csv for the columns `names`
// (colours from the cycle, the dots in their line's colour).
void AddDenseAndPoints(const ResultData& r,
                       const std::vector<std::string>& names,
                       const std::vector<std::string>& labels, Panel* panel) {
  const std::vector<double>& dense_t = r.dense.Numbers("t");
  const std::vector<double>& point_t = r.trajectory.Numbers("t");
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string color = CycleColor(static_cast<int>(i));
    Series line = Line(labels[i], dense_t, r.dense.Numbers(names[i]), color);
    if (i >= 10) line.dash = 2;
    panel->series.push_back(std::move(line));
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (!r.trajectory.Has(names[i])) continue;
    panel->series.push_back(Dots(point_t, r.trajectory.Numbers(names[i]),
                                 CycleColor(static_cast<int>(i))));
  }
}

// ---- stick figures -------------------------------------------------------

struct StickScene {
  std::vector<double> times;
  std::vector<std::vector<StickSegment>> frames;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  std::optional<double> goal_x;
  bool goal_fixed = false;
};

StickScene MakeStickScene(const ResultData& r,
                          const std::vector<double>& times) {
  StickScene scene;
  scene.times = times;
  const MultibodyModel& model = *r.multibody;
  const std::vector<std::string> columns = PositionColumns(model);
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
  bool first = true;
  for (double t : times) {
    const Eigen::VectorXd q = InterpolateColumns(r.dense, columns, t);
    scene.frames.push_back(StickFigureSegments(model, q));
    for (const StickSegment& s : scene.frames.back()) {
      for (const Eigen::Vector2d& p : {s.from, s.to}) {
        if (!p.allFinite()) continue;
        x_lo = first ? p.x() : std::min(x_lo, p.x());
        x_hi = first ? p.x() : std::max(x_hi, p.x());
        y_lo = first ? p.y() : std::min(y_lo, p.y());
        y_hi = first ? p.y() : std::max(y_hi, p.y());
        first = false;
      }
    }
  }
  const int x_coordinate = model.FindCoordinate("x");
  if (r.fixed_final_x) {
    scene.goal_x = r.fixed_final_x;
    scene.goal_fixed = true;
  } else if (x_coordinate >= 0) {
    const std::vector<double>& x = r.dense.Numbers("q.x");
    if (!x.empty() && std::isfinite(x.back())) scene.goal_x = x.back();
  }
  // The start line x = 0 and the goal line inside the view, the floor
  // under it.
  x_lo = std::min(x_lo, 0.0);
  x_hi = std::max(x_hi, 0.0);
  if (scene.goal_x) {
    x_lo = std::min(x_lo, *scene.goal_x);
    x_hi = std::max(x_hi, *scene.goal_x);
  }
  const FloorSpec& floor = model.floor();
  for (double x : {x_lo, x_hi}) {
    const double y = floor.height + std::tan(floor.slope) * x;
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  }
  const double margin =
      std::max(0.05, 0.06 * std::max(x_hi - x_lo, y_hi - y_lo));
  scene.x_min = x_lo - margin;
  scene.x_max = x_hi + margin;
  scene.y_min = y_lo - margin;
  scene.y_max = y_hi + margin;
  return scene;
}

// Floor, start and goal lines; each extends far beyond the view through a
// point inside it, so that gnuplot clips it at the border.
void AddSceneLines(const ResultData& r, const StickScene& scene, Panel* panel) {
  const double far =
      100.0 * std::max(scene.x_max - scene.x_min, scene.y_max - scene.y_min);
  const FloorSpec& floor = r.multibody->floor();
  const double xm = 0.5 * (scene.x_min + scene.x_max);
  std::vector<double> fx = {scene.x_min - far, xm, scene.x_max + far};
  std::vector<double> fy;
  for (double x : fx) fy.push_back(floor.height + std::tan(floor.slope) * x);
  std::string floor_title =
      "floor (y = " + Format("%g", floor.height) + " m at x = 0";
  if (floor.slope != 0.0) {
    floor_title += ", slope " + Format("%.4g", floor.slope) + " rad";
  }
  Series floor_line = Line(floor_title + ")", fx, fy, kFloorGray);
  floor_line.line_width = 2.0;
  panel->series.push_back(std::move(floor_line));
  const double ym = 0.5 * (scene.y_min + scene.y_max);
  const std::vector<double> vy = {scene.y_min - far, ym, scene.y_max + far};
  Series start = Line("start, x = 0 m", {0.0, 0.0, 0.0}, vy, kBlack);
  start.line_width = 1.0;
  panel->series.push_back(std::move(start));
  if (scene.goal_x) {
    const double g = *scene.goal_x;
    Series goal = Line("goal, x = " + Format("%.3g", g) + " m" +
                           (scene.goal_fixed ? "" : " (last frame)"),
                       {g, g, g}, vy, kGoalGreen);
    goal.line_width = 1.0;
    panel->series.push_back(std::move(goal));
  }
}

Series StickSeries(const std::vector<StickSegment>& segments,
                   const std::string& title, const std::string& color) {
  Series s;
  s.title = title;
  s.color = color;
  s.line_width = 2.0;
  for (const StickSegment& segment : segments) {
    if (!s.x.empty()) {
      s.x.push_back(kNaN);
      s.y.push_back(kNaN);
    }
    s.x.push_back(segment.from.x());
    s.y.push_back(segment.from.y());
    s.x.push_back(segment.to.x());
    s.y.push_back(segment.to.y());
  }
  return s;
}

Panel ScenePanel(const StickScene& scene) {
  Panel panel;
  panel.x_label = "x [m]";
  panel.y_label = "y [m]";
  panel.equal_aspect = true;
  panel.x_range = std::pair(scene.x_min, scene.x_max);
  panel.y_range = std::pair(scene.y_min, scene.y_max);
  return panel;
}

}  // namespace

std::string QuantityLabel(const std::string& unit,
                          const std::string& fallback) {
  static const std::map<std::string, std::string> kByUnit = {
      {"m", "position"},
      {"rad", "angle"},
      {"m/s", "velocity"},
      {"rad/s", "angular velocity"},
      {"m/s^2", "acceleration"},
      {"rad/s^2", "angular acceleration"},
      {"N", "force"},
      {"N m", "torque"},
      {"s", "time"}};
  const auto it = kByUnit.find(unit);
  const std::string quantity = it == kByUnit.end() ? fallback : it->second;
  return quantity + " [" + (unit.empty() ? "1" : DisplayUnit(unit)) + "]";
}

Figure StickFramesFigure(const ResultData& r, int frames) {
  const std::vector<double>& t = r.dense.Numbers("t");
  const StickScene scene =
      MakeStickScene(r, EquallySpacedTimes(t.front(), t.back(), frames));
  Panel panel = ScenePanel(scene);
  panel.title = std::to_string(frames) + " equally spaced frames from " +
                Format("%.3g", t.front()) + " s to " +
                Format("%.3g", t.back()) +
                " s (dense interpolant), time from blue to red";
  AddSceneLines(r, scene, &panel);
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    const double fraction =
        scene.frames.size() > 1 ? double(i) / (scene.frames.size() - 1) : 0.0;
    panel.series.push_back(StickSeries(
        scene.frames[i], "t = " + Format("%.3f", scene.times[i]) + " s",
        TimeGradientColor(fraction)));
  }
  Figure figure;
  figure.name = "stick_frames";
  figure.title = Caption(r) + ": motion";
  figure.width = 1200;
  figure.panel_height = 560;
  figure.panels.push_back(std::move(panel));
  return figure;
}

Figure AnimationFigure(const ResultData& r, double frames_per_second) {
  const std::vector<double>& t = r.dense.Numbers("t");
  const double duration = t.back() - t.front();
  const int intervals =
      std::max(1, static_cast<int>(std::lround(duration * frames_per_second)));
  const StickScene scene =
      MakeStickScene(r, EquallySpacedTimes(t.front(), t.back(), intervals + 1));
  Figure figure;
  figure.name = "motion";
  figure.title = Caption(r);
  figure.width = 800;
  figure.panel_height = 560;
  figure.legend_width = 0.04;
  figure.animation = true;
  figure.frame_delay_cs =
      std::max(1, static_cast<int>(std::lround(100.0 * duration / intervals)));
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    Panel panel = ScenePanel(scene);
    panel.legend = false;
    panel.title = "t = " + Format("%.2f", scene.times[i]) + " s";
    AddSceneLines(r, scene, &panel);
    const double fraction =
        scene.frames.size() > 1 ? double(i) / (scene.frames.size() - 1) : 0.0;
    panel.series.push_back(
        StickSeries(scene.frames[i], "", TimeGradientColor(fraction)));
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

Figure ContactModesFigure(const ResultData& r,
                          const ModeScheduleOptions& options) {
  const ContactModeThresholds& thresholds = options.thresholds;
  const CsvTable& table = r.trajectory;
  const ContactSamples samples = ReadContactSamples(table);
  const ModeSchedule schedule = BuildModeSchedule(samples, options);
  const std::vector<double>& t = samples.times;
  const ContactMode modes[] = {ContactMode::kSticking, ContactMode::kSliding,
                               ContactMode::kFlight};
  const char* colors[] = {"#2166ac", "#f4a321", "#dcdcdc"};
  Panel panel;
  panel.x_label = "t [s]";
  panel.y_label = "contact point";
  panel.title =
      "contact when gap <= " + Format("%g", thresholds.gap) +
      " m or normal force >= " + Format("%g", thresholds.normal_force) +
      " N; sliding when also |slip| > " + Format("%g", thresholds.slip_speed) +
      " m/s";
  const int n = static_cast<int>(samples.names.size());
  panel.y_range = std::pair(-0.6, n - 0.4);
  panel.x_range = std::pair(t.front(), t.back());
  for (int m = 0; m < 3; ++m) {
    Series s;
    s.style = SeriesStyle::kRectangles;
    s.title = ContactModeName(modes[m]);
    s.color = colors[m];
    panel.series.push_back(std::move(s));
  }
  for (int i = 0; i < n; ++i) {
    const double row = n - 1 - i;  // first contact point on top
    panel.y_tics.emplace_back(row, samples.names[i]);
    const std::vector<ContactModeSpan> spans =
        ContactModeSpans(t, samples.gaps[i], samples.normal_forces[i],
                         samples.slips[i], thresholds);
    for (const ContactModeSpan& span : spans) {
      const int m = span.mode == ContactMode::kSticking  ? 0
                    : span.mode == ContactMode::kSliding ? 1
                                                         : 2;
      Series& s = panel.series[m];
      s.x.push_back(span.t_start);
      s.x2.push_back(span.t_end);
      s.y.push_back(row - 0.36);
      s.y2.push_back(row + 0.36);
    }
  }
  // The boundaries between phases, one vertical line each (NaN breaks).
  Series boundaries;
  boundaries.title = "phase boundary (knot)";
  boundaries.color = "#000000";
  boundaries.dash = 2;
  boundaries.line_width = 1.0;
  for (size_t p = 1; p < schedule.phases.size(); ++p) {
    const double at = schedule.phases[p].t_start;
    boundaries.x.insert(boundaries.x.end(), {at, at, kNaN});
    boundaries.y.insert(boundaries.y.end(), {-0.6, n - 0.4, kNaN});
  }
  if (!boundaries.x.empty()) panel.series.push_back(std::move(boundaries));
  Figure figure;
  figure.name = "contact_modes";
  figure.title = Caption(r) + ": contact mode of each point at the " +
                 std::to_string(t.size()) + " knot and collocation points, " +
                 std::to_string(schedule.phases.size()) + " phases";
  figure.panel_height = std::max(220, 110 + 26 * n);
  figure.left_margin = 120;
  figure.panels.push_back(std::move(panel));
  return figure;
}

Figure ContactForcesFigure(const ResultData& r,
                           const ContactModeThresholds& thresholds) {
  Figure figure;
  figure.name = "contact_forces";
  figure.title = Caption(r) + ": ground reaction forces";
  figure.panel_height = 280;
  std::vector<std::string> contacts;
  for (const std::string& name : r.dense.NamesWithPrefix("lambda_n.")) {
    contacts.push_back(Suffix(name, "lambda_n."));
  }
  const std::vector<double>& dense_t = r.dense.Numbers("t");
  const std::vector<double>& point_t = r.trajectory.Numbers("t");
  const struct {
    const char* prefix;
    const char* word;
  } components[] = {{"lambda_n.", "normal"}, {"lambda_t.", "tangential"}};

  // Sums over the contact points of each body that has two or more (the
  // feet of the walker), in model order.
  if (r.multibody != nullptr) {
    std::vector<std::pair<std::string, std::vector<std::string>>> bodies;
    for (int b = 0; b < static_cast<int>(r.multibody->bodies().size()); ++b) {
      std::vector<std::string> members;
      for (const auto& contact : r.multibody->contacts()) {
        if (contact.body == b && std::find(contacts.begin(), contacts.end(),
                                           contact.name) != contacts.end()) {
          members.push_back(contact.name);
        }
      }
      if (members.size() >= 2) {
        bodies.emplace_back(r.multibody->bodies()[b].name, members);
      }
    }
    for (const auto& component : components) {
      if (bodies.empty()) break;
      const std::string unit =
          r.dense.Unit(component.prefix + bodies[0].second[0]);
      Panel panel;
      panel.title = std::string(component.word) +
                    " force per body, summed over its contact points";
      panel.x_label = "t [s]";
      panel.y_label =
          component.word + std::string(" force [") + DisplayUnit(unit) + "]";
      for (size_t i = 0; i < bodies.size(); ++i) {
        std::vector<double> dense_sum(dense_t.size(), 0.0);
        std::vector<double> point_sum(point_t.size(), 0.0);
        int members = 0;
        for (const std::string& c : bodies[i].second) {
          const std::string column = component.prefix + c;
          if (r.dense.Unit(column) != unit) continue;  // never mix units
          const std::vector<double>& d = r.dense.Numbers(column);
          for (size_t k = 0; k < d.size(); ++k) dense_sum[k] += d[k];
          if (r.trajectory.Has(column)) {
            const std::vector<double>& p = r.trajectory.Numbers(column);
            for (size_t k = 0; k < p.size(); ++k) point_sum[k] += p[k];
          }
          ++members;
        }
        const std::string color = CycleColor(static_cast<int>(i));
        panel.series.push_back(Line(bodies[i].first + " (sum of " +
                                        std::to_string(members) + " points)",
                                    dense_t, dense_sum, color));
        panel.series.push_back(Dots(point_t, point_sum, color));
      }
      figure.panels.push_back(std::move(panel));
    }
  }

  // Per point: those whose normal force reaches the contact threshold
  // somewhere (all when none does).
  std::vector<std::string> loaded;
  for (const std::string& c : contacts) {
    const std::vector<double>& f = r.trajectory.Has("lambda_n." + c)
                                       ? r.trajectory.Numbers("lambda_n." + c)
                                       : r.dense.Numbers("lambda_n." + c);
    const bool reaches = std::any_of(f.begin(), f.end(), [&](double v) {
      return v >= thresholds.normal_force;
    });
    if (reaches) loaded.push_back(c);
  }
  const bool all = loaded.empty();
  if (all) loaded = contacts;
  for (const auto& component : components) {
    std::vector<std::string> names;
    for (const std::string& c : loaded) {
      if (r.dense.Has(component.prefix + c)) {
        names.push_back(component.prefix + c);
      }
    }
    for (const ColumnGroup& group : GroupByFamilyAndUnit(r.dense, names)) {
      Panel panel;
      panel.title = std::string(component.word) + " force per contact point" +
                    (all ? ""
                         : " (points with a normal force >= " +
                               Format("%g", thresholds.normal_force) + " N)");
      panel.x_label = "t [s]";
      panel.y_label = component.word + std::string(" force [") +
                      DisplayUnit(group.unit) + "]";
      std::vector<std::string> labels;
      for (const std::string& name : group.names) {
        labels.push_back(MemberLabel(group, name));
      }
      AddDenseAndPoints(r, group.names, labels, &panel);
      figure.panels.push_back(std::move(panel));
    }
  }
  return figure;
}

Figure TimeSeriesFigure(const ResultData& r, const std::string& prefix,
                        const std::string& name, const std::string& title) {
  Figure figure;
  figure.name = name;
  figure.title = Caption(r) + ": " + title;
  figure.panel_height = 300;
  const std::vector<std::string> names = r.dense.NamesWithPrefix(prefix + ".");
  for (const ColumnGroup& group : GroupByFamilyAndUnit(r.dense, names)) {
    Panel panel;
    panel.title = title + " in " + DisplayUnit(group.unit);
    panel.x_label = "t [s]";
    panel.y_label = QuantityLabel(group.unit, prefix);
    std::vector<std::string> labels;
    for (const std::string& column : group.names) {
      labels.push_back(MemberLabel(group, column));
    }
    AddDenseAndPoints(r, group.names, labels, &panel);
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

namespace {

std::string FamilyTitle(const ColumnGroup& group) {
  static const std::map<std::string, std::string> kTitles = {
      {"eta",
       "collocation error eta = integral over the segment of |f(x, u, "
       "lambda) - xdot| (eq. 4.5.8)"},
      {"relative_eta",
       "relative collocation error eta / (1 + max |x|, |xdot|) per segment"},
      {"max_residual",
       "largest |f(x, u, lambda) - xdot| in each segment (eq. 4.5.7)"},
      {"replay_drift",
       "largest replay drift |x_replay - x_plan| in each segment"},
      {"segment_defect",
       "drift after one segment integrated from the plan's knot"},
      {"drift", "drift |x_simulated - x_plan|"}};
  const auto it = kTitles.find(group.family);
  std::string title = it == kTitles.end() ? group.family : it->second;
  if (group.kind == "q") title += ", position rows";
  if (group.kind == "v") title += ", velocity rows";
  return title;
}

// One panel per group of the numeric columns `names` of `table` against x
// (intervals [x, x2] as steps when x2 is given).
void AddGroupedPanels(const CsvTable& table,
                      const std::vector<std::string>& names,
                      const std::vector<double>& x,
                      const std::vector<double>* x2, const std::string& x_label,
                      Figure* figure) {
  for (const ColumnGroup& group : GroupByFamilyAndUnit(table, names)) {
    Panel panel;
    panel.title = FamilyTitle(group);
    panel.x_label = x_label;
    // Relative errors are dimensionless even when the header gives no unit.
    const bool relative = group.family.find("rel") != std::string::npos;
    panel.y_label = ColumnLabel(
        group.family, group.unit.empty() && relative ? "1" : group.unit);
    std::vector<const std::vector<double>*> columns;
    for (const std::string& name : group.names) {
      columns.push_back(&table.Numbers(name));
    }
    panel.log_y = SpansDecades(columns, 1e2);
    for (size_t i = 0; i < group.names.size(); ++i) {
      const std::vector<double>& v = *columns[i];
      Series s;
      s.title = MemberLabel(group, group.names[i]);
      if (x2 == nullptr) {
        s.x = x;
        s.y = v;
      } else {
        for (size_t k = 0; k < v.size(); ++k) {
          s.x.insert(s.x.end(), {x[k], (*x2)[k]});
          s.y.insert(s.y.end(), {v[k], v[k]});
        }
      }
      s.dash = i >= 10 ? 2 : 1;
      panel.series.push_back(std::move(s));
    }
    figure->panels.push_back(std::move(panel));
  }
}

// The numeric columns of `table` except `skip` (text columns such as a
// status or a true/false flag are not plotted).
std::vector<std::string> NumericColumnsExcept(
    const CsvTable& table, const std::vector<std::string>& skip) {
  std::vector<std::string> names;
  for (const ColumnName& c : table.columns()) {
    if (std::find(skip.begin(), skip.end(), c.name) == skip.end() &&
        table.IsNumeric(c.name)) {
      names.push_back(c.name);
    }
  }
  return names;
}

}  // namespace

std::vector<Figure> ErrorTableFigures(const ResultData& r) {
  const CsvTable& table = *r.errors;
  const std::vector<double>& t_start = table.FiniteNumbers("t_start");
  const std::vector<double>& t_end = table.FiniteNumbers("t_end");
  const std::vector<std::string> names =
      NumericColumnsExcept(table, {"t_start", "t_end", "segment"});
  // One figure per family of columns (eta, relative_eta, ...).
  std::vector<std::string> families;
  for (const ColumnGroup& group : GroupByFamilyAndUnit(table, names)) {
    if (std::find(families.begin(), families.end(), group.family) ==
        families.end()) {
      families.push_back(group.family);
    }
  }
  std::vector<Figure> figures;
  for (const std::string& family : families) {
    std::vector<std::string> members;
    for (const std::string& name : names) {
      if (name == family ||
          name.compare(0, family.size() + 1, family + ".") == 0) {
        members.push_back(name);
      }
    }
    Figure figure;
    figure.name = family == "eta" ? "collocation_error" : "errors_" + family;
    figure.title = Caption(r) + ": " + family + " per segment (errors.csv)";
    figure.panel_height = 280;
    AddGroupedPanels(table, members, t_start, &t_end, "t [s]", &figure);
    figures.push_back(std::move(figure));
  }
  return figures;
}

// The drift per state row over time of replay.csv or rollout.csv.
Figure DriftFigure(const ResultData& r, const CsvTable& table,
                   const std::string& name, const std::string& what) {
  Figure figure;
  figure.name = name;
  figure.title = Caption(r) + ": " + what;
  figure.panel_height = 280;
  AddGroupedPanels(table, NumericColumnsExcept(table, {"t"}),
                   table.FiniteNumbers("t"), nullptr, "t [s]", &figure);
  return figure;
}

Figure ReplayDriftFigure(const ResultData& r) {
  return DriftFigure(r, *r.replay, "replay_drift",
                     "replay drift, dynamics integrated with the plan's u and "
                     "lambda (replay.csv)");
}

Figure RolloutDriftFigure(const ResultData& r) {
  return DriftFigure(r, *r.rollout, "rollout_drift",
                     "open-loop rollout drift, the plan's u on a compliant "
                     "ground (rollout.csv)");
}

Figure RefinementFigure(const ResultData& r) {
  const CsvTable& table = *r.refinement;
  Figure figure;
  figure.name = "refinement";
  figure.title = Caption(r) + ": mesh refinement history (refinement.csv)";
  figure.panel_height = 220;
  const std::vector<double>& pass = table.FiniteNumbers("pass");
  for (const std::string& name : NumericColumnsExcept(table, {"pass"})) {
    const ColumnName c{name, table.Unit(name)};
    const std::vector<double>& values = table.Numbers(c.name);
    Panel panel;
    panel.title = c.name + " per pass";
    panel.x_label = "refinement pass";
    panel.y_label = ColumnLabel(c.name, c.unit);
    panel.log_y = SpansDecades({&values}, 1e2);
    panel.legend = false;  // one series, named by the axis
    if (pass.size() <= 20) panel.x_tic_step = 1.0;
    Series s = Line(c.name, pass, values, CycleColor(0));
    s.style = SeriesStyle::kLinesPoints;
    s.point_size = 0.9;
    panel.series.push_back(std::move(s));
    figure.panels.push_back(std::move(panel));
  }
  return figure;
}

std::vector<Figure> ResultFigures(const ResultData& r,
                                  const ResultFigureOptions& options,
                                  std::vector<std::string>* notes) {
  std::vector<Figure> figures;
  auto note = [&](const std::string& text) {
    if (notes != nullptr) notes->push_back(text);
  };
  if (r.multibody != nullptr) {
    figures.push_back(StickFramesFigure(r, options.stick_frames));
    if (options.animation) {
      figures.push_back(AnimationFigure(r, options.animation_rate));
    } else {
      note("motion.gif skipped (--no-animation)");
    }
  } else {
    note("stick_frames and motion.gif skipped: model '" + r.model_name +
         "' is not a multibody tree");
  }
  if (!r.trajectory.NamesWithPrefix("gap.").empty()) {
    figures.push_back(ContactModesFigure(r, options.modes));
    figures.push_back(ContactForcesFigure(r, options.modes.thresholds));
  } else {
    note("contact_modes and contact_forces skipped: no contact points");
  }
  figures.push_back(
      TimeSeriesFigure(r, "q", "positions", "generalized coordinates q"));
  figures.push_back(TimeSeriesFigure(r, "v", "velocities", "velocities v"));
  if (!r.dense.NamesWithPrefix("u.").empty()) {
    figures.push_back(TimeSeriesFigure(r, "u", "controls", "controls u"));
  } else {
    note("controls skipped: no control columns");
  }
  if (r.errors) {
    for (Figure& figure : ErrorTableFigures(r)) {
      figures.push_back(std::move(figure));
    }
  } else {
    note("collocation_error skipped: no errors.csv (run `workbench analyze " +
         r.directory.string() + "`)");
  }
  if (r.replay) {
    figures.push_back(ReplayDriftFigure(r));
  } else {
    note("replay_drift skipped: no replay.csv (run `workbench analyze " +
         r.directory.string() + "`)");
  }
  if (r.rollout) figures.push_back(RolloutDriftFigure(r));
  if (r.refinement) {
    figures.push_back(RefinementFigure(r));
  } else {
    note("refinement skipped: no refinement.csv");
  }
  // A figure without panels has nothing to show.
  figures.erase(std::remove_if(figures.begin(), figures.end(),
                               [&](const Figure& f) {
                                 if (!f.panels.empty()) return false;
                                 note(f.name + " skipped: no columns to plot");
                                 return true;
                               }),
                figures.end());
  return figures;
}

}  // namespace workbench::plots
