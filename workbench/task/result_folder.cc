#include "workbench/task/result_folder.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/io/trajectory_file.h"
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

// summary.json's string `key`, absent when missing or not a string.
std::optional<std::string> OptionalString(const nlohmann::json& summary,
                                          const char* key) {
  if (!summary.contains(key) || !summary[key].is_string()) return std::nullopt;
  return summary[key].get<std::string>();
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
    // A count (knots, iterations, NLP sizes): an integral number in
    // [0, INT_MAX], never cast out of range.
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
    if (j.contains("target_missed") && !j["target_missed"].is_boolean()) {
      ThrowInputError(path, 0, where + ".target_missed",
                      "expected true or false");
    }
    stage.target_missed =
        j.contains("target_missed") && j["target_missed"].get<bool>();
    if (j.contains("closing") && !j["closing"].is_boolean()) {
      ThrowInputError(path, 0, where + ".closing", "expected true or false");
    }
    stage.closing = j.contains("closing") && j["closing"].get<bool>();
    stage.result.iterations = count("iterations");
    stage.result.objective = number("objective");
    stage.result.constraint_violation = number("max_constraint_violation");
    stage.result.wall_time = number("wall_time_s");
    // Written by later versions; older folders lack them.
    if (j.contains("cpu_time_s")) stage.result.cpu_time = number("cpu_time_s");
    if (j.contains("task_objective")) {
      stage.complementarity.objective_term =
          stage.result.objective - number("task_objective");
    }
    if (j.contains("complementarity_slack")) {
      stage.complementarity.slack = number("complementarity_slack");
    }
    stage.complementarity.normal = number("complementarity_normal_m_N");
    stage.complementarity.friction =
        number("complementarity_friction_N_m_per_s");
    stage.variables = count("variables");
    stage.constraints = count("constraints");
    stages.push_back(stage);
  }
  return stages;
}

// summary.json's "stages": one object per Ipopt solve (knots, homotopy,
// status, iterations, objective, violations, complementarity, times [s],
// NLP size).
nlohmann::json StagesJson(const TaskSolution& solution) {
  nlohmann::json stages = nlohmann::json::array();
  for (const SolveStage& st : solution.stages) {
    nlohmann::json j;
    j["knots"] = st.knots;
    j["homotopy"] = st.homotopy;
    j["status"] = st.result.status;
    j["converged"] = st.result.converged;
    j["target_missed"] = st.target_missed;
    j["closing"] = st.closing;
    j["iterations"] = st.result.iterations;
    j["objective"] = st.result.objective;
    j["max_constraint_violation"] = st.result.constraint_violation;
    j["complementarity_normal_m_N"] = st.complementarity.normal;
    j["complementarity_friction_N_m_per_s"] = st.complementarity.friction;
    j["complementarity_max_scaled"] = st.complementarity.max_scaled;
    if (st.complementarity.slack >= 0.0) {
      j["complementarity_slack"] = st.complementarity.slack;
    }
    j["task_objective"] = st.TaskObjective();
    j["wall_time_s"] = st.result.wall_time;
    j["function_time_s"] = st.result.function_time;
    j["linear_solver_time_s"] = st.result.linear_solver_time;
    j["cpu_time_s"] = st.result.cpu_time;
    j["linear_solver_cpu_time_s"] = st.result.linear_solver_cpu_time;
    j["hessian_cpu_time_s"] = st.result.hessian_cpu_time;
    j["jacobian_cpu_time_s"] = st.result.jacobian_cpu_time;
    j["inertia_corrections"] = st.result.inertia_corrections;
    j["ldl_factorizations"] = st.result.ldl_factorizations;
    j["ldl_early_stops"] = st.result.ldl_early_stops;
    j["ldl_forecasts"] = st.result.ldl_forecasts;
    j["ldl_handovers"] = st.result.ldl_handovers;
    j["variables"] = st.variables;
    j["constraints"] = st.constraints;
    stages.push_back(j);
  }
  return stages;
}

}  // namespace

