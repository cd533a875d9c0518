#include "workbench/analysis/trajectory_analysis.h"

#include "workbench/common/file_output.h"

namespace workbench {

void AnalysisOptions::SetPerturbations(
    const std::vector<Perturbation>& perturbations) {
  errors.perturbations = perturbations;
  replay.perturbations = perturbations;
  rollout.perturbations = perturbations;
}

bool AnalysisReport::ok() const {
  const bool replay_ok = !replay.has_value() || replay->ok();
  const bool rollout_failed =
      rollout.has_value() && !rollout->ok() && !rollout->divergence.crossed();
  return replay_ok && !rollout_failed;
}

AnalysisReport AnalyzeTrajectory(const DynamicsModel& model,
                                 const CollocationTrajectory& trajectory,
                                 const AnalysisOptions& options) {
  AnalysisReport report;
  report.errors =
      integrators::ComputeCollocationErrors(model, trajectory, options.errors);
  if (options.whole_replay) {
    report.replay =
        integrators::ReplayPrescribedForces(model, trajectory, options.replay);
    if (options.replay_growth) {
      report.replay_growth = integrators::MeasureReplayGrowth(
          model, trajectory, *report.replay, options.replay);
    }
  }
  if (options.segment_replay) {
    report.defects =
        integrators::ReplaySegments(model, trajectory, options.replay);
  }
  if (options.rollout_enabled && model.multibody() != nullptr) {
    report.rollout = integrators::RolloutOnCompliantGround(model, trajectory,
                                                           options.rollout);
  }
  return report;
}

std::string ErrorsCsv(const DynamicsModel& model,
                      const AnalysisReport& report) {
  const std::vector<std::string> names = model.StateNames();
  const std::vector<std::string> units = model.StateUnits();
  const std::vector<std::string> eps_units = integrators::ResidualUnits(model);
  std::vector<std::string> header = {"segment", "t_start [s]", "t_end [s]"};
  auto add = [&](const std::string& prefix, const std::vector<std::string>& u) {
    for (size_t i = 0; i < names.size(); ++i) {
      header.push_back(prefix + names[i] + " [" + u[i] + "]");
    }
  };
  add("eta.", units);
  add("relative_eta.", std::vector<std::string>(names.size(), "-"));
  add("max_residual.", eps_units);
  add("replay_drift.", units);
  add("segment_defect.", units);
  header.emplace_back("quadrature_converged");
  std::string text = CsvLine(header);
  const int nx = model.state_size();
  for (size_t s = 0; s < report.errors.size(); ++s) {
    const integrators::SegmentError& e = report.errors[s];
    std::vector<std::string> row = {std::to_string(e.segment),
                                    FormatCsvNumber(e.t_start),
                                    FormatCsvNumber(e.t_end)};
    auto append = [&](const Eigen::VectorXd& v) {
      for (int i = 0; i < nx; ++i) row.push_back(FormatCsvNumber(v[i]));
    };
    append(e.eta);
    append(e.relative_eta);
    append(e.max_residual);
    append(report.replay->segment_max_drift.row(s).transpose());
    append(report.defects[s].max_drift);
    row.push_back(e.quadrature_converged ? "true" : "false");
    text += CsvLine(row);
  }
  return text;
}

std::string DriftCsv(const DynamicsModel& model,
                     const std::vector<double>& times,
                     const std::vector<Eigen::VectorXd>& drift) {
  const std::vector<std::string> names = model.StateNames();
  const std::vector<std::string> units = model.StateUnits();
  std::vector<std::string> header = {"t [s]"};
  for (size_t i = 0; i < names.size(); ++i) {
    header.push_back("drift." + names[i] + " [" + units[i] + "]");
  }
  std::string text = CsvLine(header);
  for (size_t k = 0; k < times.size(); ++k) {
    std::vector<std::string> row = {FormatCsvNumber(times[k])};
    for (int i = 0; i < drift[k].size(); ++i) {
      row.push_back(FormatCsvNumber(drift[k][i]));
    }
    text += CsvLine(row);
  }
  return text;
}

std::vector<std::string> WriteAnalysisFiles(
    const DynamicsModel& model, const AnalysisReport& report,
    const std::filesystem::path& directory) {
  std::vector<std::string> written;
  if (report.replay.has_value() &&
      report.defects.size() == report.errors.size()) {
    WriteFileAtomically(directory / "errors.csv", ErrorsCsv(model, report));
    WriteFileAtomically(
        directory / "replay.csv",
        DriftCsv(model, report.replay->times, report.replay->drift));
    written.push_back((directory / "errors.csv").string());
    written.push_back((directory / "replay.csv").string());
  }
  if (report.rollout.has_value()) {
    WriteFileAtomically(
        directory / "rollout.csv",
        DriftCsv(model, report.rollout->times, report.rollout->drift));
    written.push_back((directory / "rollout.csv").string());
  }
  return written;
}

}  // namespace workbench
