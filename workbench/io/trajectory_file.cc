#include "workbench/io/trajectory_file.h"

#include <cmath>
#include <limits>
#include <system_error>

#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

// "rad/s" -> "rad/s^2", "m/s" -> "m/s^2", other units U -> "U/s".
std::string AccelerationUnit(const std::string& velocity_unit) {
  if (velocity_unit == "rad/s") return "rad/s^2";
  if (velocity_unit == "m/s") return "m/s^2";
  return velocity_unit + "/s";
}

// The names of the rate columns: a.<coordinate> for the velocities of a
// mechanical model, xdot.<state> for a first-order one.
std::vector<std::string> RateColumnNames(const DynamicsModel& model) {
  const std::vector<std::string> names = model.StateNames();
  const int nq = model.position_size();
  std::vector<std::string> rates;
  if (nq > 0) {
    for (int i = nq; i < model.state_size(); ++i) {
      rates.push_back("a." + names[i].substr(2));
    }
  } else {
    for (const std::string& n : names) rates.push_back("xdot." + n);
  }
  return rates;
}

void AppendRow(const DynamicsModel& model, double t, const Eigen::VectorXd& x,
               const Eigen::VectorXd& xdot, const Eigen::VectorXd& u,
               const Eigen::VectorXd& lambda, const Eigen::VectorXd* gamma,
               std::vector<std::string>* row) {
  row->push_back(FormatCsvNumber(t));
  for (int i = 0; i < x.size(); ++i) row->push_back(FormatCsvNumber(x[i]));
  const int nq = model.position_size();
  const int start = nq > 0 ? nq : 0;
  for (int i = start; i < xdot.size(); ++i) {
    row->push_back(FormatCsvNumber(xdot[i]));
  }
  for (int i = 0; i < u.size(); ++i) row->push_back(FormatCsvNumber(u[i]));
  if (const MultibodyModel* mb = model.multibody()) {
    const int nc = mb->contact_count();
    const Eigen::VectorXd gap = Gap<double>(*mb, x.head(nq));
    const Eigen::VectorXd slip =
        SlipVelocity<double>(*mb, x.head(nq), x.tail(nq));
    for (int c = 0; c < nc; ++c) {
      row->push_back(FormatCsvNumber(lambda[c]));
      row->push_back(FormatCsvNumber(lambda[nc + c]));
      if (gamma != nullptr) row->push_back(FormatCsvNumber((*gamma)[c]));
      row->push_back(FormatCsvNumber(gap[c]));
      row->push_back(FormatCsvNumber(slip[c]));
    }
  }
}

// The columns of one group (states, controls, ...) as numbers, row-major:
// values[row][i] is the `i`th name's value on `row`.
class ColumnGroup {
 public:
  ColumnGroup(const CsvTable& table, const std::vector<std::string>& names,
              bool finite) {
    for (const std::string& n : names) {
      columns_.push_back(finite ? &table.FiniteNumbers(n) : &table.Numbers(n));
    }
  }
  Eigen::VectorXd Row(int row) const {
    Eigen::VectorXd v(columns_.size());
    for (size_t i = 0; i < columns_.size(); ++i) v[i] = (*columns_[i])[row];
    return v;
  }

 private:
  std::vector<const std::vector<double>*> columns_;
};

std::vector<std::string> ContactColumnNames(const DynamicsModel& model,
                                            const std::string& prefix) {
  std::vector<std::string> names;
  if (const MultibodyModel* mb = model.multibody()) {
    for (const auto& c : mb->contacts()) names.push_back(prefix + c.name);
  }
  return names;
}

// Every column the reader needs, checked up front so that a missing one is
// reported with the model it was expected for.
void RequireColumns(const CsvTable& table, const DynamicsModel& model,
                    const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (!table.Has(n)) {
      ThrowInputError(
          table.source(), 1, n,
          "expected a column '" + n + "' for model '" + model.name() + "'");
    }
  }
}

// The rows of trajectory.csv as trajectory points with their segment.
struct CsvPoint {
  int segment = 0;
  TrajectoryPoint point;
};

