#include "workbench/plots/result_data.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "workbench/common/input_error.h"
#include "workbench/model/model_file.h"
#include "workbench/plots/stick_figure.h"
#include "workbench/task/task.h"

namespace workbench::plots {
namespace {

namespace fs = std::filesystem;

std::string SummaryString(const nlohmann::json& summary,
                          const std::string& path, const std::string& key,
                          bool required) {
  const auto it = summary.find(key);
  if (it == summary.end() || !it->is_string()) {
    if (required) {
      ThrowInputError(path, 0, key, "expected a string");
    }
    return "";
  }
  return it->get<std::string>();
}

nlohmann::json ReadSummary(const fs::path& path) {
  std::ifstream in(path);
  if (!in) {
    ThrowInputError(path.string(), 0, "",
                    "expected a readable summary.json written by "
                    "`workbench solve`");
  }
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json summary =
      nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (summary.is_discarded() || !summary.is_object()) {
    ThrowInputError(path.string(), 0, "", "expected a JSON object");
  }
  return summary;
}

std::optional<CsvTable> ReadOptional(const fs::path& path) {
  std::error_code error;
  if (!fs::exists(path, error)) return std::nullopt;
  return CsvTable::Read(path);
}

// Loads the model (and the task's fixed final x) into `result`.
void LoadModelOf(ResultData* result) {
  if (auto builtin = FindBuiltinModel(result->model_name)) {
    result->model = builtin;
    result->multibody = builtin->multibody();
    return;
  }
  std::error_code error;
  if (!result->task_file.empty() && fs::exists(result->task_file, error)) {
    try {
      const TaskSpec task = LoadTask(result->task_file);
      if (task.model_name == result->model_name && task.model != nullptr) {
        result->model = task.model;
        result->multibody = task.model->multibody();
        if (result->multibody != nullptr) {
          const int x = result->multibody->FindCoordinate("x");
          if (x >= 0 && task.final.lower.size() > x &&
              task.final.lower[x] == task.final.upper[x] &&
              std::isfinite(task.final.lower[x])) {
            result->fixed_final_x = task.final.lower[x];
          }
        }
        return;
      }
      result->notes.push_back("task file " + result->task_file +
                              " now names model '" + task.model_name +
                              "', not '" + result->model_name +
                              "': the goal line is the last frame's x");
    } catch (const InputError& e) {
      result->notes.push_back(std::string("task file no longer loads (") +
                              e.what() +
                              "): the goal line is the last "
                              "frame's x");
    }
  } else if (!result->task_file.empty()) {
    result->notes.push_back("task file " + result->task_file +
                            " not found: the goal line is the last frame's x");
  }
  // The model by name: a shipped model, a path, or a path relative to the
  // task file's directory.
  std::vector<std::string> candidates = {result->model_name};
  if (!result->task_file.empty()) {
    candidates.push_back(
        (fs::path(result->task_file).parent_path() / result->model_name)
            .string());
  }
  std::string last_error;
  for (const std::string& candidate : candidates) {
    try {
      auto model = LoadModel(candidate);
      result->model = std::make_shared<MultibodyDynamics>(model);
      result->multibody = result->model->multibody();
      return;
    } catch (const InputError& e) {
      last_error = e.what();
    }
  }
  result->notes.push_back("model '" + result->model_name + "' does not load (" +
                          last_error +
                          "): no stick figures, no per-body force sums");
}

}  // namespace

bool IsResultDirectory(const fs::path& directory) {
  std::error_code error;
  return fs::is_regular_file(directory / "summary.json", error);
}

ResultData LoadResult(const fs::path& directory) {
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    ThrowInputError(directory.string(), 0, "",
                    "expected a result directory written by `workbench "
                    "solve` (summary.json, trajectory.csv, dense.csv)");
  }
  ResultData result;
  result.directory = directory;
  const fs::path summary_path = directory / "summary.json";
  const nlohmann::json summary = ReadSummary(summary_path);
  result.model_name =
      SummaryString(summary, summary_path.string(), "model", true);
  result.task_name =
      SummaryString(summary, summary_path.string(), "task", false);
  result.task_file =
      SummaryString(summary, summary_path.string(), "task_file", false);
  result.scheme =
      SummaryString(summary, summary_path.string(), "scheme", false);
  result.status =
      SummaryString(summary, summary_path.string(), "status", false);
  result.trajectory = CsvTable::Read(directory / "trajectory.csv");
  result.dense = CsvTable::Read(directory / "dense.csv");
  result.trajectory.FiniteNumbers("t");
  result.dense.FiniteNumbers("t");
  result.errors = ReadOptional(directory / "errors.csv");
  result.replay = ReadOptional(directory / "replay.csv");
  result.rollout = ReadOptional(directory / "rollout.csv");
  result.refinement = ReadOptional(directory / "refinement.csv");
  LoadModelOf(&result);
  if (result.multibody != nullptr) {
    // Every position of the model must be in both tables.
    for (const std::string& column : PositionColumns(*result.multibody)) {
      result.dense.Numbers(column);
      result.trajectory.Numbers(column);
    }
  }
  return result;
}

}  // namespace workbench::plots
