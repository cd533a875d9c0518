// workbench analyze RESULT_DIR: the accuracy of a solved plan. Dynamics
// error between the points (eqs. 4.5.7-4.5.8, integrators/collocation_error.h),
// prescribed-force replay with CVODE (whole horizon and restarted at every
// knot, integrators/replay.h) and the open-loop rollout on a compliant
// ground (integrators/rollout.h). The contact mode schedule and its phases
// (workbench/contact/mode_schedule.h, analysis/contact_phases.h).

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/analysis/contact_phases.h"
#include "workbench/analysis/trajectory_analysis.h"
#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/task/result_folder.h"

namespace workbench::cli {
namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;
using integrators::CollocationErrorOptions;
using integrators::CvodeOptions;
using integrators::ReplayOptions;
using integrators::ReplayResult;
using integrators::RolloutOptions;
using integrators::RolloutResult;
using integrators::SegmentDefect;
using integrators::SegmentError;
using integrators::ThresholdCrossing;

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

void RequireNumber(const std::string& program, const char* flag, double value,
                   bool allow_zero) {
  if (!std::isfinite(value) || value < 0 || (!allow_zero && value == 0)) {
    ThrowInputError(program, 0, flag,
                    std::string("expected a finite number ") +
                        (allow_zero ? ">= 0" : "> 0") + ", got " +
                        FormatCsvNumber(value));
  }
}

// A flag bound to *target, its current value the default shown by --help.
template <typename T>
po::typed_value<T>* Defaulted(T* target) {
  std::ostringstream text;
  text << *target;
  return po::value(target)->default_value(*target, text.str());
}

CvodeOptions::Method ParseMethod(const std::string& program,
                                 const std::string& method) {
  const auto found = integrators::MethodNames().Find(method);
  if (found.has_value()) return *found;
  ThrowInputError(program, 0, "--method",
                  "expected bdf or adams, got '" + method + "'");
}

// "q.x at 1.2 s" style: the largest entry per unit, never across units.
struct UnitMaximum {
  double value = -1.0;
  int row = -1;
  double time = 0.0;
};

std::map<std::string, UnitMaximum> MaximaByUnit(const DynamicsModel& model,
                                                const Eigen::VectorXd& values,
                                                const Eigen::VectorXd& times) {
  const std::vector<std::string> units = model.StateUnits();
  std::map<std::string, UnitMaximum> maxima;
  for (int i = 0; i < values.size(); ++i) {
    UnitMaximum& m = maxima[units[i]];
    if (m.row < 0 || !(values[i] <= m.value)) {
      m.value = values[i];
      m.row = i;
      m.time = times[i];
    }
  }
  return maxima;
}

void PrintMaxima(const DynamicsModel& model, const Eigen::VectorXd& values,
                 const Eigen::VectorXd& times) {
  const std::vector<std::string> names = model.StateNames();
  for (const auto& [unit, m] : MaximaByUnit(model, values, times)) {
    std::printf("    %-8s %10s  (%s at %s)\n", ("[" + unit + "]").c_str(),
                Format("%.3g", m.value).c_str(), names[m.row].c_str(),
                Format("%.4g s", m.time).c_str());
  }
}

std::string CrossingText(const DynamicsModel& model,
                         const ThresholdCrossing& crossing) {
  if (!crossing.crossed()) return "never";
  return Format("%.4g s", crossing.time) + " (" +
         model.StateNames()[crossing.component] + ")";
}

// The command line of `analyze`: its measures' options and folders.
struct AnalyzeCommand {
  std::string directory, out, task_file, method = "bdf";
  AnalysisOptions analysis;
  ModeScheduleOptions modes;
  bool help = false;
};

po::options_description AnalyzeFlags(AnalyzeCommand* c, double* friction) {
  integrators::ReplayOptions& replay = c->analysis.replay;
  integrators::RolloutOptions& rollout = c->analysis.rollout;
  CollocationErrorOptions& errors = c->analysis.errors;
  po::options_description options("options");
  options.add_options()("help,h", "show this help")(
      "out", po::value(&c->out),
      "directory for errors.csv, replay.csv, rollout.csv, phases.csv "
      "(default RESULT_DIR)")("task", po::value(&c->task_file),
                              "task file (default: summary.json's task_file)")(
      "rtol", Defaulted(&replay.cvode.rtol),
      "replay: CVODE relative tolerance (-)")(
      "atol", Defaulted(&replay.cvode.atol),
      "replay: CVODE absolute tolerance (state units)")(
      "method", Defaulted(&c->method), "replay: CVODE bdf | adams")(
      "samples", Defaulted(&replay.samples_per_segment),
      "drift samples per segment")(
      "quadrature-points", Defaulted(&errors.quadrature_points),
      "eta: Gauss-Legendre points per piece (1..64)")(
      "quadrature-rtol", Defaulted(&errors.quadrature_rtol),
      "eta: relative bound on the quadrature error estimate")(
      "no-rollout", "skip the compliant-ground rollout")(
      "rollout-rtol", Defaulted(&rollout.cvode.rtol),
      "rollout: CVODE relative tolerance (-)")(
      "rollout-atol", Defaulted(&rollout.cvode.atol),
      "rollout: CVODE absolute tolerance (state units)")(
      "ground-stiffness", Defaulted(&rollout.ground.stiffness),
      "rollout: floor stiffness per contact point (N/m)")(
      "ground-damping", Defaulted(&rollout.ground.damping),
      "rollout: floor damping per contact point (N s/m)")(
      "friction-smoothing", Defaulted(&rollout.ground.friction_smoothing),
      "rollout: regularized Coulomb velocity scale (m/s)")(
      "friction", po::value(friction),
      "rollout: Coulomb coefficient (-, default the model's)")(
      "min-mode-duration", Defaulted(&c->modes.min_run_duration),
      "phases: contact-mode runs shorter than this are absorbed (s)");
  return options;
}

// Checks every option; throws InputError naming the flag.
void CheckAnalyzeOptions(const std::string& program, AnalyzeCommand* c) {
  if (c->directory.empty()) {
    ThrowInputError(program, 0, "RESULT_DIR",
                    "expected a result directory written by workbench solve");
  }
  integrators::ReplayOptions& replay = c->analysis.replay;
  integrators::RolloutOptions& rollout = c->analysis.rollout;
  const CollocationErrorOptions& errors = c->analysis.errors;
  RequireNumber(program, "--rtol", replay.cvode.rtol, false);
  RequireNumber(program, "--atol", replay.cvode.atol, false);
  RequireNumber(program, "--rollout-rtol", rollout.cvode.rtol, false);
  RequireNumber(program, "--rollout-atol", rollout.cvode.atol, false);
  RequireNumber(program, "--quadrature-rtol", errors.quadrature_rtol, false);
  RequireNumber(program, "--min-mode-duration", c->modes.min_run_duration,
                true);
  replay.cvode.method = ParseMethod(program, c->method);
  if (replay.samples_per_segment < 1) {
    ThrowInputError(program, 0, "--samples", "expected an integer >= 1");
  }
  rollout.samples_per_segment = replay.samples_per_segment;
  if (errors.quadrature_points < 1 || errors.quadrature_points > 64) {
    ThrowInputError(program, 0, "--quadrature-points",
                    "expected an integer from 1 to 64");
  }
  RequireNumber(program, "--ground-stiffness", rollout.ground.stiffness, false);
  RequireNumber(program, "--ground-damping", rollout.ground.damping, true);
  RequireNumber(program, "--friction-smoothing",
                rollout.ground.friction_smoothing, false);
  std::string why;
  if (!rollout.ground.IsValid(&why)) {
    ThrowInputError(program, 0, "ground", why);
  }
  std::error_code error;
  if (c->out.empty()) {
    c->out = c->directory;  // checked by the reader
  } else if (!fs::is_directory(c->out, error)) {
    ThrowInputError(program, 0, "--out", "expected an existing directory");
  }
}

// The parsed and checked command line; help printed when asked.
AnalyzeCommand ParseAnalyze(const std::string& program,
                            const std::vector<std::string>& args) {
  AnalyzeCommand c;
  double friction = -1.0;
  const po::options_description options = AnalyzeFlags(&c, &friction);
  const po::variables_map vm = ParseCommandLine(
      program, args, options, "result", po::value(&c.directory), "");
  if (vm.count("help")) {
    PrintHelp("usage: " + program +
                  " RESULT_DIR [options]\n"
                  "Measures the accuracy of a result folder of workbench "
                  "solve: the dynamics error eta per segment and coordinate "
                  "(thesis eq. 4.5.8), the drift of a CVODE replay with the "
                  "plan's controls and contact forces (whole horizon and "
                  "restarted at every knot) and of an open-loop rollout on a "
                  "compliant ground, and the contact phases (intervals "
                  "between contact-mode switches, snapped to knots). Writes "
                  "errors.csv, replay.csv, rollout.csv and phases.csv; exit 3 "
                  "when the replay fails or the rollout "
                  "fails before diverging (files still written).\n",
              options);
    c.help = true;
    return c;
  }
  c.analysis.rollout_enabled = vm.count("no-rollout") == 0;
  c.analysis.replay_growth = true;  // printed with the replay
  if (vm.count("friction")) {
    RequireNumber(program, "--friction", friction, true);
    c.analysis.rollout.ground.friction_coefficient = friction;
  }
  CheckAnalyzeOptions(program, &c);
  return c;
}

void PrintErrors(const DynamicsModel& model,
                 const std::vector<SegmentError>& errors) {
  const std::vector<std::string> names = model.StateNames();
  const std::vector<std::string> units = integrators::EtaUnits(model);
  std::printf(
      "dynamics error eta = integral |f(x,u,lambda) - xdot| dt per segment "
      "(eq. 4.5.8), largest per coordinate:\n");
  int unconverged = 0;
  for (const SegmentError& e : errors) unconverged += !e.quadrature_converged;
  for (int i = 0; i < model.state_size(); ++i) {
    int worst = 0;
    for (size_t s = 0; s < errors.size(); ++s) {
      if (!(errors[s].eta[i] <= errors[worst].eta[i])) {
        worst = static_cast<int>(s);
      }
    }
    const SegmentError& e = errors[worst];
    std::printf("  %-16s %10s %-6s segment %3d (%s-%s)  relative %s\n",
                names[i].c_str(), Format("%.3g", e.eta[i]).c_str(),
                units[i].c_str(), e.segment, Format("%.4g", e.t_start).c_str(),
                Format("%.4g s", e.t_end).c_str(),
                Format("%.3g", e.relative_eta[i]).c_str());
  }
  if (unconverged > 0) {
    std::printf("  (quadrature above its error bound on %d segments)\n",
                unconverged);
  }
}

void PrintReplay(const DynamicsModel& model, const AnalyzeCommand& c,
                 const ReplayResult& replay,
                 const std::optional<integrators::ReplayGrowth>& growth,
                 const std::vector<SegmentDefect>& defects) {
  const ReplayOptions& options = c.analysis.replay;
  std::printf(
      "replay with the plan's u(t) and lambda(t) (CVODE %s, rtol %s, atol "
      "%s): %s, max drift\n",
      c.method.c_str(), Format("%.3g", options.cvode.rtol).c_str(),
      Format("%.3g", options.cvode.atol).c_str(),
      replay.ok() ? "reached the end" : ("FAILED: " + replay.message).c_str());
  PrintMaxima(model, replay.max_drift, replay.max_drift_time);
  const ThresholdCrossing replay_crossing = integrators::FirstCrossing(
      replay.times, replay.drift, integrators::DivergenceThresholds(model));
  std::printf("    exceeds 1 cm / 1 deg: %s\n",
              CrossingText(model, replay_crossing).c_str());
  if (growth.has_value() && growth->reached()) {
    const int i = growth->component;
    std::printf(
        "    sensitivity: the start state + %s (every row, in its unit) "
        "separates by %s %s on %s at %.4g s: growth rate %.3g 1/s (x10 every "
        "%.3g ms)\n",
        Format("%.0e", growth->delta).c_str(),
        Format("%.0e", growth->saturation).c_str(),
        model.StateUnits()[i].c_str(), model.StateNames()[i].c_str(),
        growth->time, growth->rate, 1e3 * std::log(10.0) / growth->rate);
  } else if (growth.has_value()) {
    std::printf(
        "    sensitivity: the start state + %s stays within %s of the replay "
        "over the samples replayed\n",
        Format("%.0e", growth->delta).c_str(),
        Format("%.0e", growth->saturation).c_str());
  }
  const int nx = model.state_size();
  Eigen::VectorXd local = Eigen::VectorXd::Zero(nx);
  Eigen::VectorXd where = Eigen::VectorXd::Zero(nx);
  int failed = 0;
  for (const SegmentDefect& d : defects) {
    failed += d.status != integrators::IntegrationResult::kSuccess;
    for (int i = 0; i < nx; ++i) {
      if (!(d.max_drift[i] <= local[i])) {
        local[i] = d.max_drift[i];
        where[i] = d.t_start;
      }
    }
  }
  std::printf(
      "replay restarted at every knot (local defect), max over segments%s\n",
      failed > 0 ? (" (" + std::to_string(failed) + " segments FAILED)").c_str()
                 : "");
  PrintMaxima(model, local, where);
  std::printf("    (time = start of the segment)\n");
}

void PrintRollout(const DynamicsModel& model, const AnalyzeCommand& c,
                  const std::optional<RolloutResult>& rollout) {
  if (!rollout.has_value()) {
    std::printf("open-loop rollout: %s\n",
                model.multibody() == nullptr
                    ? "not applicable (not a multibody model)"
                    : "skipped (--no-rollout)");
    return;
  }
  const integrators::CompliantGroundOptions& g = c.analysis.rollout.ground;
  std::printf(
      "open-loop rollout on a compliant ground (k %s N/m, d %s N s/m, "
      "v_s %s m/s, mu %s; CVODE BDF, rtol %s): %s\n",
      Format("%.3g", g.stiffness).c_str(), Format("%.3g", g.damping).c_str(),
      Format("%.3g", g.friction_smoothing).c_str(),
      Format("%.3g", g.FrictionCoefficient(*model.multibody())).c_str(),
      Format("%.3g", c.analysis.rollout.cvode.rtol).c_str(),
      rollout->ok() ? "reached the end"
                    : ("stopped: " + rollout->message).c_str());
  std::printf("    diverges (1 cm / 1 deg): %s\n",
              CrossingText(model, rollout->divergence).c_str());
  std::printf("    max drift\n");
  PrintMaxima(model, rollout->max_drift, rollout->max_drift_time);
}

}  // namespace