std::vector<CsvPoint> ReadPoints(const CsvTable& table,
                                 const DynamicsModel& model) {
  const std::string& path = table.source();
  const std::vector<std::string> states = model.StateNames();
  const std::vector<std::string> rates = RateColumnNames(model);
  const std::vector<std::string> controls = model.ControlNames();
  const std::vector<std::string> normal =
      ContactColumnNames(model, "lambda_n.");
  const std::vector<std::string> tangent =
      ContactColumnNames(model, "lambda_t.");
  const std::vector<std::string> gamma = ContactColumnNames(model, "gamma.");
  for (const auto* group :
       {&states, &rates, &controls, &normal, &tangent, &gamma}) {
    RequireColumns(table, model, *group);
  }
  RequireColumns(table, model, {"t", "point", "segment"});
  const std::vector<double>& times = table.FiniteNumbers("t");
  const std::vector<double>& segments = table.FiniteNumbers("segment");
  const std::vector<std::string> kinds = table.Text("point");
  const ColumnGroup x(table, states, true), r(table, rates, true),
      u(table, controls, true), ln(table, normal, true),
      lt(table, tangent, true), g(table, gamma, true);
  const int nq = model.position_size();
  std::vector<CsvPoint> points;
  for (int row = 0; row < table.rows(); ++row) {
    const int line = table.line(row);
    CsvPoint p;
    if (kinds[row] != "knot" && kinds[row] != "collocation") {
      ThrowInputError(
          path, line, "point",
          "expected 'knot' or 'collocation', got '" + kinds[row] + "'");
    }
    p.point.is_knot = kinds[row] == "knot";
    // Range-checked before the int cast.
    if (segments[row] < 0 || segments[row] != std::floor(segments[row]) ||
        segments[row] > std::numeric_limits<int>::max() - 1) {
      ThrowInputError(path, line, "segment", "expected a segment index >= 0");
    }
    p.segment = static_cast<int>(segments[row]);
    p.point.time = times[row];
    p.point.x = x.Row(row);
    const Eigen::VectorXd rate = r.Row(row);
    p.point.xdot.resize(model.state_size());
    if (nq > 0) {
      p.point.xdot << p.point.x.tail(nq), rate;
    } else {
      p.point.xdot = rate;
    }
    p.point.u = u.Row(row);
    p.point.lambda.resize(2 * static_cast<int>(normal.size()));
    p.point.lambda << ln.Row(row), lt.Row(row);
    p.point.gamma = g.Row(row);
    if (!points.empty()) {
      const CsvPoint& previous = points.back();
      if (p.segment != previous.segment && p.segment != previous.segment + 1) {
        ThrowInputError(path, line, "segment",
                        "expected segment " + std::to_string(previous.segment) +
                            " or " + std::to_string(previous.segment + 1));
      }
      // Two knot rows may share a time across a segment change: a phase
      // boundary's end and start copies.
      const bool boundary_copies = p.point.is_knot && previous.point.is_knot &&
                                   p.segment == previous.segment + 1 &&
                                   p.point.time == previous.point.time;
      if (!(p.point.time > previous.point.time) && !boundary_copies) {
        ThrowInputError(path, line, "t",
                        "expected times increasing along the rows");
      }
    } else if (p.segment != 0) {
      ThrowInputError(path, line, "segment",
                      "expected the first row in segment 0");
    }
    points.push_back(std::move(p));
  }
  if (points.size() < 2) {
    ThrowInputError(path, 0, "", "expected at least two point rows");
  }
  return points;
}

// The degree of `scheme` with `count` points per segment, -1 if none.
int DegreeWithPoints(const CollocationScheme& scheme, size_t count) {
  int degree = -1;
  for (int d = scheme.min_degree(); d <= scheme.max_degree(); ++d) {
    if (scheme.Points(d).size() == count) degree = d;
  }
  return degree;
}

