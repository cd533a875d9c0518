#include "workbench/meshrefine/refine_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "workbench/analysis/trajectory_analysis.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/common/name_table.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/replay.h"
#include "workbench/meshrefine/replay_goal.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/polish.h"
#include "workbench/task/result_folder.h"

namespace workbench::meshrefine {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string Scientific(double value) { return FormatSignificant(value, 3); }

// The pass record of a solve, before any measurement.
RefinePass RecordSolve(int pass, const std::string& strategy,
                       const std::string& refinement,
                       const std::vector<SegmentOrigin>& origins,
                       const TaskSolution& solution) {
  RefinePass record;
  record.pass = pass;
  record.strategy = strategy;
  record.refinement = refinement;
  if (solution.transcription != nullptr) {
    record.mesh = MeshOf(*solution.transcription);
    // The mesh as t / T of the solved knot times, as a pass read back from
    // its files has it (its knot times are all it keeps): the pass refines
    // the same, to the last bit, either way. (The task's fractions times T
    // and back differ from them by up to an ulp, which the multiplier
    // transfer and every later Ipopt iteration amplify.)
    if (solution.trajectory.has_value() &&
        solution.trajectory->segment_count() == record.mesh.segments()) {
      record.mesh.mesh.fractions =
          MeshOfTrajectory(*solution.trajectory).fractions;
    }
    if (static_cast<int>(origins.size()) == record.mesh.segments()) {
      record.mesh.origins = origins;
    }
  }
  for (const SolveStage& stage : solution.stages) {
    record.iterations += stage.result.iterations;
    record.cpu_time += stage.result.cpu_time;
  }
  if (!solution.stages.empty()) {
    const SolveStage& last = solution.stages.back();
    record.status = last.result.status;
    if (last.target_missed) record.status += " (slack above its target)";
    record.objective = last.TaskObjective();
    record.variables = last.variables;
    record.constraints = last.constraints;
  }
  record.converged = solution.converged && solution.trajectory.has_value();
  return record;
}

// The replay goal on a measured pass (replay_goal.h): how long its
// whole-horizon replay stays within 1 cm / 1 degree and the growth rate of
// its errors; e_k becomes e_k / tol, and while the replay does not hold for
// the goal's horizon, max(e_k / tol, max_i eta_k,i / b_k,i) (R1-R2).
void ApplyReplayGoal(const DynamicsModel& model, const RefineOptions& options,
                     const CollocationTrajectory& trajectory,
                     const AnalysisReport& report, RefinePass* record) {
  const double tol =
      options.absolute_tolerance.empty() ? options.settings.tol : 1.0;
  for (double& e : record->segment_error) e /= tol;
  const integrators::ReplayResult& replay = *report.replay;
  const integrators::ThresholdCrossing crossing = integrators::FirstCrossing(
      replay.times, replay.drift, integrators::DivergenceThresholds(model));
  // A replay that fails before leaving the thresholds held as far as it
  // got.
  const double t0 = trajectory.start_time();
  record->replay_hold = crossing.crossed()     ? crossing.time - t0
                        : replay.times.empty() ? 0.0
                                               : replay.times.back() - t0;
  if (report.replay_growth.has_value() && report.replay_growth->reached()) {
    record->replay_growth = report.replay_growth->rate;
  }
  if (record->replay_hold >= options.replay_horizon) return;
  std::vector<double> knot_times;
  for (const integrators::SegmentError& e : report.errors) {
    knot_times.push_back(e.t_start);
  }
  knot_times.push_back(report.errors.back().t_end);
  const Eigen::MatrixXd bounds = ReplayGoalBounds(
      model, knot_times, options.replay_horizon, record->replay_growth);
  for (size_t k = 0; k < report.errors.size(); ++k) {
    const double replay_error =
        report.errors[k]
            .eta.cwiseQuotient(bounds.row(static_cast<int>(k)).transpose())
            .maxCoeff();
    record->segment_error[k] = std::max(record->segment_error[k], replay_error);
  }
}

// eta per segment and row, its maxima, and the replay drift
// (AnalyzeTrajectory without the per-segment replay and the rollout).
void Measure(const TaskSpec& task, const RefineOptions& options,
             const CollocationTrajectory& trajectory, RefinePass* record) {
  const DynamicsModel& model = *task.model;
  AnalysisOptions analysis;
  analysis.errors = options.errors;
  analysis.whole_replay = options.replay;
  analysis.replay_growth = options.replay_horizon > 0.0;
  analysis.segment_replay = false;
  analysis.rollout_enabled = false;
  analysis.SetPerturbations(task.transcription.perturbations);
  const AnalysisReport report = AnalyzeTrajectory(model, trajectory, analysis);
  const int nx = model.state_size();
  record->max_eta = Eigen::VectorXd::Zero(nx);
  record->max_relative_eta_per_row = Eigen::VectorXd::Zero(nx);
  record->segment_error.clear();
  // Each row's bound with absolute bounds (checked by RefineTask).
  Eigen::VectorXd bound;
  if (!options.absolute_tolerance.empty()) {
    const std::vector<std::string> units = integrators::EtaUnits(model);
    bound.resize(nx);
    for (int i = 0; i < nx; ++i) {
      bound[i] = options.absolute_tolerance.at(units[i]);
    }
  }
  bool finite = true;
  for (const integrators::SegmentError& e : report.errors) {
    finite = finite && e.relative_eta.allFinite() && e.eta.allFinite();
    const Eigen::VectorXd& error =
        bound.size() > 0 ? e.eta.cwiseQuotient(bound) : e.relative_eta;
    record->segment_error.push_back(nx > 0 ? error.maxCoeff() : 0.0);
    record->max_eta = record->max_eta.cwiseMax(e.eta);
    record->max_relative_eta_per_row =
        record->max_relative_eta_per_row.cwiseMax(e.relative_eta);
  }
  record->max_relative_eta =
      finite && nx > 0 ? record->max_relative_eta_per_row.maxCoeff() : kNaN;
  if (finite && nx > 0 && options.replay_horizon > 0.0 &&
      report.replay.has_value() && !report.errors.empty()) {
    ApplyReplayGoal(model, options, trajectory, report, record);
  }
  record->max_error = kNaN;
  if (finite && nx > 0) {
    record->max_error = *std::max_element(record->segment_error.begin(),
                                          record->segment_error.end());
  }
  if (!report.replay.has_value()) {
    record->replay_status = "off";
    return;
  }
  record->max_replay_drift = report.replay->max_drift;
  record->replay_status = report.replay->ok() ? "ok" : report.replay->message;
  if (record->replay_status.empty()) record->replay_status = "failed";
}

// A solve with free phase durations (contact/contact_schedule.h) moves
// its knots: the schedule later passes impose is that of its solved knot
// times (s / T), as the pass's mesh is (RecordSolve), so refinement splits
// the solved phases.
void AdoptSolvedKnotTimes(const TaskSolution& solution, TaskSpec* active) {
  if (solution.transcription == nullptr || !solution.trajectory.has_value() ||
      solution.transcription->phase_duration_variables().empty()) {
    return;
  }
  const Transcription& transcription = *solution.transcription;
  const std::vector<double>& nominal = transcription.mesh();
  const std::vector<double> solved =
      MeshOfTrajectory(*solution.trajectory).fractions;
  ContactSchedule schedule = transcription.options().contact.schedule;
  for (double& boundary : schedule.boundaries) {
    for (size_t k = 0; k < nominal.size(); ++k) {
      if (std::abs(nominal[k] - boundary) <= kScheduleBoundaryTolerance) {
        boundary = solved[k];
        break;
      }
    }
  }
  active->transcription.contact.schedule = schedule;
}

bool SameMesh(const TaskMesh& a, const TaskMesh& b) {
  return a.scheme == b.scheme && a.fractions == b.fractions &&
         a.degrees == b.degrees;
}

// "m/s" -> "m_per_s", "rad/s^2" -> "rad_per_s2".
std::string UnitToken(const std::string& unit) {
  std::string token;
  for (char c : unit) {
    if (c == '/') {
      token += "_per_";
    } else if (c == ' ') {
      token += '_';
    } else if (c != '^') {
      token += c;
    }
  }
  return token;
}

// Max of `values` over the rows whose unit is `unit`; NaN when empty.
double MaxOverUnit(const Eigen::VectorXd& values,
                   const std::vector<std::string>& units,
                   const std::string& unit) {
  double max = kNaN;
  if (values.size() != static_cast<int>(units.size())) return kNaN;
  for (int i = 0; i < values.size(); ++i) {
    if (units[i] != unit) continue;
    if (std::isnan(max) || values[i] > max || std::isnan(values[i])) {
      max = values[i];
    }
  }
  return max;
}

// Pass 1 of a polish: the given schedule, else pass 0's modes, imposed on
// pass 0's solution; `refinement` says which.
Polish PolishPass(const TaskSpec& task, const CollocationTrajectory& solved,
                  const RefineOptions& options,
                  const std::function<void(const SolveStage&)>& on_stage,
                  std::string* refinement) {
  const bool given = options.schedule.has_value();
  std::optional<Polish> imposed;
  if (given) {
    try {
      imposed = PolishWithSchedule(task, solved, *options.schedule, on_stage);
    } catch (const std::invalid_argument& e) {
      // What the file's own checks cannot see: pass 0's mesh.
      ThrowInputError(options.schedule_source, 0, "schedule", e.what());
    }
  }
  Polish polished =
      given ? std::move(*imposed)
            : PolishTrajectory(task, solved, options.modes, on_stage);
  *refinement = std::string(given ? "the given contact schedule: "
                                  : "contact schedule of pass 0: ") +
                ScheduleSummary(polished.schedule);
  return polished;
}

// The homotopy plan of refined pass `pass`, which adds `added` knots to
// the last converged pass: without the fallback to the whole homotopy
// while a failure could still be retried on a smaller step
// (RetryOfFailedPass), since the whole homotopy finds another motion; with
// it on a one-knot step, or when retries are off.
// Whether a failure of refined pass `pass`, which adds `added` knots,
// could be retried within the pass budget.
bool RetryAllowed(const RefineOptions& options, int added, int pass) {
  return options.retry_failed_passes && added >= 2 &&
         pass + 1 < options.max_passes;
}

HomotopyPlan RefinedPassPlan(const RefineOptions& options, int added,
                             int pass) {
  return RetryAllowed(options, added, pass) ? WithoutFallback(options.homotopy)
                                            : options.homotopy;
}

// Refined pass `pass`: `mesh` solved warm-started from the last converged
// pass (`latest`, recorded as `from`), with RefinedPassPlan's homotopy.
TaskSolution SolveRefinedMesh(
    const std::function<TaskSolution(const TaskSpec&, const TaskMesh&,
                                     const MeshWarmStart&, HomotopyPlan)>&
        solve_on_mesh,
    const TaskSpec& active, const RefineOptions& options,
    const TaskSolution& latest, const RefinePass& from, int pass,
    const TaskMesh& mesh) {
  const MeshWarmStart warm = options.transfer_multipliers
                                 ? MeshWarmStart::FromSolution(latest)
                                 : MeshWarmStart(latest.trajectory);
  const int added = static_cast<int>(mesh.fractions.size()) - from.mesh.knots();
  return solve_on_mesh(active, mesh, warm,
                       RefinedPassPlan(options, added, pass));
}

// The retry of failed pass `failed` (RefineOptions::retry_failed_passes),
// when the pass and time budgets allow one (`elapsed` s so far): the last
// converged pass `from` refined again with B4's budget at half the knots
// the failed pass added, which `settings` keeps for later passes, and its
// description in `refinement`. None when the failed pass added fewer than
// two knots or the strategy gives no mesh with fewer knots.
std::optional<RefinementPlan> RetryOfFailedPass(
    const RefinementStrategy& strategy, const RefineOptions& options,
    double elapsed, const RefinePass& from, const RefinePass& failed,
    StrategySettings* settings, std::string* refinement) {
  const int added = failed.mesh.knots() - from.mesh.knots();
  if (!RetryAllowed(options, added, failed.pass) ||
      (options.max_wall_time > 0.0 && elapsed >= options.max_wall_time)) {
    return std::nullopt;
  }
  StrategySettings smaller = *settings;
  smaller.max_new_knots = added / 2;
  RefinementPlan plan = strategy.Refine(from.mesh, from.segment_error, smaller);
  if (plan.next.knots() >= failed.mesh.knots() ||
      SameMesh(plan.next.mesh, from.mesh.mesh)) {
    return std::nullopt;
  }
  *settings = smaller;
  *refinement = plan.Describe() + "; retry of pass " +
                std::to_string(failed.pass) + " from pass " +
                std::to_string(from.pass) + " with at most " +
                std::to_string(smaller.max_new_knots) + " new knots";
  return plan;
}

// Absolute bounds must name exactly the units of the model's state rows.
void CheckAbsoluteTolerance(const TaskSpec& task,
                            const RefineOptions& options) {
  if (options.absolute_tolerance.empty()) return;
  const std::vector<std::string> units = DistinctStateUnits(*task.model);
  std::string expected;
  for (const std::string& unit : units) {
    expected += (expected.empty() ? "'" : ", '") + unit + "'";
  }
  for (const std::string& unit : units) {
    if (options.absolute_tolerance.count(unit) == 0) {
      ThrowInputError(task.source, 0, "refine.absolute_tol",
                      "expected a bound for every state unit (" + expected +
                          "), missing '" + unit + "'");
    }
  }
  for (const auto& [unit, bound] : options.absolute_tolerance) {
    if (std::find(units.begin(), units.end(), unit) == units.end()) {
      ThrowInputError(
          task.source, 0, "refine.absolute_tol",
          "expected state units (" + expected + "), got '" + unit + "'");
    }
  }
}

// Appends to the stop detail which pass is the result when it is not the
// last (a failure's detail names the result already).
void NameTheBestPass(const RefineOptions& options, RefineResult* result) {
  if (result->stop == RefineStop::kSolverFailure || result->best_pass < 0 ||
      result->best_pass == result->passes.back().pass) {
    return;
  }
  const bool normalized =
      !options.absolute_tolerance.empty() || options.replay_horizon > 0.0;
  result->stop_detail +=
      "; the result is pass " + std::to_string(result->best_pass) +
      (normalized ? ", the lowest max e_k" : ", the lowest max relative eta");
}

}  // namespace

