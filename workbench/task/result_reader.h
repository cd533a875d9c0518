#ifndef WORKBENCH_TASK_RESULT_READER_H_
#define WORKBENCH_TASK_RESULT_READER_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/multiplier_tracks.h"
#include "workbench/transcription/trajectory.h"

namespace workbench {

// A result folder written by `workbench solve` (WriteSolution in solve.h),
// read back: the task (from the file summary.json names in "task_file"),
// its model, and the collocation trajectory of trajectory.csv with the
// scheme summary.json names in "scheme".
//
// trajectory.csv holds every point once, in time order (a knot shared by
// two segments appears as the start of the later one). Each segment's
// points are its rows plus the next segment's first row; its degree is the
// one whose scheme points (CollocationScheme::Points) match that count, and
// the rows' times must sit at the scheme's tau within 1e-9 of the segment
// length. The state derivative of a point is (v, a) from the v and a
// columns (mechanical models) or the xdot columns (first-order models), as
// written; u and lambda from their columns (lambda of every contact point,
// zero for disabled ones).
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
struct SolveSummary {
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
// for malformed JSON, a missing or unknown scheme, or a malformed stage.
SolveSummary ParseSolveSummary(const std::string& text,
                               const std::string& path);

// Parses trajectory.csv text (the layout above) for `model` and `scheme`;
// `path` names it in messages. Throws InputError for a missing column, a
// malformed or non-finite field, or rows that do not fit the scheme.
CollocationTrajectory ParseTrajectoryCsv(
    const std::string& text, const std::string& path,
    const DynamicsModel& model,
    std::shared_ptr<const CollocationScheme> scheme);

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

#endif  // WORKBENCH_TASK_RESULT_READER_H_
