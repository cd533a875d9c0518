#ifndef WORKBENCH_TASK_POLISH_H_
#define WORKBENCH_TASK_POLISH_H_

// Mode-scheduled polish of a contact-implicit solution (DIRCON-style:
// Posa, Kuindersma, Tedrake, ICRA 2016): the contact modes of the solved
// trajectory (contact/mode_schedule.h), as phases on its mesh
// (contact/contact_schedule.h), imposed by the "scheduled" strategy instead
// of the complementarity pairs, and the task solved again on the same mesh
// from the solution. The polished NLP is smooth inside every phase, so
// mesh refinement of it converges at the scheme's order; refined meshes
// keep the phase boundaries as knots.

#include <functional>
#include <string>

#include "workbench/contact/contact_schedule.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/contact/mode_schedule.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/trajectory.h"

namespace workbench {

// The contact samples of a solved trajectory of `model`, read as
// `workbench analyze` reads them from trajectory.csv (its phases.csv is
// BuildModeSchedule of them).
ContactSamples ContactSamplesOfTrajectory(
    const DynamicsModel& model, const CollocationTrajectory& trajectory);

// The classification a polish reads modes with: by the normal force alone
// (lambda_perp >= 1 N is in contact; mode_schedule.h's default thresholds
// otherwise). A point on the floor without force (a foot grazing the floor
// at speed, as contact-implicit walker plans do) is in flight, whose rows
// (phi >= 0, no force) allow it; read as in contact it would be sticking
// or sliding on the cone's edge, which its motion contradicts.
ModeScheduleOptions PolishModeOptions();

// `task` with `schedule` imposed by `strategy` (one that imposes a
// schedule: "scheduled_elastic", the polish's, or the exact "scheduled";
// std::invalid_argument otherwise), each force paired with the gap at its
// own point, and the strategy's own homotopy (the elastic mode slack's
// weights; none for the exact one).
TaskSpec ScheduledTask(
    const TaskSpec& task, const ContactSchedule& schedule,
    const std::string& strategy = kScheduledElasticStrategyName);

// `mesh` with a knot at `fraction` (t / T, strictly inside the horizon):
// the segment it falls in splits into two of its degree. Throws
// std::invalid_argument for a fraction outside (0, 1).
void InsertKnot(double fraction, TaskMesh* mesh);

// ScheduledTask(task, schedule of `solved`) solved on `solved`'s mesh,
// warm-started from it (primal). A point read as sticking where the
// horizon's first or last state slips slides over that segment
// (SlideWhereTheEndsSlip); a slide that reverses inside a phase is split at
// the reversal (SplitSlipReversals), the mesh gaining a knot there when
// the reversal is not at one. The modes are read with `options`, and
// with ModeScheduleOptions::force_at_next_gap when `task` pairs each force
// with the next point's gap (ContactOptions::gap_shift), so a point touches
// down where its gap closes. Never throws for solver failures.
struct Polish {
  ModeSchedule modes;
  ContactSchedule schedule;
  TaskSpec task;  // the scheduled task
  TaskSolution solution;
};
Polish PolishTrajectory(
    const TaskSpec& task, const CollocationTrajectory& solved,
    const ModeScheduleOptions& options,
    const std::function<void(const SolveStage&)>& on_stage = nullptr);

// PolishTrajectory with `schedule` imposed as given (a user's schedule.csv,
// ScheduleFromCsv) instead of one read from `solved`. Its contacts must be
// contact points of the task's model (every enabled one; the scheduled
// task says which is missing). A boundary within kReversalSnap of a
// segment's length of a knot of `solved`'s mesh moves to that knot; any
// other becomes a knot. `modes` stays empty. Throws std::invalid_argument
// for a contact the model lacks, interior boundaries not increasing inside
// (0, 1), or a phase that snapping would empty; never for solver failures.
Polish PolishWithSchedule(
    const TaskSpec& task, const CollocationTrajectory& solved,
    ContactSchedule schedule,
    const std::function<void(const SolveStage&)>& on_stage = nullptr);

}  // namespace workbench

#endif  // WORKBENCH_TASK_POLISH_H_
