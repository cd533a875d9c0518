#include "workbench/task/polish.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "workbench/contact/contact_strategy.h"
#include "workbench/io/csv_table.h"
#include "workbench/io/trajectory_file.h"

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

TaskMesh MeshOfTrajectory(const CollocationTrajectory& trajectory) {
  TaskMesh mesh;
  mesh.scheme = trajectory.scheme().name();
  const std::vector<double>& t = trajectory.knot_times();
  for (double time : t) {
    mesh.fractions.push_back((time - t.front()) / (t.back() - t.front()));
  }
  mesh.fractions.front() = 0.0;
  mesh.fractions.back() = 1.0;
  mesh.degrees = trajectory.degrees();
  return mesh;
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
  polish.schedule = SplitSlipReversals(
      ScheduleFromModes(polish.modes, samples), samples, mesh.fractions,
      read_options.thresholds.slip_speed, &reversal_knots);
  for (double fraction : reversal_knots) InsertKnot(fraction, &mesh);
  polish.task = ScheduledTask(task, polish.schedule);
  polish.solution = SolveTaskOnMesh(polish.task, mesh, MeshWarmStart(solved),
                                    HomotopyPlan::kAllSteps, on_stage);
  return polish;
}

}  // namespace workbench