int RunAnalyze(const std::string& program,
               const std::vector<std::string>& args) {
  AnalyzeCommand command = ParseAnalyze(program, args);
  if (command.help) return kExitOk;
  const SolveResult result =
      ReadSolveResult(command.directory, command.task_file);
  const DynamicsModel& model = *result.task.model;
  const CollocationTrajectory& trajectory = *result.trajectory;
  const ModeSchedule schedule =
      ResultModeSchedule(command.directory, command.modes);
  command.analysis.SetPerturbations(result.task.transcription.perturbations);
  for (const std::string& note : result.notes) {
    std::printf("note: %s\n", note.c_str());
  }
  std::printf(
      "%s: model %s, scheme %s, %d segments, %s to %s%s\n",
      result.task.name.c_str(), model.name().c_str(), result.scheme.c_str(),
      trajectory.segment_count(),
      Format("%.4g", trajectory.start_time()).c_str(),
      Format("%.4g s", trajectory.end_time()).c_str(),
      result.converged
          ? ""
          : (" (solve did not converge: " + result.status + ")").c_str());
  const AnalysisReport report =
      AnalyzeTrajectory(model, trajectory, command.analysis);
  PrintErrors(model, report.errors);
  PrintReplay(model, command, *report.replay, report.replay_growth,
              report.defects);
  PrintRollout(model, command, report.rollout);
  std::printf("contact phases: %s\n",
              ModeScheduleSummary(schedule, command.modes).c_str());
  std::vector<std::string> paths =
      WriteAnalysisFiles(model, report, command.out);
  paths.push_back(WritePhasesFile(schedule, command.out));
  std::string written;
  for (const std::string& path : paths) {
    written += (written.empty() ? "" : ", ") + path;
  }
  std::printf("wrote %s\n", written.c_str());
  return report.ok() ? kExitOk : kExitSolverFailure;
}

}  // namespace workbench::cli
