// workbench refine TASK: error-driven mesh refinement of a task
// (meshrefine/refine_loop.h). Solves, measures the dynamics error per
// segment, refines the mesh by the chosen strategy and solves again until
// the max relative eta is below the tolerance or a budget runs out; writes
// the last converged pass's result and refinement.csv after every pass.

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/collocation_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/meshrefine/refine_loop.h"
#include "workbench/model/multibody_model.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench::cli {
namespace {

namespace po = boost::program_options;
using meshrefine::RefineOptions;
using meshrefine::RefinePass;
using meshrefine::RefineResult;

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

void PrintPass(const RefinePass& p) {
  std::printf(
      "pass %d (%s): %s, %d knots, degrees %s, %d variables; %s, %d "
      "iterations",
      p.pass, p.strategy.c_str(), p.mesh.mesh.scheme.c_str(), p.mesh.knots(),
      p.DegreeDistribution().c_str(), p.variables, p.status.c_str(),
      p.iterations);
  if (p.converged) {
    std::printf("; max relative eta %.3g", p.max_relative_eta);
    if (!std::isnan(p.replay_hold)) {
      std::printf(", max e_k %.3g, replay within 1 cm / 1 deg for %.3g s",
                  p.max_error, p.replay_hold);
    } else if (p.max_error != p.max_relative_eta && !std::isnan(p.max_error)) {
      std::printf(", max eta / bound %.3g", p.max_error);
    }
  }
  std::printf("; %.2f s\n", p.wall_time);
  if (p.pass > 0)
    std::printf("  mesh from the last: %s\n", p.refinement.c_str());
  std::fflush(stdout);
}

// Max eta per state row of the result, with units.
void PrintFinalErrors(const DynamicsModel& model, const RefinePass& p) {
  const std::vector<std::string> names = model.StateNames();
  const std::vector<std::string> units = integrators::EtaUnits(model);
  std::printf("max eta per coordinate (pass %d):\n", p.pass);
  for (size_t i = 0; i < names.size(); ++i) {
    std::printf("  %-24s %.3e %s (relative %.3e)\n", names[i].c_str(),
                p.max_eta[i], units[i].c_str(), p.max_relative_eta_per_row[i]);
  }
  if (p.max_replay_drift.size() == static_cast<int>(names.size())) {
    std::printf("max replay drift (prescribed forces, CVODE): ");
    for (size_t i = 0; i < names.size(); ++i) {
      std::printf("%s%s %.3e %s", i == 0 ? "" : ", ", names[i].c_str(),
                  p.max_replay_drift[i], model.StateUnits()[i].c_str());
    }
    std::printf(" (%s)\n", p.replay_status.c_str());
  }
}

// The flags of `refine`, bound to their option names.
struct RefineFlags {
  std::string strategy, scheme, knots, out, warm_start, from, schedule;
  std::string absolute_tol;
  double tol = 0.0, max_time = 0.0, reentry = 0.0, min_mode_duration = 0.0;
  double replay_horizon = 0.0;
  int max_passes = 0, max_knots = 0, max_new_knots = 0, max_degree = 0;
  int degree = 0;
};

po::options_description RefineFlagDescription(RefineFlags* f) {
  po::options_description options("options");
  options.add_options()("help,h", "show this help")(
      "tol", po::value(&f->tol),
      "tolerance on the max relative eta (default: the task's [refine] tol, "
      "else 1e-3)")(
      "absolute-tol", po::value(&f->absolute_tol),
      "bounds on eta per state unit instead, one for each unit of the "
      "model's state rows, e.g. m=1e-3,rad=1e-3,m/s=1e-2,rad/s=1e-2 "
      "(default: the task's [refine] absolute_tol, else the relative "
      "tolerance)")(
      "replay-horizon", po::value(&f->replay_horizon),
      "also refine until the whole-horizon replay stays within 1 cm / 1 deg "
      "of the plan this long (s), knots going where the replay's growth "
      "makes errors cost most (default: the task's [refine] replay_horizon, "
      "else none)")(
      "strategy", po::value(&f->strategy),
      ("refinement strategy: " + JoinNames(RefinementStrategyNames())).c_str())(
      "max-passes", po::value(&f->max_passes),
      "solves, the first one included")("max-knots", po::value(&f->max_knots),
                                        "largest mesh a pass may have")(
      "max-new-knots", po::value(&f->max_new_knots),
      "knots one pass's splits may add, given to the segments of largest "
      "predicted error first (default: the task's [refine] max_new_knots, "
      "else no limit)")("max-degree", po::value(&f->max_degree),
                        "Radau degree limit (hp), 1..9")(
      "max-time", po::value(&f->max_time), "wall-time budget in s (0 = none)")(
      "reentry", po::value(&f->reentry),
      "refined passes solve the task's homotopy from this value (one of "
      "its values) down, the first step primal-dual (default: the task's "
      "[refine] reentry, else the last value first)")(
      "merge", "merge neighbouring segments far below the tolerance")(
      "polish",
      "pass 1 imposes pass 0's contact modes as a schedule (phases on its "
      "mesh, no complementarity) and later passes refine inside the "
      "phases")("min-mode-duration", po::value(&f->min_mode_duration),
                "with --polish: contact-mode runs shorter than this (s) are "
                "absorbed by their neighbours (default 0: runs of one "
                "segment or more stay)")(
      "schedule", po::value(&f->schedule),
      "with --polish: impose this schedule.csv (a polish's, edited) instead "
      "of pass 0's modes")("no-replay",
                           "skip the CVODE replay drift of each pass")(
      "no-retry",
      "end at a refined pass that does not converge (default: the task's "
      "[refine] retry, else retry it from "
      "the last converged pass with at most half the knots it added, that "
      "budget kept for later passes, until a retry converges or adds one "
      "knot; the passes that could still be retried solve their re-entry "
      "only, the whole homotopy running on a one-knot step)")(
      "primal-warm-start",
      "start each refined pass from the last pass's primal point only "
      "(default: its multipliers too, carried to the new mesh; a --from "
      "result's are those of its multipliers.csv, when it has one)")(
      "scheme", po::value(&f->scheme), "initial collocation scheme")(
      "degree", po::value(&f->degree), "initial Radau degree 1..9")(
      "knots", po::value(&f->knots),
      "knot counts of the first solve, e.g. 4,49")(
      "from", po::value(&f->from),
      "pass 0 is this converged result (same model and horizon), measured "
      "and refined without solving it again")(
      "warm-start", po::value(&f->warm_start),
      "pass 0 from this result (a solve or refine output of the same "
      "model): the task's last mesh warm-started from it, last homotopy "
      "value first")("out", po::value(&f->out),
                     "result directory (default results/<task>_refined)");
  return options;
}

// A schedule.csv for --schedule: its contacts the model's, its last phase
// ending at the task's horizon when that is fixed (a free horizon takes its
// fractions).
ContactSchedule ReadScheduleFile(const std::string& path,
                                 const TaskSpec& task) {
  double horizon = 0.0;
  const ContactSchedule schedule =
      ScheduleFromCsv(CsvTable::Read(path), &horizon);
  const MultibodyModel* multibody = task.model->multibody();
  for (const std::string& name : schedule.contacts) {
    if (multibody == nullptr || multibody->FindContact(name) < 0) {
      ThrowInputError(
          path, 1, "mode." + name,
          "expected a contact point of model " + task.model->name());
    }
  }
  const double duration = task.transcription.duration;
  if (!task.transcription.free_final_time &&
      std::abs(horizon - duration) > 1e-6 * duration) {
    ThrowInputError(path, 0, "t_end",
                    "expected the last phase to end at the task's horizon " +
                        FormatCsvNumber(duration) + " s, got " +
                        FormatCsvNumber(horizon));
  }
  return schedule;
}

// --tol, --absolute-tol, --replay-horizon, --strategy, --max-passes,
// --max-knots, --max-new-knots, --max-degree and --reentry over the task's
// [refine] settings (--tol alone drops the task's absolute bounds;
// --no-replay with a replay goal is an error).
void ApplyRefineFlags(const std::string& program, const po::variables_map& vm,
                      const RefineFlags& f, TaskSpec* task) {
  if (vm.count("tol")) {
    if (!std::isfinite(f.tol) || !(f.tol > 0.0)) {
      ThrowInputError(program, 0, "--tol",
                      "expected a finite tolerance > 0 (relative eta), got " +
                          FormatCsvNumber(f.tol));
    }
    task->refine.tol = f.tol;
    task->refine.absolute_tol.clear();
  }
  if (vm.count("absolute-tol")) {
    if (vm.count("tol")) {
      ThrowInputError(program, 0, "--absolute-tol",
                      "expected either --tol or --absolute-tol, not both");
    }
    task->refine.absolute_tol =
        ParseUnitBounds(program, "--absolute-tol", f.absolute_tol);
  }
  if (vm.count("replay-horizon")) {
    if (!std::isfinite(f.replay_horizon) || !(f.replay_horizon > 0.0)) {
      ThrowInputError(program, 0, "--replay-horizon",
                      "expected a finite duration > 0 s, got " +
                          FormatCsvNumber(f.replay_horizon));
    }
    task->refine.replay_horizon = f.replay_horizon;
  }
  if (vm.count("no-replay") && task->refine.replay_horizon > 0.0) {
    ThrowInputError(program, 0, "--no-replay",
                    "expected no replay goal with it (--replay-horizon or "
                    "the task's [refine] replay_horizon)");
  }
  if (vm.count("strategy")) task->refine.strategy = f.strategy;
  if (vm.count("max-passes")) task->refine.max_passes = f.max_passes;
  if (vm.count("max-knots")) task->refine.max_knots = f.max_knots;
  if (vm.count("max-new-knots")) {
    if (f.max_new_knots < 1) {
      ThrowInputError(program, 0, "--max-new-knots",
                      "expected at least 1 knot per pass, got " +
                          std::to_string(f.max_new_knots));
    }
    task->refine.max_new_knots = f.max_new_knots;
  }
  if (vm.count("max-degree")) task->refine.max_degree = f.max_degree;
  if (vm.count("reentry")) {
    // Checked here too, so a bad value stops before pass 0 is solved.
    if (!IsHomotopyValue(task->homotopy, f.reentry)) {
      ThrowInputError(program, 0, "--reentry",
                      "expected one of the task's homotopy values, got " +
                          FormatCsvNumber(f.reentry));
    }
    task->refine.reentry = f.reentry;
  }
}

}  // namespace

