#ifndef PLOTS_RESULT_DATA_H_
#define PLOTS_RESULT_DATA_H_

// A result folder written by `workbench solve` (and `workbench analyze`,
// mesh refinement), read for plotting:
//   summary.json     required: "model" (the task's model), "task",
//                    "task_file", "scheme", "status"
//   trajectory.csv   required: every knot and collocation point
//   dense.csv        required: the scheme's interpolant, dense in time
//   errors.csv       optional: collocation error per segment
//   replay.csv       optional: CVODE replay drift over time
//   rollout.csv      optional: open-loop rollout drift over time
//   refinement.csv   optional: one row per mesh-refinement pass
// The model is taken from the task file named in the summary when it still
// loads, else by the summary's model name; models that are not multibody
// trees (built-in functor models) have no stick figures.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workbench/io/csv_table.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/multibody_model.h"

namespace workbench::plots {

struct ResultData {
  std::filesystem::path directory;
  std::string model_name, task_name, task_file, scheme, status;
  CsvTable trajectory, dense;
  std::optional<CsvTable> errors, replay, rollout, refinement;
  // The model; `multibody` is null for models that are not trees or when
  // the model could not be loaded (see notes).
  std::shared_ptr<const DynamicsModel> model;
  const MultibodyModel* multibody = nullptr;
  // The final base x (m) when the task's final box fixes coordinate "x".
  std::optional<double> fixed_final_x;
  std::vector<std::string> notes;  // what was skipped and why
};

// True when `directory` holds a summary.json.
bool IsResultDirectory(const std::filesystem::path& directory);

// Reads a result folder. Throws InputError naming the file (and the key or
// column) for a missing directory or file, malformed JSON or CSV, a
// missing "t" column, or position columns that do not match the model.
ResultData LoadResult(const std::filesystem::path& directory);

}  // namespace workbench::plots

#endif  // PLOTS_RESULT_DATA_H_