// The collocation trajectory of `table`'s rows (ReadPoints).
CollocationTrajectory BuildTrajectory(
    const CsvTable& table, std::shared_ptr<const CollocationScheme> scheme,
    const DynamicsModel& model) {
  const std::vector<CsvPoint> rows = ReadPoints(table, model);
  const std::string& path = table.source();
  const int segments = rows.back().segment + 1;
  std::vector<std::vector<int>> segment_points(segments);
  for (size_t r = 0; r < rows.size(); ++r) {
    segment_points[rows[r].segment].push_back(static_cast<int>(r));
  }
  for (int s = 0; s + 1 < segments; ++s) {
    // A segment's rows hold its first knot and its collocation points, and
    // its own last knot where a phase boundary gives it one (a second knot
    // row: the end copy, e.g. v- before an impact); otherwise its last knot
    // is the next segment's first row.
    const std::vector<int>& own = segment_points[s];
    if (own.size() >= 2 && rows[own.back()].point.is_knot) continue;
    segment_points[s].push_back(segment_points[s + 1].front());
  }
  std::vector<TrajectoryPoint> points;
  for (const CsvPoint& r : rows) points.push_back(r.point);
  std::vector<double> knot_times;
  std::vector<int> degrees;
  for (int s = 0; s < segments; ++s) {
    const std::vector<int>& ids = segment_points[s];
    const std::string where = "segment " + std::to_string(s);
    if (ids.size() < 2 || !points[ids.front()].is_knot ||
        !points[ids.back()].is_knot) {
      ThrowInputError(path, table.line(ids.front()), "point",
                      where + ": expected knot rows at both ends");
    }
    const int degree = DegreeWithPoints(*scheme, ids.size());
    if (degree < 0) {
      ThrowInputError(path, table.line(ids.front()), "segment",
                      where + " has " + std::to_string(ids.size()) +
                          " points, which no degree of scheme '" +
                          scheme->name() + "' has");
    }
    const std::vector<CollocationPoint> layout = scheme->Points(degree);
    const double t0 = points[ids.front()].time;
    const double h = points[ids.back()].time - t0;
    for (size_t i = 0; i < ids.size(); ++i) {
      TrajectoryPoint& p = points[ids[i]];
      const double tau = (p.time - t0) / h;
      if (std::abs(tau - layout[i].tau) > 1e-9 ||
          p.is_knot != (i == 0 || i + 1 == ids.size())) {
        ThrowInputError(path, table.line(ids[i]), "t",
                        where + ": expected a point at tau = " +
                            std::to_string(layout[i].tau) + " of scheme '" +
                            scheme->name() + "'");
      }
      // A shared knot is collocated if either segment collocates it.
      p.collocated = p.collocated || layout[i].collocated;
    }
    knot_times.push_back(t0);
    degrees.push_back(degree);
  }
  knot_times.push_back(rows.back().point.time);
  return CollocationTrajectory(scheme, knot_times, degrees, segment_points,
                               points, model.position_size());
}

// The table of `path`, or InputError "expected a trajectory.csv (no such
// file)" under `key`.
CsvTable ReadTable(const std::string& path, const std::string& key) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    ThrowInputError(path, 0, key, "expected a trajectory.csv (no such file)");
  }
  return CsvTable::Read(path);
}

}  // namespace

std::vector<std::string> TrajectoryCsvHeader(const DynamicsModel& model,
                                             bool points) {
  std::vector<std::string> h = {"t [s]"};
  if (points) {
    h.push_back("point");
    h.push_back("segment");
  }
  const std::vector<std::string> names = model.StateNames();
  const std::vector<std::string> units = model.StateUnits();
  for (size_t i = 0; i < names.size(); ++i) {
    h.push_back(names[i] + " [" + units[i] + "]");
  }
  const std::vector<std::string> rates = RateColumnNames(model);
  const int nq = model.position_size();
  for (size_t i = 0; i < rates.size(); ++i) {
    h.push_back(rates[i] + " [" +
                (nq > 0 ? AccelerationUnit(units[nq + i]) : units[i] + "/s") +
                "]");
  }
  const std::vector<std::string> cn = model.ControlNames();
  const std::vector<std::string> cu = model.ControlUnits();
  for (size_t i = 0; i < cn.size(); ++i) {
    h.push_back(cn[i] + " [" + cu[i] + "]");
  }
  if (const MultibodyModel* mb = model.multibody()) {
    for (const auto& c : mb->contacts()) {
      h.push_back("lambda_n." + c.name + " [N]");
      h.push_back("lambda_t." + c.name + " [N]");
      if (points) h.push_back("gamma." + c.name + " [m/s]");
      h.push_back("gap." + c.name + " [m]");
      h.push_back("slip." + c.name + " [m/s]");
    }
  }
  return h;
}

