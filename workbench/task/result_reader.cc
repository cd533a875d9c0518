#include "workbench/task/result_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"
#include "workbench/model/model_file.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;

std::string ReadWholeFile(const fs::path& path, const std::string& what) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    ThrowInputError(path.string(), 0, "",
                    "expected " + what + " (no such file)");
  }
  std::ifstream in(path);
  if (!in) ThrowInputError(path.string(), 0, "", "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

const std::string& JsonString(const nlohmann::json& summary,
                              const std::string& path, const char* key) {
  if (!summary.contains(key) || !summary[key].is_string()) {
    ThrowInputError(path, 0, key, "expected a string");
  }
  return summary[key].get_ref<const std::string&>();
}

// summary.json's "stages" array (WriteSolution in solve.h), each entry an
// object with the numbers and the status it writes.
std::vector<SolveStage> ReadStages(const nlohmann::json& summary,
                                   const std::string& path) {
  std::vector<SolveStage> stages;
  if (!summary.contains("stages")) return stages;
  if (!summary["stages"].is_array()) {
    ThrowInputError(path, 0, "stages", "expected an array");
  }
  const nlohmann::json& array = summary["stages"];
  for (size_t i = 0; i < array.size(); ++i) {
    const nlohmann::json& j = array[i];
    const std::string where = "stages[" + std::to_string(i) + "]";
    auto number = [&](const char* key) {
      if (!j.is_object() || !j.contains(key) || !j[key].is_number()) {
        ThrowInputError(path, 0, where + "." + key, "expected a number");
      }
      return j[key].get<double>();
    };
    // A count: an integral number in [0, INT_MAX] (knots, iterations, NLP
    // sizes), never cast out of range.
    auto count = [&](const char* key) {
      const double value = number(key);
      if (!(value >= 0.0 && value <= std::numeric_limits<int>::max() &&
            value == std::floor(value))) {
        ThrowInputError(path, 0, where + "." + key, "expected an integer >= 0");
      }
      return static_cast<int>(value);
    };
    SolveStage stage;
    stage.knots = count("knots");
    stage.homotopy = number("homotopy");
    if (!j.contains("status") || !j["status"].is_string()) {
      ThrowInputError(path, 0, where + ".status", "expected a string");
    }
    stage.result.status = j["status"].get<std::string>();
    if (j.contains("converged") && !j["converged"].is_boolean()) {
      ThrowInputError(path, 0, where + ".converged", "expected true or false");
    }
    stage.result.converged =
        j.contains("converged") && j["converged"].get<bool>();
    stage.result.iterations = count("iterations");
    stage.result.objective = number("objective");
    stage.result.constraint_violation = number("max_constraint_violation");
    stage.result.wall_time = number("wall_time_s");
    stage.complementarity.normal = number("complementarity_normal_m_N");
    stage.complementarity.friction =
        number("complementarity_friction_N_m_per_s");
    stage.variables = count("variables");
    stage.constraints = count("constraints");
    stages.push_back(stage);
  }
  return stages;
}

// The rows of trajectory.csv as trajectory points with their segment.
struct CsvPoint {
  int segment = 0;
  TrajectoryPoint point;
};

std::vector<CsvPoint> ReadPoints(const std::string& text,
                                 const std::string& path,
                                 const DynamicsModel& model) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) {
    ThrowInputError(path, 1, "", "expected a header line");
  }
  std::vector<std::string> header = SplitCsvLine(line);
  std::map<std::string, int> columns;
  for (size_t i = 0; i < header.size(); ++i) {
    header[i] = header[i].substr(0, header[i].find(" ["));
    columns[header[i]] = static_cast<int>(i);
  }
  auto column = [&](const std::string& name) {
    auto it = columns.find(name);
    if (it == columns.end()) {
      ThrowInputError(
          path, 1, name,
          "expected a column '" + name + "' for model '" + model.name() + "'");
    }
    return it->second;
  };
  const int t_col = column("t");
  const int kind_col = column("point");
  const int segment_col = column("segment");
  const int nq = model.position_size();
  const int nx = model.state_size();
  const std::vector<std::string> names = model.StateNames();
  std::vector<int> x_cols, rate_cols, u_cols, ln_cols, lt_cols, gamma_cols;
  for (const std::string& n : names) x_cols.push_back(column(n));
  if (nq > 0) {
    for (int i = nq; i < nx; ++i) {
      rate_cols.push_back(column("a." + names[i].substr(2)));
    }
  } else {
    for (const std::string& n : names) rate_cols.push_back(column("xdot." + n));
  }
  for (const std::string& n : model.ControlNames()) u_cols.push_back(column(n));
  if (const MultibodyModel* mb = model.multibody()) {
    for (const auto& c : mb->contacts()) {
      ln_cols.push_back(column("lambda_n." + c.name));
      lt_cols.push_back(column("lambda_t." + c.name));
      gamma_cols.push_back(column("gamma." + c.name));
    }
  }
  std::vector<CsvPoint> points;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (fields.size() != header.size()) {
      ThrowInputError(path, line_number, "",
                      "expected " + std::to_string(header.size()) +
                          " fields, got " + std::to_string(fields.size()));
    }
    auto number = [&](int col) {
      double value = 0.0;
      size_t used = 0;
      try {
        value = std::stod(fields[col], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != fields[col].size() || !std::isfinite(value)) {
        ThrowInputError(path, line_number, header[col],
                        "expected a finite number, got '" + fields[col] + "'");
      }
      return value;
    };
    auto vector = [&](const std::vector<int>& cols) {
      Eigen::VectorXd v(cols.size());
      for (size_t i = 0; i < cols.size(); ++i) v[i] = number(cols[i]);
      return v;
    };
    CsvPoint p;
    const std::string& kind = fields[kind_col];
    if (kind != "knot" && kind != "collocation") {
      ThrowInputError(path, line_number, "point",
                      "expected 'knot' or 'collocation', got '" + kind + "'");
    }
    p.point.is_knot = kind == "knot";
    const double segment = number(segment_col);
    if (segment < 0 || segment != std::floor(segment) ||
        segment > std::numeric_limits<int>::max() - 1) {
      ThrowInputError(path, line_number, "segment",
                      "expected a segment index >= 0");
    }
    p.segment = static_cast<int>(segment);
    p.point.time = number(t_col);
    p.point.x = vector(x_cols);
    const Eigen::VectorXd rates = vector(rate_cols);
    p.point.xdot.resize(nx);
    if (nq > 0) {
      p.point.xdot << p.point.x.tail(nq), rates;
    } else {
      p.point.xdot = rates;
    }
    p.point.u = vector(u_cols);
    const int nc = static_cast<int>(ln_cols.size());
    p.point.lambda.resize(2 * nc);
    p.point.lambda << vector(ln_cols), vector(lt_cols);
    p.point.gamma = vector(gamma_cols);
    if (!points.empty()) {
      const CsvPoint& previous = points.back();
      if (p.segment != previous.segment && p.segment != previous.segment + 1) {
        ThrowInputError(path, line_number, "segment",
                        "expected segment " + std::to_string(previous.segment) +
                            " or " + std::to_string(previous.segment + 1));
      }
      if (!(p.point.time > previous.point.time)) {
        ThrowInputError(path, line_number, "t",
                        "expected times increasing along the rows");
      }
    } else if (p.segment != 0) {
      ThrowInputError(path, line_number, "segment",
                      "expected the first row in segment 0");
    }
    points.push_back(std::move(p));
  }
  if (points.size() < 2) {
    ThrowInputError(path, 0, "", "expected at least two point rows");
  }
  return points;
}