void WriteSolution(const TaskSpec& task, const TaskSolution& solution,
                   const std::string& directory, int samples_per_segment) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    ThrowInputError(directory, 0, "--out",
                    "cannot create the directory: " + error.message());
  }
  const DynamicsModel& model = *task.model;
  const int last_stage = static_cast<int>(solution.stages.size()) - 1;
  const bool earlier_result = !solution.converged &&
                              solution.converged_trajectory.has_value() &&
                              solution.converged_stage < last_stage;
  if (earlier_result) {
    // The usable result is the last converged stage; the failed stage's
    // iterate is kept beside it.
    WriteTrajectoryFiles(model, *solution.converged_trajectory, directory,
                         samples_per_segment);
    if (solution.trajectory.has_value()) {
      const fs::path failed = fs::path(directory) / "last_iterate";
      fs::create_directories(failed, error);
      if (error) {
        ThrowInputError(failed.string(), 0, "--out",
                        "cannot create the directory: " + error.message());
      }
      WriteTrajectoryFiles(model, *solution.trajectory, failed,
                           samples_per_segment);
    }
  } else if (solution.trajectory.has_value()) {
    WriteTrajectoryFiles(model, *solution.trajectory, directory,
                         samples_per_segment);
  }
  // The multipliers of the stage trajectory.csv holds, when it converged
  // (restarts primal-dual on any mesh); none from an older run stays.
  const fs::path multipliers_file = fs::path(directory) / "multipliers.csv";
  const bool with_multipliers = (earlier_result || solution.converged) &&
                                solution.converged_multipliers != nullptr;
  if (with_multipliers) {
    WriteFileAtomically(multipliers_file,
                        MultiplierTracksCsv(*solution.converged_multipliers));
  } else {
    fs::remove(multipliers_file, error);
  }
  nlohmann::json summary;
  summary["task"] = task.name;
  summary["task_file"] = task.source;
  summary["model"] = task.model_name;
  // The solved mesh's scheme (a refinement pass may differ from the task's).
  summary["scheme"] = solution.transcription != nullptr
                          ? solution.transcription->scheme().name()
                          : task.transcription.scheme;
  summary["dynamics_form"] = DynamicsFormNames().Name(task.transcription.form);
  summary["complementarity_strategy"] = task.transcription.contact.strategy;
  summary["hessian"] = task.ipopt.exact_hessian ? "exact" : "limited-memory";
  summary["linear_solver"] = task.ipopt.linear_solver;
  summary["converged"] = solution.converged;
  summary["wall_time_s"] = solution.wall_time;
  // Index into "stages" of the stage trajectory.csv holds (-1: none).
  summary["result_stage"] = earlier_result || solution.converged
                                ? solution.converged_stage
                                : last_stage;
  if (with_multipliers) {
    // Their complementarity setting (epsilon or rho of that stage).
    summary["multipliers_homotopy"] = solution.converged_multipliers->homotopy;
  }
  const nlohmann::json stages = StagesJson(solution);
  summary["stages"] = stages;
  if (solution.physics_guess.has_value()) {
    summary["guess"] = nlohmann::json::parse(solution.physics_guess->Json());
  }
  // Totals of all stages: iterations, function and linear-solver wall times,
  // Ipopt's process CPU time and its parts (s).
  for (const char* key :
       {"iterations", "inertia_corrections", "ldl_factorizations",
        "ldl_early_stops", "ldl_forecasts", "ldl_handovers"}) {
    int total = 0;
    for (const nlohmann::json& st : stages) total += st[key].get<int>();
    summary[key] = total;
  }
  for (const char* key : {"function_time_s", "linear_solver_time_s",
                          "cpu_time_s", "linear_solver_cpu_time_s",
                          "hessian_cpu_time_s", "jacobian_cpu_time_s"}) {
    double total = 0.0;
    for (const nlohmann::json& st : stages) total += st[key].get<double>();
    summary[key] = total;
  }
  // The final stage's outcome.
  if (!stages.empty()) {
    for (const char* key :
         {"status", "objective", "task_objective", "max_constraint_violation",
          "complementarity_normal_m_N", "complementarity_friction_N_m_per_s",
          "complementarity_max_scaled"}) {
      summary[key] = stages.back()[key];
    }
  }
  WriteFileAtomically(fs::path(directory) / "summary.json",
                      summary.dump(2) + "\n");
}

SummaryJson ParseSolveSummary(const std::string& text,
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
  SummaryJson result;
  const std::optional<std::string> scheme = OptionalString(summary, "scheme");
  if (!scheme) ThrowInputError(path, 0, "scheme", "expected a string");
  result.scheme = *scheme;
  result.status = OptionalString(summary, "status").value_or("");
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
  result.task_file = OptionalString(summary, "task_file");
  result.model = OptionalString(summary, "model");
  result.task = OptionalString(summary, "task").value_or("");
  if (summary.contains("multipliers_homotopy") &&
      summary["multipliers_homotopy"].is_number()) {
    result.multipliers_homotopy = summary["multipliers_homotopy"].get<double>();
  }
  return result;
}

SolveResult ReadSolveResult(const std::string& directory,
                            const std::string& task_file) {
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    ThrowInputError(directory, 0, "RESULT_DIR",
                    "expected a result directory written by workbench solve");
  }
  const std::string summary_path = (fs::path(directory) / "summary.json");
  const SummaryJson summary = ParseSolveSummary(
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
      ReadTrajectoryPoints(csv_path, *result.task.model, scheme));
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
