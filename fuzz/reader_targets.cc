// The readers of model and task files, result files and pi expressions as
// fuzz targets (fuzz/fuzz_targets.h); the study reader is study_target.cc.

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "fuzz/fuzz_common.h"
#include "fuzz/fuzz_targets.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/pi_expression.h"
#include "workbench/io/trajectory_file.h"
#include "workbench/model/model_file.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/task.h"
#include "workbench/transcription/multiplier_tracks.h"

namespace workbench::fuzz {
namespace {

// The model of a shipped or built-in name, loaded once; nullptr otherwise.
std::shared_ptr<const DynamicsModel> ModelNamed(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const DynamicsModel>> models;
  const auto it = models.find(name);
  if (it != models.end()) return it->second;
  std::shared_ptr<const DynamicsModel> model = FindBuiltinModel(name);
  const std::vector<std::string> shipped = ShippedModelNames();
  if (model == nullptr &&
      std::find(shipped.begin(), shipped.end(), name) != shipped.end()) {
    model = std::make_shared<const MultibodyDynamics>(LoadModel(name));
  }
  if (model != nullptr) models[name] = model;  // unknown names stay uncached
  return model;
}

}  // namespace

void ReadModelToml(const std::string& input) {
  AcceptInputErrors([&] { ParseModel(input, "fuzz.toml"); });
}

void ReadTaskToml(const std::string& input) {
  AcceptInputErrors([&] { ParseTask(input, "fuzz.toml"); });
}

void ReadTrajectoryCsv(const std::string& input) {
  const size_t end_of_line = input.find('\n');
  if (end_of_line == std::string::npos) return;
  const std::string selector = input.substr(0, end_of_line);
  const size_t space = selector.find(' ');
  if (space == std::string::npos) return;
  const auto model = ModelNamed(selector.substr(0, space));
  const auto scheme = FindScheme(selector.substr(space + 1));
  if (model == nullptr || scheme == nullptr) return;
  AcceptInputErrors([&] {
    const CollocationTrajectory trajectory = ParseTrajectoryPoints(
        input.substr(end_of_line + 1), "trajectory.csv", *model, scheme);
    // What the analysis does first with a read trajectory: sample it.
    const double start = trajectory.start_time();
    const double end = trajectory.end_time();
    for (int i = 0; i <= 4; ++i) {
      const TrajectorySample sample =
          trajectory.Evaluate(start + (end - start) * i / 4);
      if (sample.x.size() != model->state_size()) {
        throw std::logic_error("trajectory state of the wrong size");
      }
    }
  });
}

void ReadMultipliersCsv(const std::string& input) {
  AcceptInputErrors([&] {
    const MultiplierTracks tracks =
        ParseMultiplierTracksCsv(input, "multipliers.csv");
    for (const auto& [key, entries] : tracks.tracks) {
      if (entries.empty()) continue;
      const int count = static_cast<int>(entries.front().values.size());
      if (tracks.At(key, 0.5, count).size() != count) {
        throw std::logic_error("multiplier track of the wrong width");
      }
    }
  });
}

void ReadSummaryJson(const std::string& input) {
  AcceptInputErrors([&] { ParseSolveSummary(input, "summary.json"); });
}

void ReadPiExpression(const std::string& input) {
  const std::optional<double> value = ParsePiExpression(input);
  if (value && !std::isfinite(*value)) {
    throw std::logic_error("ParsePiExpression returned a non-finite value");
  }
}

}  // namespace workbench::fuzz