RefineOptions RefineOptions::FromTask(const TaskSpec& task) {
  RefineOptions options;
  options.strategy = task.refine.strategy;
  options.settings.tol = task.refine.tol;
  options.settings.max_degree = task.refine.max_degree;
  options.settings.min_degree =
      std::min(task.transcription.degree, task.refine.max_degree);
  options.max_passes = task.refine.max_passes;
  options.max_knots = task.refine.max_knots;
  options.settings.max_new_knots = task.refine.max_new_knots;
  options.retry_failed_passes = task.refine.retry;
  options.absolute_tolerance = task.refine.absolute_tol;
  options.replay_horizon = task.refine.replay_horizon;
  if (task.refine.reentry > 0.0) {
    options.homotopy = HomotopyPlan::kReentryThenAll;
  }
  return options;
}

bool RefineOptions::IsValid(std::string* why) const {
  if (FindRefinementStrategy(strategy) == nullptr) {
    if (why != nullptr) {
      std::string names;
      for (const std::string& n : RefinementStrategyNames()) {
        names += (names.empty() ? "" : ", ") + n;
      }
      *why = "a strategy (" + names + "), got '" + strategy + "'";
    }
    return false;
  }
  if (!settings.IsValid(why)) return false;
  auto fail = [&](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (max_passes < 1) return fail("at least 1 pass");
  if (max_knots < 2) return fail("a knot budget >= 2");
  if (!(max_wall_time >= 0.0) || !std::isfinite(max_wall_time)) {
    return fail("a wall-time budget >= 0 s");
  }
  for (const auto& [unit, bound] : absolute_tolerance) {
    if (!(bound > 0.0) || !std::isfinite(bound)) {
      return fail("a positive absolute_tol bound for '" + unit + "', got " +
                  Scientific(bound));
    }
  }
  if (!(replay_horizon >= 0.0) || !std::isfinite(replay_horizon)) {
    return fail("a replay horizon >= 0 s, got " + Scientific(replay_horizon));
  }
  if (replay_horizon > 0.0 && !replay) {
    return fail("the replay measured with a replay horizon");
  }
  return true;
}

const char* RefineStopName(RefineStop stop) {
  static const NameTable<RefineStop> names(
      {{RefineStop::kTolerance, "tolerance reached"},
       {RefineStop::kMaxPasses, "pass budget used up"},
       {RefineStop::kMaxKnots, "knot budget exceeded"},
       {RefineStop::kMaxWallTime, "wall-time budget used up"},
       {RefineStop::kSolverFailure, "solver failure"},
       {RefineStop::kNoProgress, "no refinement possible"},
       {RefineStop::kErrorFailure, "error not computable"}});
  return names.Name(stop);
}

std::string RefinePass::DegreeDistribution() const {
  std::map<int, int> counts;
  for (int d : mesh.mesh.degrees) ++counts[d];
  std::string text;
  for (const auto& [degree, count] : counts) {
    if (!text.empty()) text += ' ';
    text += std::to_string(degree) + ":" + std::to_string(count);
  }
  return text;
}

RefinableMesh MeshOf(const Transcription& transcription) {
  RefinableMesh mesh;
  mesh.mesh.scheme = transcription.scheme().name();
  mesh.mesh.fractions = transcription.mesh();
  mesh.mesh.degrees = transcription.degrees();
  return mesh;
}

bool EndsAfterPass(const RefinePass& record, const RefineOptions& options,
                   double elapsed, RefineResult* result) {
  const std::string where = "pass " + std::to_string(record.pass) + ": ";
  const bool absolute = !options.absolute_tolerance.empty();
  const bool replay_goal = options.replay_horizon > 0.0;
  const double tol = absolute || replay_goal ? 1.0 : options.settings.tol;
  // "max relative eta 2e-3 > tol 1e-3", "max eta / bound 2.1 > 1",
  // "max e_k 2.1 > 1, the replay within 1 cm / 1 deg for 0.04 s of 0.17 s".
  auto compared = [&](const char* relation) {
    std::string text =
        std::string(replay_goal ? "max e_k "
                    : absolute  ? "max eta / bound "
                                : "max relative eta ") +
        Scientific(record.max_error) + relation +
        (absolute || replay_goal ? "1" : "tol " + Scientific(tol));
    if (replay_goal) {
      text += ", the replay within 1 cm / 1 deg for " +
              Scientific(record.replay_hold) + " s of " +
              Scientific(options.replay_horizon) + " s";
    }
    return text;
  };
  const bool replay_holds =
      !replay_goal || record.replay_hold >= options.replay_horizon;
  if (std::isnan(record.max_error)) {
    result->stop = RefineStop::kErrorFailure;
    result->stop_detail = where + "non-finite eta";
  } else if (record.max_error <= tol && replay_holds) {
    result->stop = RefineStop::kTolerance;
    result->stop_detail = where + compared(" <= ");
  } else if (record.max_error <= tol) {
    // Every segment within R1-R2 while the replay leaves its thresholds
    // early: the error model asks for nothing more.
    result->stop = RefineStop::kNoProgress;
    result->stop_detail =
        where + compared(" <= ") + ": every segment within its replay bound";
  } else if (record.pass + 1 >= options.max_passes) {
    result->stop = RefineStop::kMaxPasses;
    result->stop_detail = where + compared(" > ") + " after " +
                          std::to_string(options.max_passes) + " passes";
  } else if (options.max_wall_time > 0.0 && elapsed >= options.max_wall_time) {
    result->stop = RefineStop::kMaxWallTime;
    result->stop_detail = where + Scientific(elapsed) +
                          " s >= " + Scientific(options.max_wall_time) + " s";
  } else {
    return false;
  }
  return true;
}

void CheckRefineOptions(const TaskSpec& task, const RefineOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    ThrowInputError(task.source, 0, "refine", "expected " + why);
  }
  CheckAbsoluteTolerance(task, options);
  const TranscriptionOptions& horizon = task.transcription;
  const double longest = !horizon.free_final_time ? horizon.duration
                         : horizon.max_duration > 0
                             ? horizon.max_duration
                             : std::numeric_limits<double>::infinity();
  if (options.replay_horizon > longest) {
    ThrowInputError(task.source, 0, "refine.replay_horizon",
                    "expected at most the task's horizon " +
                        Scientific(longest) + " s, got " +
                        Scientific(options.replay_horizon) + " s");
  }
}