std::string TrajectoryPointsCsv(const DynamicsModel& model,
                                const CollocationTrajectory& trajectory) {
  std::string text = CsvLine(TrajectoryCsvHeader(model, true));
  const int segments = trajectory.segment_count();
  for (int s = 0; s < segments; ++s) {
    const std::vector<int>& ids = trajectory.segment_points()[s];
    for (size_t i = 0; i < ids.size(); ++i) {
      // Shared knots appear once: as the start of their segment, and the
      // final knot at the end of the last segment. A segment ending on a
      // point of its own (the end copy of a phase boundary knot) writes it.
      if (i + 1 == ids.size() && s + 1 < segments &&
          ids.back() == trajectory.segment_points()[s + 1].front()) {
        continue;
      }
      const TrajectoryPoint& p = trajectory.points()[ids[i]];
      std::vector<std::string> row;
      AppendRow(model, p.time, p.x, p.xdot, p.u, p.lambda, &p.gamma, &row);
      row.insert(row.begin() + 1, std::to_string(s));
      row.insert(row.begin() + 1, p.is_knot ? "knot" : "collocation");
      text += CsvLine(row);
    }
  }
  return text;
}

std::string TrajectoryDenseCsv(const DynamicsModel& model,
                               const CollocationTrajectory& trajectory,
                               int samples_per_segment) {
  std::string text = CsvLine(TrajectoryCsvHeader(model, false));
  const int segments = trajectory.segment_count();
  for (int s = 0; s < segments; ++s) {
    const double t0 = trajectory.knot_times()[s];
    const double t1 = trajectory.knot_times()[s + 1];
    const int count = samples_per_segment + (s + 1 == segments);
    for (int k = 0; k < count; ++k) {
      const double t = t0 + (t1 - t0) * k / samples_per_segment;
      const TrajectorySample sample = trajectory.EvaluateOnSegment(s, t);
      std::vector<std::string> row;
      AppendRow(model, t, sample.x, sample.xdot, sample.u, sample.lambda,
                nullptr, &row);
      text += CsvLine(row);
    }
  }
  return text;
}

void WriteTrajectoryFiles(const DynamicsModel& model,
                          const CollocationTrajectory& trajectory,
                          const std::filesystem::path& directory,
                          int samples_per_segment) {
  WriteFileAtomically(directory / "trajectory.csv",
                      TrajectoryPointsCsv(model, trajectory));
  WriteFileAtomically(
      directory / "dense.csv",
      TrajectoryDenseCsv(model, trajectory, samples_per_segment));
}

CollocationTrajectory ReadTrajectoryPoints(
    const std::string& path, const DynamicsModel& model,
    std::shared_ptr<const CollocationScheme> scheme) {
  const CsvTable table = ReadTable(path, "");
  return BuildTrajectory(table, std::move(scheme), model);
}

CollocationTrajectory ParseTrajectoryPoints(
    std::string_view text, const std::string& source,
    const DynamicsModel& model,
    std::shared_ptr<const CollocationScheme> scheme) {
  return BuildTrajectory(CsvTable::Parse(text, source), std::move(scheme),
                         model);
}

KnotSamples ReadKnotSamples(const std::string& path, const DynamicsModel& model,
                            const std::string& key) {
  const CsvTable table = ReadTable(path, key);
  const std::vector<std::string> states = model.StateNames();
  const std::vector<std::string> controls = model.ControlNames();
  const std::vector<std::string> normal =
      ContactColumnNames(model, "lambda_n.");
  const std::vector<std::string> tangent =
      ContactColumnNames(model, "lambda_t.");
  for (const auto* group : {&states, &controls, &normal, &tangent}) {
    RequireColumns(table, model, *group);
  }
  RequireColumns(table, model, {"t", "point"});
  const std::vector<double>& times = table.Numbers("t");
  const std::vector<std::string> kinds = table.Text("point");
  const ColumnGroup x(table, states, false), u(table, controls, false),
      ln(table, normal, false), lt(table, tangent, false);
  KnotSamples knots;
  for (int row = 0; row < table.rows(); ++row) {
    if (kinds[row] != "knot") continue;
    TrajectorySample s;
    s.x = x.Row(row);
    s.u = u.Row(row);
    s.lambda.resize(2 * static_cast<int>(normal.size()));
    s.lambda << ln.Row(row), lt.Row(row);
    knots.times.push_back(times[row]);
    knots.samples.push_back(std::move(s));
  }
  if (knots.times.size() < 2) {
    ThrowInputError(path, 0, key, "expected at least 2 knot rows");
  }
  return knots;
}

}  // namespace workbench
