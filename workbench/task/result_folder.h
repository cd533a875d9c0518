#ifndef WORKBENCH_TASK_RESULT_FOLDER_H_
#define WORKBENCH_TASK_RESULT_FOLDER_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/multiplier_tracks.h"
#include "workbench/transcription/trajectory.h"

namespace workbench {

// The result folder of a solve, writer and reader side by side:
// summary.json (task, scheme, status, stages), trajectory.csv and dense.csv
// (the trajectory schema of workbench/io/trajectory_file.h) and
// multipliers.csv (MultiplierTracksCsv).

// Writes DIR/trajectory.csv (every knot and collocation point), DIR/dense.csv
// (the scheme's interpolant at `samples_per_segment` per segment) and
// DIR/summary.json, each atomically, and DIR/multipliers.csv (the
// converged stage's multipliers, MultiplierTracksCsv; summary.json
// "multipliers_homotopy" is their epsilon or rho). Creates DIR. When the last
// stage failed after an earlier one converged, trajectory.csv and dense.csv
// hold that converged stage (summary.json: "result_stage") and the failed
// stage's last iterate goes to DIR/last_iterate/.
void WriteSolution(const TaskSpec& task, const TaskSolution& solution,
                   const std::string& directory, int samples_per_segment = 10);

// A result folder written by WriteSolution, read back: the task (from the
// file summary.json names in "task_file"), its model, and the collocation
// trajectory of trajectory.csv (ReadTrajectoryPoints) with the scheme
// summary.json names in "scheme".
struct SolveResult {
  std::string directory;
  TaskSpec task;  // model and perturbations as the task file gives them
  std::string scheme;
  std::string status;  // Ipopt status of the last stage
  bool converged = false;
  std::optional<CollocationTrajectory> trajectory;  // set on success
  // summary.json's "stages" (knots, homotopy, Ipopt status, iterations,
  // objective, max violation, complementarity, wall time, NLP size; the
  // other IpoptResult fields are not written) and "wall_time_s" [s].
  std::vector<SolveStage> stages;
  double wall_time = 0.0;
  // multipliers.csv with summary.json's "multipliers_homotopy", when the
  // result has them (null otherwise).
  std::shared_ptr<const MultiplierTracks> multipliers;
  // What the reader had to assume, one sentence each (e.g. the task file
  // moved and the model was loaded by name instead).
  std::vector<std::string> notes;
};

// summary.json's fields as ReadSolveResult uses them.
struct SummaryJson {
  std::string scheme;  // a known scheme name
  std::string status;
  bool converged = false;
  std::vector<SolveStage> stages;
  double wall_time = 0.0;                      // [s]
  std::optional<std::string> task_file;        // "task_file"
  std::optional<std::string> model;            // "model"
  std::string task;                            // "task", may be empty
  std::optional<double> multipliers_homotopy;  // "multipliers_homotopy"
};

// Parses summary.json text; `path` names it in messages. Throws InputError
// for malformed JSON, a missing or unknown scheme, or a malformed stage (a
// count that is not an integer in [0, INT_MAX], a non-boolean converged).
SummaryJson ParseSolveSummary(const std::string& text, const std::string& path);

// Reads DIR/summary.json, DIR/trajectory.csv and, when present,
// DIR/multipliers.csv. `task_file`, if not empty,
// replaces summary.json's "task_file". When the task file named there no
// longer exists, the model named in summary.json ("model") is loaded by name
// and a note says so (the task's perturbations are then unknown). Throws
// InputError (one line naming the file, line or key and what was expected)
// for a missing directory or file, malformed JSON or CSV, a non-finite
// number, an unknown scheme or model, or rows that do not fit the scheme.
SolveResult ReadSolveResult(const std::string& directory,
                            const std::string& task_file = "");

}  // namespace workbench

#endif  // WORKBENCH_TASK_RESULT_FOLDER_H_
