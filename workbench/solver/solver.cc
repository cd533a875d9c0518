#include "workbench/solver/solver.h"

#include <algorithm>
#include <cstdio>
#include <exception>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/task/result_folder.h"

namespace workbench {
namespace {

std::string Printf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// The task with the options' scheme and knots.
TaskSpec WithOverrides(const TaskSpec& task, const SolveOptions& options) {
  TaskSpec solved = task;
  if (!options.scheme.empty()) solved.transcription.scheme = options.scheme;
  if (!options.knots.empty()) solved.knots = options.knots;
  return solved;
}

void Summarize(const TaskSpec& task, const TaskSolution& solution,
               SolveSummary* summary) {
  summary->stages = solution.stages;
  summary->converged = solution.converged;
  summary->wall_time = solution.wall_time;
  summary->iterations = 0;
  for (const SolveStage& stage : solution.stages) {
    summary->iterations += stage.result.iterations;
  }
  if (!solution.stages.empty()) {
    const IpoptResult& last = solution.stages.back().result;
    summary->status = last.status;
    summary->objective = last.objective;
    summary->constraint_violation = last.constraint_violation;
  }
  summary->trajectory = solution.converged || !solution.converged_trajectory
                            ? solution.trajectory
                            : solution.converged_trajectory;
  summary->scheme = solution.transcription != nullptr
                        ? solution.transcription->scheme().name()
                        : task.transcription.scheme;
}

void Analyze(const TaskSpec& task, SolveSummary* summary) {
  const DynamicsModel& model = *task.model;
  AnalysisOptions options;
  options.segment_replay = false;
  options.rollout_enabled = false;
  options.SetPerturbations(task.transcription.perturbations);
  summary->analysis = AnalyzeTrajectory(model, *summary->trajectory, options);
  summary->max_eta = Eigen::VectorXd::Zero(model.state_size());
  for (const integrators::SegmentError& e : summary->analysis->errors) {
    summary->max_eta = summary->max_eta.cwiseMax(e.eta);
  }
  summary->state_names = model.StateNames();
  summary->eta_units = integrators::EtaUnits(model);
}

}  // namespace

bool SolveOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!scheme.empty() && FindScheme(scheme) == nullptr) {
    return fail("scheme: expected a registered scheme, got '" + scheme + "'");
  }
  if (std::any_of(knots.begin(), knots.end(), [](int k) { return k < 2; })) {
    return fail("knots: expected every knot count >= 2");
  }
  return true;
}

void Solve(const TaskSpec& task, const SolveOptions& options,
           SolveSummary* summary) {
  *summary = SolveSummary();
  summary->task = task.name;
  summary->model = task.model != nullptr ? task.model->name() : "";
  std::string why;
  if (!options.IsValid(&why)) {
    summary->error = "SolveOptions: " + why;
    return;
  }
  if (task.model == nullptr) {
    summary->error = "task '" + task.name + "': expected a model";
    return;
  }
  const TaskSpec solved = WithOverrides(task, options);
  try {
    const TaskSolution solution = SolveTask(solved);
    Summarize(solved, solution, summary);
    if (options.analyze && summary->trajectory.has_value()) {
      Analyze(solved, summary);
    }
    if (!options.output_directory.empty()) {
      WriteSolution(solved, solution, options.output_directory);
    }
  } catch (const std::exception& e) {
    summary->error = e.what();
    summary->converged = false;
  }
}

std::string SolveSummary::BriefReport() const {
  if (!error.empty()) return "workbench: " + error;
  return task + " (" + model + ", " + scheme + "): " + status + ", " +
         std::to_string(iterations) + " iterations, objective " +
         Printf("%.6g", objective) + ", " + Printf("%.3g s", wall_time);
}

std::string SolveSummary::FullReport() const {
  std::string text = BriefReport() + "\n";
  for (size_t s = 0; s < stages.size(); ++s) {
    const SolveStage& st = stages[s];
    text += "  stage " + std::to_string(s) + ": " + std::to_string(st.knots) +
            " knots, homotopy " + Printf("%.3g", st.homotopy) + ", " +
            st.result.status + ", " + std::to_string(st.result.iterations) +
            " iterations, objective " + Printf("%.6g", st.result.objective) +
            ", max violation " +
            Printf("%.3g", st.result.constraint_violation) + "\n";
  }
  for (int i = 0; i < max_eta.size(); ++i) {
    text += "  max eta " + state_names[i] + ": " + Printf("%.3g", max_eta[i]) +
            " " + eta_units[i] + "\n";
  }
  return text;
}

TaskSpec TaskForModel(const std::string& name,
                      std::shared_ptr<const DynamicsModel> model,
                      double duration, int knots,
                      const Eigen::VectorXd& initial,
                      const Eigen::VectorXd& final_state) {
  TaskSpec task;
  task.name = name;
  task.model_name = model->name();
  task.model = std::move(model);
  task.knots = {knots};
  task.initial = {initial, initial, initial};
  task.final = {final_state, final_state, final_state};
  TranscriptionOptions& tr = task.transcription;
  tr.scheme = "hermite_simpson";
  tr.duration = duration;
  tr.knots = knots;
  tr.objective.force_weight = 0.0;
  tr.initial_lower = tr.initial_upper = initial;
  tr.final_lower = tr.final_upper = final_state;
  return task;
}

}  // namespace workbench