int RunRefine(const std::string& program,
              const std::vector<std::string>& args) {
  RefineFlags f;
  const po::options_description options = RefineFlagDescription(&f);
  std::string task_name;
  po::variables_map vm;
  if (!ParseTaskCommandLine(
          program, args, options,
          "TASK [--tol T | --absolute-tol UNIT=B,..] [--replay-horizon S] "
          "[--strategy S] "
          "[--max-passes N] "
          "[--from DIR | --warm-start DIR] [options]",
          "Refines the mesh of a task file (or shipped task name) until the "
          "max relative eta is <= T (or every eta is within its unit's "
          "bound, and with --replay-horizon the replay holds for S s); writes "
          "the most accurate converged pass's "
          "trajectory.csv, dense.csv, summary.json and refinement.csv (one "
          "row per pass).\n",
          &task_name, &vm)) {
    return kExitOk;
  }
  TaskSpec task =
      LoadTaskArgument(program, vm, task_name, f.scheme, f.degree, f.knots);
  ApplyRefineFlags(program, vm, f, &task);
  RefineOptions refine = RefineOptions::FromTask(task);
  if (vm.count("max-time")) refine.max_wall_time = f.max_time;
  refine.settings.merge = vm.count("merge") > 0;
  refine.replay = vm.count("no-replay") == 0;
  refine.transfer_multipliers = vm.count("primal-warm-start") == 0;
  if (vm.count("no-retry")) refine.retry_failed_passes = false;
  refine.polish = vm.count("polish") > 0;
  if (vm.count("min-mode-duration")) {
    if (!std::isfinite(f.min_mode_duration) || f.min_mode_duration < 0.0) {
      ThrowInputError(program, 0, "--min-mode-duration",
                      "expected a finite duration >= 0 s, got " +
                          FormatCsvNumber(f.min_mode_duration));
    }
    refine.modes.min_run_duration = f.min_mode_duration;
  }
  if (vm.count("schedule")) {
    if (!refine.polish) {
      ThrowInputError(program, 0, "--schedule", "expected --polish with it");
    }
    refine.schedule = ReadScheduleFile(f.schedule, task);
    refine.schedule_source = f.schedule;
  }
  std::string why;
  if (!refine.IsValid(&why)) {
    const char* key = meshrefine::FindRefinementStrategy(refine.strategy)
                          ? "refine"
                          : "--strategy";
    ThrowInputError(program, 0, key, "expected " + why);
  }
  // The largest mesh a pass may reach must fit in memory too.
  CheckNlpFitsInMemory(
      *task.model, task.transcription.scheme, task.transcription.degree,
      refine.max_knots, EnabledContactCount(task), program, 0,
      vm.count("max-knots") ? "--max-knots" : "refine.max_knots");
  std::string out = f.out;
  if (out.empty()) out = "results/" + task.name + "_refined";
  CheckFirstTranscription(task);
  if (vm.count("from") && vm.count("warm-start")) {
    ThrowInputError(program, 0, "--from",
                    "expected either --from or --warm-start, not both");
  }
  std::optional<MeshWarmStart> warm;
  if (vm.count("warm-start")) {
    warm = ReadWarmStart(program, "--warm-start", f.warm_start, task);
  }
  std::optional<TaskSolution> given;
  if (vm.count("from")) given = ReadSolution(program, "--from", f.from, task);

  meshrefine::CheckRefineOptions(task, refine);  // before the banner
  std::string goal =
      "max relative eta <= " + FormatSignificant(refine.settings.tol, 3);
  if (!refine.absolute_tolerance.empty()) {
    goal = "eta within";
    for (const auto& [unit, bound] : refine.absolute_tolerance) {
      goal += " " + FormatSignificant(bound, 3) + " " + unit;
    }
  }
  if (refine.replay_horizon > 0.0) {
    goal += ", the replay within 1 cm / 1 deg for " +
            FormatSignificant(refine.replay_horizon, 3) + " s";
  }
  std::printf(
      "%s: refining to %s with strategy %s, at most %d passes and %d knots\n",
      task.name.c_str(), goal.c_str(), refine.strategy.c_str(),
      refine.max_passes, refine.max_knots);
  meshrefine::RefineCallbacks callbacks;
  callbacks.on_stage = PrintStage;
  callbacks.on_pass = [&](const RefinePass& pass, const TaskSolution& solution,
                          const std::vector<RefinePass>& passes) {
    PrintPass(pass);
    meshrefine::WriteRefinePass(task, out, pass, solution, passes);
  };
  if (warm.has_value()) {
    callbacks.solve_initial = [&](const TaskSpec& t) {
      return SolveFromWarmStart(t, *warm, PrintStage);
    };
  } else if (given.has_value()) {
    callbacks.solve_initial = [&](const TaskSpec&) { return *given; };
  }
  const RefineResult result = meshrefine::RefineTask(task, refine, callbacks);
  std::printf("%s: %s (%s) in %.2f s; results in %s\n", task.name.c_str(),
              meshrefine::RefineStopName(result.stop),
              result.stop_detail.c_str(), result.wall_time, out.c_str());
  if (result.best_pass >= 0) {
    PrintFinalErrors(*task.model, result.passes[result.best_pass]);
  }
  return result.reached_tolerance() ? kExitOk : kExitSolverFailure;
}

}  // namespace workbench::cli