RefineResult RefineTask(const TaskSpec& task, const RefineOptions& options,
                        const RefineCallbacks& callbacks) {
  CheckRefineOptions(task, options);
  const auto strategy = FindRefinementStrategy(options.strategy);
  const auto start = std::chrono::steady_clock::now();
  std::function<TaskSolution(const TaskSpec&)> solve_initial =
      callbacks.solve_initial;
  if (!solve_initial) {
    solve_initial = [&](const TaskSpec& t) {
      return SolveTask(t, callbacks.on_stage);
    };
  }
  auto solve_on_mesh = callbacks.solve_on_mesh;
  if (!solve_on_mesh) {
    solve_on_mesh = [&](const TaskSpec& t, const TaskMesh& m,
                        const MeshWarmStart& warm, HomotopyPlan plan) {
      return SolveTaskOnMesh(t, m, warm, plan, callbacks.on_stage);
    };
  }

  RefineResult result;
  // The task later passes solve: `task`, or its scheduled form once
  // polished.
  TaskSpec active = task;
  const bool polish = options.polish && EnabledContactCount(task) > 0;
  TaskSolution solution = solve_initial(task);
  TaskSolution latest;   // the last converged pass's solution
  int latest_pass = -1;  // its index in result.passes
  // The strategy's settings; a retried pass halves their knot budget.
  // With absolute bounds or a replay goal e_k is already normalized:
  // tol = 1.
  StrategySettings settings = options.settings;
  if (!options.absolute_tolerance.empty() || options.replay_horizon > 0.0) {
    settings.tol = 1.0;
  }
  auto solve_from_latest = [&](const TaskMesh& mesh) {
    return SolveRefinedMesh(solve_on_mesh, active, options, latest,
                            result.passes[latest_pass],
                            static_cast<int>(result.passes.size()), mesh);
  };
  std::string strategy_name = "initial";
  std::string refinement = "the task's mesh";
  std::vector<SegmentOrigin> origins;
  for (int pass = 0;; ++pass) {
    const auto measure_start = std::chrono::steady_clock::now();
    RefinePass record =
        RecordSolve(pass, strategy_name, refinement, origins, solution);
    if (record.converged) {
      Measure(active, options, *solution.trajectory, &record);
      AdoptSolvedKnotTimes(solution, &active);
    }
    record.wall_time = solution.wall_time + SecondsSince(measure_start);
    result.passes.push_back(record);
    if (callbacks.on_pass) callbacks.on_pass(record, solution, result.passes);
    const std::string where = "pass " + std::to_string(pass) + ": ";
    if (!record.converged && latest_pass >= 0 && strategy_name != "polish") {
      if (std::optional<RefinementPlan> plan = RetryOfFailedPass(
              *strategy, options, SecondsSince(start),
              result.passes[latest_pass], record, &settings, &refinement)) {
        origins = plan->next.origins;
        solution = solve_from_latest(plan->next.mesh);
        continue;
      }
    }
    if (!record.converged) {
      result.stop = RefineStop::kSolverFailure;
      result.stop_detail =
          where + "Ipopt " + record.status + " after " +
          std::to_string(record.iterations) + " iterations" +
          (result.best_pass >= 0
               ? "; the result is pass " + std::to_string(result.best_pass)
               : "; no pass converged");
      break;
    }
    // Later passes go on from this one; the result is the most accurate.
    latest = std::move(solution);
    latest_pass = static_cast<int>(result.passes.size()) - 1;
    if (BestPass(result.passes) == pass) {
      result.best_pass = pass;
      result.best = latest;
    }
    if (pass == 0 && polish && options.max_passes > 1) {
      Polish polished = PolishPass(active, *latest.trajectory, options,
                                   callbacks.on_stage, &refinement);
      active = std::move(polished.task);
      strategy_name = "polish";
      solution = std::move(polished.solution);
      continue;
    }
    if (EndsAfterPass(record, options, SecondsSince(start), &result)) break;
    const RefinementPlan plan =
        strategy->Refine(record.mesh, record.segment_error, settings);
    if (plan.next.knots() > options.max_knots) {
      result.stop = RefineStop::kMaxKnots;
      result.stop_detail = where + "the next mesh has " +
                           std::to_string(plan.next.knots()) + " knots > " +
                           std::to_string(options.max_knots);
      break;
    }
    if (SameMesh(plan.next.mesh, record.mesh.mesh)) {
      result.stop = RefineStop::kNoProgress;
      result.stop_detail = where + "the strategy left the mesh unchanged";
      break;
    }
    strategy_name = options.strategy;
    refinement = plan.Describe();
    origins = plan.next.origins;
    solution = solve_from_latest(plan.next.mesh);
  }
  NameTheBestPass(options, &result);
  result.wall_time = SecondsSince(start);
  return result;
}

