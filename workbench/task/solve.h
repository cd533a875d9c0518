#ifndef WORKBENCH_TASK_SOLVE_H_
#define WORKBENCH_TASK_SOLVE_H_

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workbench/nlp/ipopt_solver.h"
#include "workbench/task/task.h"
#include "workbench/transcription/trajectory.h"
#include "workbench/transcription/transcription.h"

namespace workbench {

// One Ipopt solve of a task: a mesh of `knots` knots, and for the relaxed
// or penalty strategies one step of the homotopy.
struct SolveStage {
  int knots = 0;
  double homotopy = 0.0;  // epsilon (relaxed) or rho (penalty); 0 if none
  IpoptResult result;
  Transcription::ComplementarityReport complementarity;
  int variables = 0;
  int constraints = 0;
};

struct TaskSolution {
  std::vector<SolveStage> stages;
  // The last stage's transcription, NLP vector and trajectory (also when it
  // failed: the last iterate).
  std::shared_ptr<const Transcription> transcription;
  Eigen::VectorXd z;
  std::optional<CollocationTrajectory> trajectory;
  bool converged = false;  // every stage optimal or acceptable
  double wall_time = 0.0;  // s, all stages
};

// The first guess of a task (GuessSpec) as a sampler over t / T.
Transcription::Sampler MakeGuess(const TaskSpec& task);

// Solves the task's stages in order, each warm-started from the previous
// solution's interpolant. Never throws for solver failures (they end the
// sequence with converged = false); throws InputError for bad settings.
// `on_stage`, if set, is called after each stage (progress reports).
TaskSolution SolveTask(
    const TaskSpec& task,
    const std::function<void(const SolveStage&)>& on_stage = nullptr);

// Writes DIR/trajectory.csv (every knot and collocation point), DIR/dense.csv
// (the scheme's interpolant at `samples_per_segment` per segment) and
// DIR/summary.json, each atomically. Creates DIR.
void WriteSolution(const TaskSpec& task, const TaskSolution& solution,
                   const std::string& directory, int samples_per_segment = 10);

}  // namespace workbench

#endif  // WORKBENCH_TASK_SOLVE_H_
