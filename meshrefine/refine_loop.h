#ifndef MESHREFINE_REFINE_LOOP_H_
#define MESHREFINE_REFINE_LOOP_H_

// The error-driven refinement loop (thesis §6.2.2.3; Betts 2010 §4.7.4):
//
//   pass 0: SolveTask (the task's knot stages and homotopy, as `solve`),
//     or a caller's solve (RefineCallbacks::solve_initial; `workbench
//     refine --warm-start DIR` solves the task's mesh from a result);
//   pass 1 with `polish`: pass 0's contact modes imposed as a schedule
//     (task/polish.h), solved on pass 0's mesh from its solution; later
//     passes refine that scheduled task;
//   pass n: measure e_k per segment (refinement_strategy.h; with a replay
//     goal, replay_goal.h) on the last converged pass; stop when
//     max_k e_k <= tol (and the replay holds); else the strategy's next
//     mesh, solved by SolveTaskOnMesh warm-started from that pass's
//     interpolant and its multipliers carried to the new mesh
//     (Transcription::TransferMultipliers; primal only when the pass has
//     none, e.g. a result read without multipliers.csv, or with
//     transfer_multipliers = false); a pass's mesh is t / T of its solved
//     knot times, so a pass read back from its files refines as it does in
//     memory; the
//     homotopy goes straight to its last value and runs in full, primal
//     only, when that fails (HomotopyPlan::kLastStepThenAll);
//
// until the tolerance is met or a budget ends it: passes (the first solve
// counts as one), knots (a proposed mesh larger than max_knots is not
// solved), wall time (checked before each solve).
//
// Failures: a pass whose solve does not converge is recorded (status,
// iterations). With retry_failed_passes (the default) the loop retries it
// from the last converged pass with at most half the knots it added, the
// refined passes that could still be retried solving only their re-entry
// (HomotopyPlan::kReentry / kLastStep); a one-knot step keeps the fallback
// to the full homotopy from the same warm start (for tasks with one),
// which finds another motion. A failure that cannot be retried ends the
// loop; the result is the most accurate converged pass, whose solution is
// kept. A task without a homotopy has no other fallback, since re-solving
// the same NLP from the same point would repeat the failure.
//
// Every pass records its mesh (knots, segments, degree distribution), NLP
// size, max relative eta, max eta per state row (in the row's unit), the
// max drift of a prescribed-force CVODE replay (integrators/replay.h, per
// row, in the row's unit), Ipopt iterations and status, and wall time.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "workbench/contact/mode_schedule.h"
#include "workbench/integrators/collocation_error.h"
#include "workbench/meshrefine/refinement_strategy.h"
#include "workbench/task/polish.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench::meshrefine {

