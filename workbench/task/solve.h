#ifndef WORKBENCH_TASK_SOLVE_H_
#define WORKBENCH_TASK_SOLVE_H_

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workbench/guess/physics_guess.h"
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
  // The row farthest outside its bounds at the returned point, for a stage
  // that did not converge; row -1 otherwise.
  Transcription::RowViolation worst_row;
  // For a converged stage whose elastic slack is above its target: the rows
  // carrying the largest shares of the slack's weight
  // (Transcription::SlackHoldingRows, at most three), where the contact
  // schedule or complementarity contradicts the motion; empty otherwise.
  std::vector<Transcription::RowViolation> slack_rows;
  // A strategy with an elastic slack ended its homotopy here, its
  // schedule extended as far as it may (four further weights), with the
  // slack above its target: converged
  // as an NLP, but the task's complementarity (or contact schedule) is not
  // met, so the solve counts as failed.
  bool target_missed = false;
  // The closing solve of an elastic homotopy: the slack fixed at its target
  // (ContactOptions::close_slack), warm-started from the step before, whose
  // weight `homotopy` repeats. One that failed leaves the solution at that
  // step, and the weight grows from there.
  bool closing = false;

  // The task's own objective (task units): Ipopt's, without the contact
  // strategy's penalty or slack terms.
  double TaskObjective() const {
    return result.objective - complementarity.objective_term;
  }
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
  // The last stage that converged (index into `stages`, -1 if none) and its
  // trajectory: what a failed homotopy step leaves usable.
  int converged_stage = -1;
  std::optional<CollocationTrajectory> converged_trajectory;
  // That stage's multipliers, mesh-free, with its homotopy value (null when
  // Ipopt returned none).
  std::shared_ptr<const MultiplierTracks> converged_multipliers;
  // The physics-first guess's report (guess method "physics").
  std::optional<PhysicsGuessReport> physics_guess;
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

// A mesh of the horizon for SolveTaskOnMesh: knot fractions t / T (from 0
// to 1, increasing, non-uniform allowed), one degree per segment (mixed
// degrees for Radau; 1 for the fixed schemes) and the scheme (empty = the
// task's).
struct TaskMesh {
  std::string scheme;
  std::vector<double> fractions;
  std::vector<int> degrees;
};

// The task's mesh as the trajectory has it: its scheme, knot fractions and
// degrees.
TaskMesh MeshOfTrajectory(const CollocationTrajectory& trajectory);

// The task's transcription options on `mesh`: its scheme (when set), knot
// fractions, degrees and knot count.
TranscriptionOptions OptionsOnMesh(const TaskSpec& task, const TaskMesh& mesh);

// Which steps of the task's complementarity homotopy a mesh solve runs.
//   kAllSteps: every value of task.homotopy in order (what a cold start
//     needs: the thesis tasks fail when solved at the last epsilon from a
//     linear guess).
//   kLastStep: only the last value. A warm start from a solution converged
//     at that value already satisfies the complementarity to it up to the
//     interpolation error of the new mesh, so the loose steps would only
//     undo it.
//   kLastStepThenAll: kLastStep; when that solve fails, every step again
//     from the same warm start (the fallback of mesh refinement).
//   kReentryThenAll: the steps from task.refine.reentry (one of the
//     homotopy's values) to the last, the first one primal-dual from the
//     warm start's multipliers; when they fail, every step again, primal
//     only. For contact tasks on a refined mesh: a point between a
//     touching and a lifted knot is far outside the last epsilon's
//     complementarity set, and a looser epsilon lets the solve choose its
//     contact state continuously (kLastStepThenAll without a re-entry
//     value).
//   kReentry: kReentryThenAll without the fallback (mesh refinement
//     retries a failed re-entry on a smaller mesh step first).
// Tasks without a homotopy (strict strategy, or no values) solve once.
enum class HomotopyPlan {
  kAllSteps,
  kLastStep,
  kLastStepThenAll,
  kReentryThenAll,
  kReentry
};

// `plan` without its fallback to the whole homotopy (kLastStepThenAll ->
// kLastStep, kReentryThenAll -> kReentry; the others as they are).
HomotopyPlan WithoutFallback(HomotopyPlan plan);

// A warm start for a solve on another mesh: the trajectory (primal point,
// through its interpolant) and, when known, the multipliers of the solve it
// came from in mesh-free form (Transcription::ExportMultipliers; a solve in
// this process, or a result's multipliers.csv).
struct MeshWarmStart {
  std::optional<CollocationTrajectory> trajectory;
  std::shared_ptr<const MultiplierTracks> multipliers;  // null: primal only
  // The strategy's shared slack (an elastic product bound, NLP units) at
  // the multipliers' stage; -1 when it has none. Pack cannot recover it
  // from the trajectory.
  double shared_slack = -1.0;

  MeshWarmStart() = default;
  // Primal only.
  MeshWarmStart(std::optional<CollocationTrajectory> primal)  // NOLINT
      : trajectory(std::move(primal)) {}
  // The last converged stage's trajectory and multipliers (the last
  // iterate, primal only, when no stage converged).
  static MeshWarmStart FromSolution(const TaskSolution& solution);
  bool has_multipliers() const { return multipliers != nullptr; }
};

// Solves the task once on `mesh` (the task's knot stages are not used),
// warm-started from `warm_start`, or from the task's guess (with its noise)
// when it has no trajectory, in which case the whole homotopy runs whatever
// `plan` says. Within one mesh, homotopy steps are warm-started primal and
// dual as in SolveTask. Across meshes the primal point carries over, and
// the multipliers too when `warm_start` has them and the first solve is at
// their homotopy value (kLastStep from a solve at the task's last value;
// the kLastStepThenAll fallback restarts primal-only, since the loose steps
// have other multipliers). `converged` is that of
// the last attempt: a failed kLastStep solve followed by a converged
// fallback counts as converged (both attempts are in `stages`). Never throws
// for solver failures; throws InputError for a mesh the transcription
// rejects.
TaskSolution SolveTaskOnMesh(
    const TaskSpec& task, const TaskMesh& mesh, const MeshWarmStart& warm_start,
    HomotopyPlan plan = HomotopyPlan::kLastStepThenAll,
    const std::function<void(const SolveStage&)>& on_stage = nullptr);

}  // namespace workbench

#endif  // WORKBENCH_TASK_SOLVE_H_
