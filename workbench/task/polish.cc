#include "workbench/task/polish.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "workbench/contact/contact_strategy.h"
#include "workbench/io/csv_table.h"
#include "workbench/io/trajectory_file.h"
#include "workbench/model/multibody_model.h"

namespace workbench {

ContactSamples ContactSamplesOfTrajectory(
    const DynamicsModel& model, const CollocationTrajectory& trajectory) {
  // The samples as trajectory.csv holds them: the classification reads the
  // same columns `workbench analyze` reads.
  return ReadContactSamples(CsvTable::Parse(
      TrajectoryPointsCsv(model, trajectory), "solved trajectory"));
}

ModeScheduleOptions PolishModeOptions() {
  ModeScheduleOptions options;
  options.thresholds.gap = -std::numeric_limits<double>::infinity();
  return options;
}

TaskSpec ScheduledTask(const TaskSpec& task, const ContactSchedule& schedule,
                       const std::string& strategy) {
  const ContactStrategy* imposing = FindContactStrategy(strategy);
  if (imposing == nullptr || !imposing->imposes_schedule()) {
    throw std::invalid_argument("ScheduledTask: '" + strategy +
                                "' imposes no contact schedule");
  }
  TaskSpec scheduled = task;
  ContactOptions& contact = scheduled.transcription.contact;
  contact.strategy = strategy;
  contact.schedule = schedule;
  contact.gap_shift = false;
  contact.homotopy_value.reset();
  scheduled.homotopy = imposing->DefaultHomotopy();
  return scheduled;
}

void InsertKnot(double fraction, TaskMesh* mesh) {
  std::vector<double>& f = mesh->fractions;
  const auto next = std::upper_bound(f.begin(), f.end(), fraction);
  if (next == f.begin() || next == f.end()) {
    throw std::invalid_argument("InsertKnot: a fraction outside (0, 1)");
  }
  const auto segment = next - f.begin() - 1;
  f.insert(next, fraction);
  if (!mesh->degrees.empty()) {
    mesh->degrees.insert(mesh->degrees.begin() + segment,
                         mesh->degrees[segment]);
  }
}

Polish PolishTrajectory(
    const TaskSpec& task, const CollocationTrajectory& solved,
    const ModeScheduleOptions& options,
    const std::function<void(const SolveStage&)>& on_stage) {
  Polish polish;
  const ContactSamples samples =
      ContactSamplesOfTrajectory(*task.model, solved);
  ModeScheduleOptions read_options = options;
  read_options.force_at_next_gap = task.transcription.contact.gap_shift;
  polish.modes = BuildModeSchedule(samples, read_options);
  TaskMesh mesh = MeshOfTrajectory(solved);
  std::vector<double> reversal_knots;
  const double slip = read_options.thresholds.slip_speed;
  polish.schedule = SplitSlipReversals(
      SlideWhereTheEndsSlip(ScheduleFromModes(polish.modes, samples), samples,
                            mesh.fractions, slip),
      samples, mesh.fractions, slip, &reversal_knots);
  for (double fraction : reversal_knots) InsertKnot(fraction, &mesh);
  polish.task = ScheduledTask(task, polish.schedule);
  polish.solution = SolveTaskOnMesh(polish.task, mesh, MeshWarmStart(solved),
                                    HomotopyPlan::kAllSteps, on_stage);
  return polish;
}

Polish PolishWithSchedule(
    const TaskSpec& task, const CollocationTrajectory& solved,
    ContactSchedule schedule,
    const std::function<void(const SolveStage&)>& on_stage) {
  const MultibodyModel* multibody = task.model->multibody();
  for (const std::string& name : schedule.contacts) {
    if (multibody == nullptr || multibody->FindContact(name) < 0) {
      throw std::invalid_argument("expected contact points of model " +
                                  task.model->name() + ", got mode." + name);
    }
  }
  TaskMesh mesh = MeshOfTrajectory(solved);
  for (size_t b = 1; b + 1 < schedule.boundaries.size(); ++b) {
    double& boundary = schedule.boundaries[b];
    if (!(boundary > schedule.boundaries[b - 1] && boundary < 1.0)) {
      throw std::invalid_argument(
          "expected phase boundaries increasing inside (0, 1)");
    }
    const std::vector<double>& f = mesh.fractions;
    const auto next = std::lower_bound(f.begin(), f.end(), boundary);
    const double after = *next, before = *(next - 1);
    const double snap = kReversalSnap * (after - before);
    if (after - boundary <= snap) {
      boundary = after;
    } else if (boundary - before <= snap) {
      boundary = before;
    } else {
      InsertKnot(boundary, &mesh);
    }
    if (boundary <= schedule.boundaries[b - 1] || boundary >= 1.0) {
      throw std::invalid_argument(
          "expected phases longer than a twentieth of their segment, got "
          "a phase next to boundary " +
          std::to_string(b) + " emptied by moving it to a knot");
    }
  }
  Polish polish;
  polish.schedule = std::move(schedule);
  polish.task = ScheduledTask(task, polish.schedule);
  polish.solution = SolveTaskOnMesh(polish.task, mesh, MeshWarmStart(solved),
                                    HomotopyPlan::kAllSteps, on_stage);
  return polish;
}

}  // namespace workbench