struct RefineOptions {
  std::string strategy = "hp";  // RefinementStrategyNames() (task.h)
  StrategySettings settings;    // tol, caps, merge
  int max_passes = 8;           // >= 1, the first solve included
  int max_knots = 2000;         // >= 2
  double max_wall_time = 0.0;   // s, 0 = no limit
  bool replay = true;           // measure the replay drift of each pass
  HomotopyPlan homotopy = HomotopyPlan::kLastStepThenAll;
  // Start each refined pass primal-dual (false: primal only).
  bool transfer_multipliers = true;
  // A refined pass that does not converge is retried from the last
  // converged pass with at most half the knots it added (B4's budget, kept
  // for the passes after), until a retry converges or adds one knot; a
  // refined contact problem closer to the solved one re-enters more
  // easily. Passes that could still be retried skip the fallback to the
  // whole homotopy. Retries count as passes. Not for the polish pass.
  bool retry_failed_passes = true;
  // Pass 1 polishes pass 0 (task/polish.h): its contact modes imposed as
  // a schedule on its mesh; later passes refine the scheduled task, whose
  // phase boundaries stay knots. Contact tasks only.
  bool polish = false;
  // The polish's mode classification (task/polish.h: by force alone).
  ModeScheduleOptions modes = PolishModeOptions();
  // A schedule the polish imposes instead of reading one
  // (PolishWithSchedule: a user's schedule.csv), boundaries as fractions of
  // the horizon; none reads pass 0's modes.
  std::optional<ContactSchedule> schedule;
  // The file `schedule` came from, named when it cannot be imposed on pass
  // 0's mesh (a phase emptied by moving its boundary to a knot).
  std::string schedule_source;
  integrators::CollocationErrorOptions errors;  // perturbations: the task's
  // Bounds on eta per state unit (m, rad, m/s, rad/s: one for each unit of
  // the model's state rows). Set, they replace the relative goal: then
  //   e_k = max_i eta_k,i / bound(unit of row i),
  // dimensionless, and the goal is max_k e_k <= 1 (the strategies see tol =
  // 1; refinement_strategy.h's rules only use e_k / tol). Empty: e_k is the
  // max relative eta and the goal is settings.tol.
  std::map<std::string, double> absolute_tolerance;
  // Replay goal (replay_goal.h), s; 0 = none. Set, the whole-horizon
  // replay must also stay within 1 cm / 1 degree of the plan for this long
  // from its start: while a pass's replay does not,
  //   e_k = max(e_k / tol, max_i eta_k,i / b_k,i),   b of R1-R2,
  // with the replay's growth rate measured on the pass, and the strategies
  // see tol = 1; once it does, e_k = e_k / tol. Needs `replay`.
  double replay_horizon = 0.0;

  // The task's [refine] settings (tol, strategy, passes, knots, max
  // degree, re-entry, retry), N_min = the task's Radau degree.
  static RefineOptions FromTask(const TaskSpec& task);
  bool IsValid(std::string* why) const;
};

enum class RefineStop {
  kTolerance,      // max_k e_k <= tol (or every eta within its bound)
  kMaxPasses,      // pass budget used up
  kMaxKnots,       // the next mesh would exceed max_knots
  kMaxWallTime,    // time budget used up
  kSolverFailure,  // a pass did not converge (its fallback included)
  kNoProgress,     // the strategy returned the same mesh, or every segment
                   // is within its replay bound while the replay is not
  kErrorFailure,   // eta could not be evaluated (non-finite)
};
const char* RefineStopName(RefineStop stop);

struct RefinePass {
  int pass = 0;
  std::string strategy;    // "initial" for pass 0
  std::string refinement;  // how this mesh came from the last one
  RefinableMesh mesh;
  int variables = 0, constraints = 0;
  // Measured on converged passes only (NaN / empty otherwise).
  double max_relative_eta = std::numeric_limits<double>::quiet_NaN();
  // max_k e_k: the max relative eta, or with absolute bounds the largest
  // eta / bound (RefineOptions::absolute_tolerance).
  double max_error = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> segment_error;  // e_k per segment
  Eigen::VectorXd max_eta;            // per state row, the row's unit
  Eigen::VectorXd max_relative_eta_per_row;
  Eigen::VectorXd max_replay_drift;  // per state row; empty if not run
  // How long the whole-horizon replay stays within 1 cm / 1 degree of the
  // plan (s from its start; the replayed span when it never leaves) and the
  // growth rate of its errors (1/s, integrators::MeasureReplayGrowth);
  // measured with a replay goal only, NaN otherwise.
  double replay_hold = std::numeric_limits<double>::quiet_NaN();
  double replay_growth = std::numeric_limits<double>::quiet_NaN();
  std::string replay_status;  // "ok", CVODE's message, or "off"
  int iterations = 0;         // Ipopt, every stage of the pass
  std::string status;         // Ipopt status of the pass's last stage
  bool converged = false;
  // The last stage's task objective, in the task's units (without the
  // contact strategy's penalty or slack terms).
  double objective = 0.0;
  double cpu_time = 0.0;   // s: Ipopt's process CPU time, every stage
  double wall_time = 0.0;  // s: solve, error and replay

  // "3:10 4:2": degree:count over the segments, by degree.
  std::string DegreeDistribution() const;
};

