#ifndef WORKBENCH_SOLVER_SOLVER_H_
#define WORKBENCH_SOLVER_SOLVER_H_

// The library's entry point, in the style of ceres::Solve:
//
//   workbench::TaskSpec task = workbench::LoadTask("pendulum_swing_up");
//   workbench::SolveOptions options;
//   workbench::SolveSummary summary;
//   workbench::Solve(task, options, &summary);
//   std::cout << summary.FullReport();
//
// A task comes from a task file (LoadTask, workbench/task/task.h) or is
// built in C++ around any DynamicsModel, e.g. a templated functor wrapped by
// MakeFunctorModel (workbench/model/dynamics_model.h) and TaskForModel
// below; nothing of the workbench's sources changes for a new model.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workbench/analysis/trajectory_analysis.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/trajectory.h"

namespace workbench {

struct SolveOptions {
  std::string scheme;      // collocation scheme; empty: the task's
  std::vector<int> knots;  // knot counts of the stages; empty: the task's
  // Measure the solution with AnalyzeTrajectory (eta, replay; no rollout).
  bool analyze = true;
  // A result folder to write (WriteSolution, workbench/task/result_folder.h:
  // trajectory.csv, dense.csv, summary.json); empty: nothing written.
  std::string output_directory;

  // True when every setting can be used; otherwise `why` says which is not.
  bool IsValid(std::string* why) const;
};

struct SolveSummary {
  std::string task, model, scheme;
  std::string status;  // Ipopt status of the last stage ("" before Solve)
  bool converged = false;
  int iterations = 0;                 // all stages
  double objective = 0.0;             // last stage, task units
  double constraint_violation = 0.0;  // last stage, max |c| and bounds
  double wall_time = 0.0;             // s, all stages
  std::vector<SolveStage> stages;
  std::optional<CollocationTrajectory> trajectory;  // the usable result
  std::optional<AnalysisReport> analysis;           // when options.analyze
  // Largest eta per state row over the segments (row units), when analyzed.
  Eigen::VectorXd max_eta;
  std::vector<std::string> state_names, eta_units;
  std::string error;  // why Solve could not start (bad options or task)

  // One line: task, scheme, status, iterations, objective, time.
  std::string BriefReport() const;
  // BriefReport, one line per stage, and the largest eta per state row.
  std::string FullReport() const;
};

// Solves `task` as `workbench solve` does (SolveTask: stages, homotopy,
// warm starts) and fills `summary`. Never throws: bad options or a bad task
// leave summary->error set and summary->converged false.
void Solve(const TaskSpec& task, const SolveOptions& options,
           SolveSummary* summary);

// A task of `model` moving from the fixed state `initial` to the fixed
// state `final_state` in `duration` seconds on `knots` knots, minimizing
// the integral of u^T u, from a linear guess, without contacts' homotopy.
// Any field of the returned task may be changed before Solve.
TaskSpec TaskForModel(const std::string& name,
                      std::shared_ptr<const DynamicsModel> model,
                      double duration, int knots,
                      const Eigen::VectorXd& initial,
                      const Eigen::VectorXd& final_state);

}  // namespace workbench

#endif  // WORKBENCH_SOLVER_SOLVER_H_