CollocationTrajectory BuildTrajectory(
    const std::string& path, std::shared_ptr<const CollocationScheme> scheme,
    const DynamicsModel& model, const std::vector<CsvPoint>& rows) {
  const int segments = rows.back().segment + 1;
  std::vector<std::vector<int>> segment_points(segments);
  for (size_t r = 0; r < rows.size(); ++r) {
    segment_points[rows[r].segment].push_back(static_cast<int>(r));
  }
  for (int s = 0; s + 1 < segments; ++s) {
    // The shared knot: the next segment's first row.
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
      ThrowInputError(path, ids.front() + 2, "point",
                      where + ": expected knot rows at both ends");
    }
    int degree = -1;
    for (int d = scheme->min_degree(); d <= scheme->max_degree(); ++d) {
      if (scheme->Points(d).size() == ids.size()) degree = d;
    }
    if (degree < 0) {
      ThrowInputError(path, ids.front() + 2, "segment",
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
        ThrowInputError(path, ids[i] + 2, "t",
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

}  // namespace

SolveSummary ParseSolveSummary(const std::string& text,
                               const std::string& path) {
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    ThrowInputError(path, 0, "", "expected JSON (" + what + ")");
  }
  if (!summary.is_object()) {
    ThrowInputError(path, 0, "", "expected a JSON object");
  }
  SolveSummary result;
  result.scheme = JsonString(summary, path, "scheme");
  if (summary.contains("status") && summary["status"].is_string()) {
    result.status = summary["status"].get<std::string>();
  }
  if (summary.contains("converged") && summary["converged"].is_boolean()) {
    result.converged = summary["converged"].get<bool>();
  }
  result.stages = ReadStages(summary, path);
  if (summary.contains("wall_time_s") && summary["wall_time_s"].is_number()) {
    result.wall_time = summary["wall_time_s"].get<double>();
  }
  if (FindScheme(result.scheme) == nullptr) {
    ThrowInputError(path, 0, "scheme",
                    "unknown scheme '" + result.scheme + "'");
  }
  if (summary.contains("task_file") && summary["task_file"].is_string()) {
    result.task_file = summary["task_file"].get<std::string>();
  }
  if (summary.contains("model") && summary["model"].is_string()) {
    result.model = summary["model"].get<std::string>();
  }
  if (summary.contains("task") && summary["task"].is_string()) {
    result.task = summary["task"].get<std::string>();
  }
  if (summary.contains("multipliers_homotopy") &&
      summary["multipliers_homotopy"].is_number()) {
    result.multipliers_homotopy = summary["multipliers_homotopy"].get<double>();
  }
  return result;
}

CollocationTrajectory ParseTrajectoryCsv(
    const std::string& text, const std::string& path,
    const DynamicsModel& model,
    std::shared_ptr<const CollocationScheme> scheme) {
  const std::vector<CsvPoint> rows = ReadPoints(text, path, model);
  return BuildTrajectory(path, std::move(scheme), model, rows);
}

SolveResult ReadSolveResult(const std::string& directory,
                            const std::string& task_file) {
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    ThrowInputError(directory, 0, "RESULT_DIR",
                    "expected a result directory written by workbench solve");
  }
  const std::string summary_path = (fs::path(directory) / "summary.json");
  const SolveSummary summary = ParseSolveSummary(
      ReadWholeFile(summary_path, "summary.json"), summary_path);
  SolveResult result;
  result.directory = directory;
  result.scheme = summary.scheme;
  result.status = summary.status;
  result.converged = summary.converged;
  result.stages = summary.stages;
  result.wall_time = summary.wall_time;
  const auto scheme = FindScheme(result.scheme);
  if (task_file.empty() && !summary.task_file) {
    ThrowInputError(summary_path, 0, "task_file", "expected a string");
  }
  const std::string task_path =
      task_file.empty() ? *summary.task_file : task_file;
  if (!task_file.empty() || fs::is_regular_file(task_path, error)) {
    result.task = LoadTask(task_path);
  } else {
    if (!summary.model) {
      ThrowInputError(summary_path, 0, "model", "expected a string");
    }
    const std::string& model = *summary.model;
    result.task.name = summary.task;
    result.task.model_name = model;
    result.task.model = FindBuiltinModel(model);
    if (result.task.model == nullptr) {
      result.task.model =
          std::make_shared<const MultibodyDynamics>(LoadModel(model));
    }
    result.notes.push_back("task file '" + task_path + "' not found: model '" +
                           model +
                           "' loaded by name, without the task's pushes");
  }
  result.task.transcription.scheme = result.scheme;
  const std::string csv_path = (fs::path(directory) / "trajectory.csv");
  result.trajectory.emplace(
      ParseTrajectoryCsv(ReadWholeFile(csv_path, "a trajectory.csv"), csv_path,
                         *result.task.model, scheme));
  const fs::path multipliers_path = fs::path(directory) / "multipliers.csv";
  if (fs::is_regular_file(multipliers_path, error)) {
    auto tracks = std::make_shared<MultiplierTracks>(ParseMultiplierTracksCsv(
        ReadWholeFile(multipliers_path, "multipliers.csv"),
        multipliers_path.string()));
    if (!summary.multipliers_homotopy) {
      ThrowInputError(summary_path, 0, "multipliers_homotopy",
                      "expected a number beside multipliers.csv");
    }
    tracks->homotopy = *summary.multipliers_homotopy;
    result.multipliers = std::move(tracks);
  }
  return result;
}

}  // namespace workbench