struct RefineResult {
  std::vector<RefinePass> passes;
  // The converged pass with the lowest max_k e_k (BestPass: index
  // into passes, -1 when none) and its solution: on a contact task each
  // refined mesh is a new complementarity problem, and a later pass may
  // find a less accurate motion than an earlier one.
  int best_pass = -1;
  TaskSolution best;
  RefineStop stop = RefineStop::kSolverFailure;
  std::string stop_detail;  // one line: why the loop ended
  bool reached_tolerance() const { return stop == RefineStop::kTolerance; }
  double wall_time = 0.0;  // s
};

// Hooks of the loop. The solvers default to SolveTask and SolveTaskOnMesh
// (tests replace them to provoke failures). `on_pass` runs after every
// pass with the pass, its solution and every pass so far (result files).
struct RefineCallbacks {
  std::function<TaskSolution(const TaskSpec&)> solve_initial;
  std::function<TaskSolution(const TaskSpec&, const TaskMesh&,
                             const MeshWarmStart&, HomotopyPlan)>
      solve_on_mesh;
  std::function<void(const RefinePass&, const TaskSolution&,
                     const std::vector<RefinePass>&)>
      on_pass;
  std::function<void(const SolveStage&)> on_stage;
};

// The converged pass of `passes` with the lowest max_k e_k (max_error),
// the later one on a tie (index, -1 when none converged).
int BestPass(const std::vector<RefinePass>& passes);

// The loop's stop rule after converged pass `record`, `elapsed` s into
// the run: true, with result's stop and its one-line detail set, when
// eta is non-finite (kErrorFailure), max_k e_k meets the goal and a
// replay goal's replay holds (kTolerance), max_k e_k meets it while the
// replay does not (kNoProgress: the error model asks for nothing more),
// or the pass or time budget is spent (kMaxPasses, kMaxWallTime).
bool EndsAfterPass(const RefinePass& record, const RefineOptions& options,
                   double elapsed, RefineResult* result);

// Throws InputError naming the task file and its [refine] key for options
// the loop cannot run: IsValid's checks, absolute bounds in units the
// model's state does not have, a replay goal longer than the task's
// horizon (a free horizon's longest, when bounded). RefineTask checks
// first; a caller that prints before it runs checks here.
void CheckRefineOptions(const TaskSpec& task, const RefineOptions& options);

// Runs the loop. Never throws for solver failures; throws InputError for
// invalid options or a mesh the transcription rejects.
RefineResult RefineTask(const TaskSpec& task, const RefineOptions& options,
                        const RefineCallbacks& callbacks = {});

// The mesh, degrees and scheme of a solved transcription.
RefinableMesh MeshOf(const Transcription& transcription);

// refinement.csv, one row per pass: pass, strategy, scheme, knots,
// segments, variables, degrees, refinement, max_relative_eta [-],
// max_error [-] (max_k e_k; the max relative eta again without absolute
// bounds or a replay goal), then per
// eta unit U of the model's state rows (in row order) max_eta.U [U] and
// max_replay_drift.U [U] (max over the rows of that unit; "/" in U is
// written "_per_" in the name), replay_status, replay_hold [s],
// replay_growth [1/s] (nan without a replay goal), iterations,
// status, converged, objective, cpu_time [s], wall_time [s].
std::string RefinementCsv(const DynamicsModel& model,
                          const std::vector<RefinePass>& passes);

// The output of `workbench refine` after each pass, into `directory`:
// refinement.csv (atomically, every pass); for the best pass so far
// (BestPass of `passes`) its result (WriteSolution: trajectory.csv,
// dense.csv, summary.json), replacing the previous best's; for a converged
// pass less accurate than an earlier one its result in pass_<n>/ (a
// --from to go on from it); for a failed pass its last iterate in
// failed_pass_<n>/. The directory's own result is always the best pass.
void WriteRefinePass(const TaskSpec& task, const std::string& directory,
                     const RefinePass& pass, const TaskSolution& solution,
                     const std::vector<RefinePass>& passes);

}  // namespace workbench::meshrefine

#endif  // MESHREFINE_REFINE_LOOP_H_
