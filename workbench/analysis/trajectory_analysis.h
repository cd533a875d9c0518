#ifndef WORKBENCH_ANALYSIS_TRAJECTORY_ANALYSIS_H_
#define WORKBENCH_ANALYSIS_TRAJECTORY_ANALYSIS_H_

// The accuracy of a solved plan, one entry point for the `analyze` and
// `refine` commands and the study runner:
//   eta     the dynamics error between the points, per segment and state
//           row (thesis eqs. 4.5.7-4.5.8, integrators/collocation_error.h);
//   replay  CVODE with the plan's controls and contact forces prescribed,
//           over the whole horizon and restarted at every knot (the local
//           defect; integrators/replay.h);
//   rollout the plan's controls open loop on a compliant ground
//           (integrators/rollout.h; multibody models only).
// Its files: errors.csv (one row per segment), replay.csv and rollout.csv
// (drift per state row over time), each atomically written.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "workbench/integrators/collocation_error.h"
#include "workbench/integrators/replay.h"
#include "workbench/integrators/rollout.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/transcription/trajectory.h"

namespace workbench {

struct AnalysisOptions {
  integrators::CollocationErrorOptions errors;
  integrators::ReplayOptions replay;
  integrators::RolloutOptions rollout;
  bool whole_replay = true;  // replay over the whole horizon
  // With the whole replay: a second one from the start state + 1e-6, for
  // the replay's growth rate (AnalysisReport::replay_growth).
  bool replay_growth = false;
  bool segment_replay = true;   // replay restarted at every knot
  bool rollout_enabled = true;  // multibody models only

  // The task's external pushes, for all three measures.
  void SetPerturbations(const std::vector<Perturbation>& perturbations);
};

struct AnalysisReport {
  std::vector<integrators::SegmentError> errors;  // one per segment
  std::optional<integrators::ReplayResult> replay;
  // With the whole-horizon replay and AnalysisOptions::replay_growth: how
  // fast its dynamics amplify an error of 1e-6 in the start state
  // (integrators::MeasureReplayGrowth).
  std::optional<integrators::ReplayGrowth> replay_growth;
  std::vector<integrators::SegmentDefect> defects;  // empty when not run
  std::optional<integrators::RolloutResult> rollout;

  // The replay reached the end (when run) and the rollout (when run) did
  // not stop before it diverged: `workbench analyze` exits 0, else 3.
  bool ok() const;
};

// Runs the measures `options` enables. Throws std::invalid_argument when
// the trajectory does not fit the model (as the integrators do).
AnalysisReport AnalyzeTrajectory(const DynamicsModel& model,
                                 const CollocationTrajectory& trajectory,
                                 const AnalysisOptions& options);

// errors.csv text: per segment t_start, t_end [s], eta, relative_eta,
// max_residual, replay_drift and segment_defect of every state row, and
// quadrature_converged. Needs both replays of `report`.
std::string ErrorsCsv(const DynamicsModel& model, const AnalysisReport& report);

// replay.csv / rollout.csv text: t [s] and drift.<state> [unit].
std::string DriftCsv(const DynamicsModel& model,
                     const std::vector<double>& times,
                     const std::vector<Eigen::VectorXd>& drift);

// Writes errors.csv and replay.csv (both replays run) and rollout.csv (when
// the rollout ran) into `directory`; returns the paths written.
std::vector<std::string> WriteAnalysisFiles(
    const DynamicsModel& model, const AnalysisReport& report,
    const std::filesystem::path& directory);

}  // namespace workbench

#endif  // WORKBENCH_ANALYSIS_TRAJECTORY_ANALYSIS_H_