int BestPass(const std::vector<RefinePass>& passes) {
  int best = -1;
  for (const RefinePass& p : passes) {
    if (!p.converged || std::isnan(p.max_error)) continue;
    if (best < 0 || p.max_error <= passes[best].max_error) {
      best = p.pass;
    }
  }
  return best;
}

std::string RefinementCsv(const DynamicsModel& model,
                          const std::vector<RefinePass>& passes) {
  const std::vector<std::string> units = integrators::EtaUnits(model);
  const std::vector<std::string> groups = DistinctStateUnits(model);
  std::vector<std::string> header = {
      "pass",         "strategy",   "scheme",
      "knots",        "segments",   "variables",
      "degrees",      "refinement", "max_relative_eta [-]",
      "max_error [-]"};
  for (const std::string& unit : groups) {
    header.push_back("max_eta." + UnitToken(unit) + " [" + unit + "]");
  }
  for (const std::string& unit : groups) {
    header.push_back("max_replay_drift." + UnitToken(unit) + " [" + unit + "]");
  }
  for (const char* name :
       {"replay_status", "replay_hold [s]", "replay_growth [1/s]", "iterations",
        "status", "converged", "objective", "cpu_time [s]", "wall_time [s]"}) {
    header.push_back(name);
  }
  std::string text = CsvLine(header);
  for (const RefinePass& p : passes) {
    std::vector<std::string> row = {std::to_string(p.pass),
                                    p.strategy,
                                    p.mesh.mesh.scheme,
                                    std::to_string(p.mesh.knots()),
                                    std::to_string(p.mesh.segments()),
                                    std::to_string(p.variables),
                                    p.DegreeDistribution(),
                                    p.refinement,
                                    FormatCsvNumber(p.max_relative_eta),
                                    FormatCsvNumber(p.max_error)};
    for (const std::string& unit : groups) {
      row.push_back(FormatCsvNumber(MaxOverUnit(p.max_eta, units, unit)));
    }
    for (const std::string& unit : groups) {
      row.push_back(
          FormatCsvNumber(MaxOverUnit(p.max_replay_drift, units, unit)));
    }
    row.push_back(p.replay_status.empty() ? "-" : p.replay_status);
    row.push_back(FormatCsvNumber(p.replay_hold));
    row.push_back(FormatCsvNumber(p.replay_growth));
    row.push_back(std::to_string(p.iterations));
    row.push_back(p.status);
    row.push_back(p.converged ? "true" : "false");
    row.push_back(FormatCsvNumber(p.objective));
    row.push_back(FormatCsvNumber(p.cpu_time));
    row.push_back(FormatCsvNumber(p.wall_time));
    text += CsvLine(row);
  }
  return text;
}

void WriteRefinePass(const TaskSpec& task, const std::string& directory,
                     const RefinePass& pass, const TaskSolution& solution,
                     const std::vector<RefinePass>& passes) {
  namespace fs = std::filesystem;
  // WriteSolution names the pass's own scheme (hp may have changed it).
  const std::string number = std::to_string(pass.pass);
  const fs::path result = !pass.converged
                              ? fs::path(directory) / ("failed_pass_" + number)
                          : BestPass(passes) == pass.pass
                              ? fs::path(directory)
                              : fs::path(directory) / ("pass_" + number);
  WriteSolution(task, solution, result.string());
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    ThrowInputError(directory, 0, "--out",
                    "cannot create the directory: " + error.message());
  }
  WriteFileAtomically(fs::path(directory) / "refinement.csv",
                      RefinementCsv(*task.model, passes));
  // A polished pass's contact schedule beside its result (a failed one's
  // too, to edit and impose with --schedule).
  if (solution.transcription != nullptr && solution.trajectory.has_value()) {
    const ContactSchedule& schedule =
        solution.transcription->options().contact.schedule;
    if (!schedule.empty()) {
      WriteFileAtomically(
          result / "schedule.csv",
          ScheduleCsv(schedule, solution.trajectory->end_time() -
                                    solution.trajectory->start_time()));
    }
  }
}

}  // namespace workbench::meshrefine
