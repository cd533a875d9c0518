#include "workbench/task/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/guess/physics_guess.h"
#include "workbench/io/trajectory_file.h"

namespace workbench {
namespace {

bool IsFree(const StateBox& box, int i) {
  return box.lower.size() == 0 ||
         (std::isinf(box.lower[i]) && std::isinf(box.upper[i]));
}

Eigen::VectorXd Nominal(const StateBox& box, int nx) {
  return box.nominal.size() == nx ? box.nominal : Eigen::VectorXd::Zero(nx);
}

TrajectorySample Lerp(const TrajectorySample& a, const TrajectorySample& b,
                      double w) {
  TrajectorySample s;
  s.x = (1 - w) * a.x + w * b.x;
  s.u = (1 - w) * a.u + w * b.u;
  s.lambda = (1 - w) * a.lambda + w * b.lambda;
  return s;
}

// Completes xdot: (v, 0) for mechanical models, `slope` for first-order.
void FillRates(const DynamicsModel& model, const Eigen::VectorXd& slope,
               TrajectorySample* s) {
  const int nq = model.position_size();
  const int nx = model.state_size();
  s->xdot = Eigen::VectorXd::Zero(nx);
  if (nq > 0) {
    s->xdot.head(nq) = s->x.tail(nq);
  } else {
    s->xdot = slope;
  }
}

void AddNoise(const TaskSpec& task, const Transcription& tr,
              Eigen::VectorXd* z) {
  if (task.guess.noise <= 0.0) return;
  std::mt19937 rng(task.guess.seed);
  std::normal_distribution<double> normal(0.0, task.guess.noise);
  const int nu = tr.model().control_size();
  const int ne = static_cast<int>(tr.enabled_contacts().size());
  const int force_vars = (task.transcription.contact.slip ? 3 : 2) * ne;
  for (const Transcription::PointLayout& p : tr.points()) {
    for (int i = 0; i < nu; ++i) (*z)[p.u + i] += normal(rng);
    if (p.contact >= 0) {
      for (int i = 0; i < force_vars; ++i) {
        (*z)[p.contact + i] += std::abs(normal(rng));
      }
    }
  }
  *z = z->cwiseMax(tr.nlp().variable_lower())
           .cwiseMin(tr.nlp().variable_upper());
}

}  // namespace

Transcription::Sampler MakeGuess(const TaskSpec& task) {
  const DynamicsModel& model = *task.model;
  const int nx = model.state_size();
  const int nu = model.control_size();
  const int nc = model.contact_count();
  const double duration = task.transcription.duration;
  const Eigen::VectorXd x0 = Nominal(task.initial, nx);
  Eigen::VectorXd x1 = Nominal(task.final, nx);
  for (int i = 0; i < nx; ++i) {
    if (IsFree(task.final, i)) x1[i] = x0[i];
  }
  if (task.guess.method == GuessMethod::kPhysics) {
    // Fitted on the first solve's mesh, then sampled by its interpolant.
    const Transcription first(task.model, FirstSolveOptions(task));
    auto fitted = std::make_shared<const CollocationTrajectory>(
        first.Unpack(FitPhysicsGuess(task, first).z));
    return [fitted](double f) {
      return fitted->Evaluate(fitted->start_time() +
                              f * (fitted->end_time() - fitted->start_time()));
    };
  }
  if (task.guess.method == GuessMethod::kFile) {
    auto file = std::make_shared<KnotSamples>(
        ReadKnotSamples(task.guess.file, model, "guess.file"));
    auto model_ptr = task.model;
    return [file, model_ptr](double f) {
      const double t = f * file->times.back();
      size_t k = 1;
      while (k + 1 < file->times.size() && file->times[k] < t) ++k;
      const double span = file->times[k] - file->times[k - 1];
      const double w =
          span > 0 ? std::clamp((t - file->times[k - 1]) / span, 0.0, 1.0) : 0;
      TrajectorySample s = Lerp(file->samples[k - 1], file->samples[k], w);
      FillRates(*model_ptr, Eigen::VectorXd::Zero(s.x.size()), &s);
      return s;
    };
  }
  const bool hold = task.guess.method == GuessMethod::kHold;
  const Eigen::VectorXd slope =
      hold ? Eigen::VectorXd::Zero(nx) : Eigen::VectorXd((x1 - x0) / duration);
  auto model_ptr = task.model;
  return [=](double f) {
    TrajectorySample s;
    s.x = hold ? x0 : Eigen::VectorXd(x0 + f * (x1 - x0));
    s.u = Eigen::VectorXd::Zero(nu);
    s.lambda = Eigen::VectorXd::Zero(2 * nc);
    FillRates(*model_ptr, slope, &s);
    return s;
  };
}

namespace {

// Ipopt's initial barrier parameter for a primal-dual warm start (its
// default 0.1 would pull the point back to the central path of a loose
// barrier). Ipopt reads it in the monotone barrier strategy only: with
// mu_strategy adaptive (the shipped tasks) the first barrier parameter is
// the oracle's, and the relaxed gait at 16, 20 and 24 knots takes the same
// iterations with mu_init 1e-6 as with 1e-4 (858, 684, 752).
constexpr const char* kWarmMuInit = "1e-4";

// Ipopt's pushes of a primal-dual warm start away from the bounds
// (warm_start_bound_push and the four like it) when the warm start is a
// converged point of this very NLP: the same mesh, degrees and scheme, at
// the homotopy value its multipliers came from, with a shared slack (an
// elastic product bound) set to its solved value (Pack sets it to twice
// the largest product). Ipopt's default 1e-3 moves every force in
// flight and every gap in contact 1e-3 inside its bound, which breaks the
// products the last epsilon allows (1e-6) by orders of magnitude: the
// shipped falling task's 60-knot solve, restarted on its own mesh, takes
// 218 iterations to come back with the default pushes and 4 with these
// (the gait's 151 and 29). On a refined mesh the new points are not at a
// solution, and pushes this small stall the interior point
// (docs/results.md), so they keep Ipopt's defaults there.
constexpr const char* kRestartPush = "1e-9";

// Complementarity excess (m x body weights, N-scaled NLP units) above which
// a warm start's contact variables are repaired: a hundred times the 1e-4
// constraint violation Ipopt accepts (constr_viol_tol), so the points of a
// converged solve stay as they are.
constexpr double kContactRepairTolerance = 1e-2;

// Rows a stage whose elastic slack missed its target reports as holding it
// up (SolveStage::slack_rows).
constexpr int kReportedSlackRows = 3;

// Values a strategy may add after the schedule when its last step misses
// the complementarity target (ContactStrategy::ExtraHomotopyValue).
constexpr int kMaxScheduleExtensions = 4;

// Slack (in units of its target) below which a converged elastic step is
// followed by the closing solve with the slack fixed at the target
// (ContactOptions::close_slack).
constexpr double kClosingRange = 10.0;
// Iterations a closing solve may take: one that converges starts next to
// a solution of a smooth NLP (25 on the sliding block of
// scheduled_strategy_test); on the perturbation's polish one that did not
// ran 1849 iterations into the 600 s CPU limit.
constexpr int kClosingIterations = 200;

// True when `trajectory` lies on the mesh of `transcription`: the same
// scheme, the same segment degrees and knot fractions t / T equal to 1e-12.
bool OnTheSameMesh(const Transcription& transcription,
                   const CollocationTrajectory& trajectory) {
  const TaskMesh mesh = MeshOfTrajectory(trajectory);
  const std::vector<double>& fractions = transcription.mesh();
  if (mesh.scheme != transcription.scheme().name() ||
      mesh.degrees != transcription.degrees() ||
      mesh.fractions.size() != fractions.size()) {
    return false;
  }
  for (size_t k = 0; k < fractions.size(); ++k) {
    if (std::abs(mesh.fractions[k] - fractions[k]) > 1e-12) return false;
  }
  return true;
}

// The record of one Ipopt solve on `transcription` (its homotopy value
// left 0): sizes, complementarity and, for a solve that failed, the row
// farthest out; for one whose slack missed its target (`met` false), the
// rows holding the slack up.
SolveStage MakeStage(const Transcription& transcription,
                     const TranscriptionOptions& options,
                     const IpoptResult& result, bool met) {
  SolveStage stage;
  stage.knots = options.mesh.empty() ? options.knots
                                     : static_cast<int>(options.mesh.size());
  stage.result = result;
  stage.closing = options.contact.close_slack;
  stage.variables = transcription.nlp().num_variables();
  stage.constraints = transcription.nlp().num_constraints();
  if (result.x.size() != transcription.nlp().num_variables()) return stage;
  stage.complementarity = transcription.Complementarity(result.x);
  const int slack = transcription.strategy_variables().slack;
  if (!result.converged) {
    stage.worst_row = transcription.LargestRowViolation(result.x);
  } else if (slack >= 0 && !met &&
             result.multipliers.size() ==
                 transcription.nlp().num_constraints()) {
    stage.slack_rows = transcription.SlackHoldingRows(
        result.x, result.multipliers, kReportedSlackRows);
  }
  return stage;
}

// Starts `settings` from the primal and dual point of `last`, a solve on
// the same NLP layout.
void WarmStartFrom(const IpoptResult& last, IpoptSettings* settings) {
  settings->x0 = last.x;
  settings->z_lower0 = last.z_lower;
  settings->z_upper0 = last.z_upper;
  settings->multipliers0 = last.multipliers;
  settings->options.insert(settings->options.begin(), {"mu_init", kWarmMuInit});
}

// Starts `settings` on `transcription` from `warm_start`, a trajectory on
// any mesh: its interpolant with the contacts repaired and the
// accelerations settled, and with `duals` its multipliers carried over.
// When it is a converged point of this very NLP at `homotopy_value`, its
// shared slack is restored and the pushes are kRestartPush.
void StartFrom(const MeshWarmStart& warm_start, bool duals,
               double homotopy_value, const Transcription& transcription,
               IpoptSettings* settings) {
  const bool same_mesh = OnTheSameMesh(transcription, *warm_start.trajectory);
  settings->x0 = transcription.Pack(*warm_start.trajectory, same_mesh);
  // Interpolated contact states at new points disagree with their own
  // gaps and slip speeds (Transcription::ProjectContacts).
  transcription.ProjectContacts(&settings->x0, kContactRepairTolerance);
  transcription.SettleAccelerations(&settings->x0);
  if (!duals || !warm_start.has_multipliers()) return;
  const Transcription::Multipliers m =
      transcription.ImportMultipliers(*warm_start.multipliers);
  settings->z_lower0 = m.z_lower;
  settings->z_upper0 = m.z_upper;
  settings->multipliers0 = m.constraints;
  auto& options = settings->options;
  options.insert(options.begin(), {"mu_init", kWarmMuInit});
  const int slack = transcription.strategy_variables().slack;
  if (homotopy_value != warm_start.multipliers->homotopy ||
      (slack >= 0 && warm_start.shared_slack < 0.0) || !same_mesh) {
    return;
  }
  if (slack >= 0) settings->x0[slack] = warm_start.shared_slack;
  // The task's own options come later and win.
  for (const char* push :
       {"warm_start_bound_push", "warm_start_bound_frac",
        "warm_start_slack_bound_push", "warm_start_slack_bound_frac",
        "warm_start_mult_bound_push"}) {
    options.insert(options.begin(), {push, kRestartPush});
  }
}

// Appends `stage` (the solve `result` on `transcription`) to `solution`:
// its iterate becomes the solution's trajectory, and a converged one the
// last converged stage with its multipliers. A closing stage that failed
// leaves the solution at the stage before it, which the homotopy goes on
// from.
void RecordStage(std::shared_ptr<const Transcription> transcription,
                 const IpoptResult& result, const SolveStage& stage,
                 TaskSolution* solution,
                 const std::function<void(const SolveStage&)>& on_stage) {
  solution->stages.push_back(stage);
  const int n = transcription->nlp().num_variables();
  const bool kept = result.converged || !stage.closing;
  if (kept && result.x.size() == n) {
    solution->trajectory = transcription->Unpack(result.x);
    solution->z = result.x;
  }
  if (result.converged && solution->trajectory.has_value()) {
    solution->converged_stage = static_cast<int>(solution->stages.size()) - 1;
    solution->converged_trajectory = solution->trajectory;
    solution->converged_multipliers.reset();
    if (result.z_lower.size() == n && result.z_upper.size() == n &&
        result.multipliers.size() == transcription->nlp().num_constraints()) {
      auto tracks =
          std::make_shared<MultiplierTracks>(transcription->ExportMultipliers(
              {result.z_lower, result.z_upper, result.multipliers}));
      tracks->homotopy = stage.homotopy;
      solution->converged_multipliers = std::move(tracks);
    }
  }
  if (on_stage) on_stage(stage);
  if (kept) solution->transcription = std::move(transcription);
}

// True when a converged stage on `transcription`, whose strategy closes its
// slack, left the slack above the target by at most kClosingRange times:
// close enough that the NLP with the slack fixed at the target
// (ContactOptions::close_slack) should be feasible near it.
bool WorthClosing(const Transcription& transcription,
                  const TranscriptionOptions& options,
                  const IpoptResult& last) {
  const int slack = transcription.strategy_variables().slack;
  return slack >= 0 && transcription.contact_strategy().closes_slack() &&
         !options.contact.close_slack &&
         last.x.size() == transcription.nlp().num_variables() &&
         last.x[slack] <=
             kClosingRange * options.contact.complementarity_tolerance;
}

// The solves of one mesh, the stage loop SolveTask and SolveTaskOnMesh
// share: one Ipopt solve per homotopy value in `steps` (a single solve at
// the options' own complementarity setting when `steps` is empty). The
// first is warm-started from `warm_start` (primal, through Pack), or from
// the task's guess when there is none; each next step on the same layout
// from the previous solve's primal and dual point. `first_duals`, when
// true, starts the first solve primal-dual from `warm_start`'s multipliers
// carried to this mesh. A last step whose elastic slack stopped within
// kClosingRange of its target is followed by one closing solve with the
// slack fixed there; when that fails, the weight grows from the step before
// it. Every stage is appended to `solution`, with the transcription, NLP
// vector and trajectory of the last one that returned an iterate. Stops at
// the first failure; true when every solve converged and, for a strategy
// with a slack, the last one met its complementarity target.
bool SolveMesh(const TaskSpec& task, const TranscriptionOptions& mesh_options,
               const std::vector<double>& steps,
               const MeshWarmStart& warm_start, bool first_duals,
               TaskSolution* solution,
               const std::function<void(const SolveStage&)>& on_stage) {
  // The schedule may grow: a strategy whose target is a product bound
  // (elastic) takes further values while a converged last step misses it.
  std::vector<double> schedule = steps;
  int extensions = 0;
  bool closing_tried = false;
  std::shared_ptr<const Transcription> same_layout;
  IpoptResult last;
  for (size_t h = 0; h < std::max<size_t>(schedule.size(), 1); ++h) {
    const bool last_step = h + 1 >= schedule.size();
    TranscriptionOptions options = mesh_options;
    if (!schedule.empty()) options.contact.homotopy_value = schedule[h];
    auto transcription =
        std::make_shared<const Transcription>(task.model, options);
    IpoptSettings settings = task.ipopt;
    if (same_layout != nullptr) {
      // Next homotopy step on the same layout: primal and dual warm start.
      WarmStartFrom(last, &settings);
    } else if (warm_start.trajectory.has_value()) {
      StartFrom(warm_start, first_duals, schedule.empty() ? 0.0 : schedule[h],
                *transcription, &settings);
    } else {
      if (task.guess.method == GuessMethod::kPhysics) {
        // Fitted on this very transcription: its NLP vector as is.
        PhysicsGuess physics = FitPhysicsGuess(task, *transcription);
        settings.x0 = physics.z;
        solution->physics_guess = physics.report;
      } else {
        settings.x0 = transcription->Pack(MakeGuess(task), options.duration);
      }
      AddNoise(task, *transcription, &settings.x0);
    }
    last = SolveWithIpopt(transcription->nlp(), settings);
    const ContactStrategy& strategy = transcription->contact_strategy();
    const bool met =
        last.converged &&
        last.x.size() == transcription->nlp().num_variables() &&
        strategy.MeetsTarget(options.contact,
                             transcription->strategy_variables(), last.x);
    SolveStage stage = MakeStage(*transcription, options, last, met);
    stage.homotopy = schedule.empty() ? 0.0 : schedule[h];
    const bool closing = last.converged && last_step && !met &&
                         !closing_tried &&
                         WorthClosing(*transcription, options, last);
    // The strategy extended its schedule as far as it may and its slack is
    // still above the target (a strategy whose schedule ends by design,
    // elastic_relaxed at its last bound, never extends).
    stage.target_missed = last.converged && last_step && !met && !closing &&
                          extensions >= kMaxScheduleExtensions &&
                          transcription->strategy_variables().slack >= 0;
    RecordStage(transcription, last, stage, solution, on_stage);
    same_layout = transcription;
    if (!last.converged || stage.target_missed) return false;
    // A strategy with a variable relaxation (elastic) may reach the
    // complementarity target before the schedule ends...
    if (!last_step && met) return true;
    if (closing) {
      // ...or be close enough to fix its slack there...
      closing_tried = true;
      TranscriptionOptions closed = options;
      closed.contact.close_slack = true;
      auto closed_transcription =
          std::make_shared<const Transcription>(task.model, closed);
      IpoptSettings closed_settings = task.ipopt;
      closed_settings.max_iterations =
          std::min(closed_settings.max_iterations, kClosingIterations);
      WarmStartFrom(last, &closed_settings);
      const IpoptResult result =
          SolveWithIpopt(closed_transcription->nlp(), closed_settings);
      SolveStage closed_stage =
          MakeStage(*closed_transcription, closed, result, result.converged);
      closed_stage.homotopy = stage.homotopy;
      RecordStage(closed_transcription, result, closed_stage, solution,
                  on_stage);
      if (result.converged) return true;
      if (extensions >= kMaxScheduleExtensions) {
        solution->stages[solution->stages.size() - 2].target_missed = true;
        return false;
      }
    }
    // ...or need more of it.
    if (last_step && !met && extensions < kMaxScheduleExtensions) {
      if (const std::optional<double> next =
              strategy.ExtraHomotopyValue(schedule)) {
        schedule.push_back(*next);
        ++extensions;
      }
    }
  }
  return true;
}

// Every stage converged (a failed closing solve aside: the homotopy went
// on from the step before it), and the last one met its target.
bool StagesConverged(const std::vector<SolveStage>& stages) {
  if (stages.empty()) return false;
  for (const SolveStage& stage : stages) {
    if (!stage.result.converged && !stage.closing) return false;
  }
  return stages.back().result.converged && !stages.back().target_missed;
}

// The value a solve that goes straight to the end of the homotopy
// `steps` starts at: the last step, or the weight the warm start's solve
// ended at when its strategy extended the schedule past that step (elastic,
// ContactStrategy::ExtraHomotopyValue), where the warm start's multipliers
// fit (at the last step they would not: the product rows' multipliers sum
// to the weight, so the first solve would start primal only).
double ReentryAtTheWarmStartsEnd(const TaskSpec& task,
                                 const std::vector<double>& steps,
                                 const MeshWarmStart& warm_start) {
  const double last = steps.back();
  if (!warm_start.has_multipliers()) return last;
  const double ended_at = warm_start.multipliers->homotopy;
  const std::optional<double> extension =
      ContactStrategyOf(task.transcription.contact, task.source)
          .ExtraHomotopyValue(steps);
  const bool past_the_end =
      extension.has_value() &&
      (*extension > last ? ended_at > last : ended_at < last);
  return past_the_end ? ended_at : last;
}

bool HasHomotopy(const TaskSpec& task) {
  return !task.homotopy.empty() &&
         ContactStrategyOf(task.transcription.contact, task.source)
             .has_homotopy();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

TaskSolution SolveTask(const TaskSpec& task,
                       const std::function<void(const SolveStage&)>& on_stage) {
  TaskSolution solution;
  const auto start = std::chrono::steady_clock::now();
  const bool has_homotopy = HasHomotopy(task);
  for (size_t s = 0; s < task.knots.size(); ++s) {
    const bool last_mesh = s + 1 == task.knots.size();
    TranscriptionOptions options = task.transcription;
    options.knots = task.knots[s];
    options.mesh.clear();
    options.degrees.clear();
    // The last mesh runs the whole homotopy; coarse meshes of a homotopy
    // solve at its first, loosest step.
    std::vector<double> steps;
    if (has_homotopy) {
      steps = last_mesh ? task.homotopy
                        : std::vector<double>{task.homotopy.front()};
    }
    const MeshWarmStart warm_start(solution.trajectory);
    if (!SolveMesh(task, options, steps, warm_start, false, &solution,
                   on_stage)) {
      break;
    }
  }
  solution.converged = StagesConverged(solution.stages);
  solution.wall_time = SecondsSince(start);
  return solution;
}

MeshWarmStart MeshWarmStart::FromSolution(const TaskSolution& solution) {
  if (!solution.converged_trajectory.has_value()) {
    return MeshWarmStart(solution.trajectory);
  }
  MeshWarmStart warm(solution.converged_trajectory);
  warm.multipliers = solution.converged_multipliers;
  if (solution.converged_stage >= 0) {
    warm.shared_slack =
        solution.stages[solution.converged_stage].complementarity.slack;
  }
  return warm;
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

TranscriptionOptions OptionsOnMesh(const TaskSpec& task, const TaskMesh& mesh) {
  TranscriptionOptions options = task.transcription;
  if (!mesh.scheme.empty()) options.scheme = mesh.scheme;
  options.mesh = mesh.fractions;
  options.degrees = mesh.degrees;
  options.knots = static_cast<int>(mesh.fractions.size());
  return options;
}

HomotopyPlan WithoutFallback(HomotopyPlan plan) {
  if (plan == HomotopyPlan::kLastStepThenAll) return HomotopyPlan::kLastStep;
  if (plan == HomotopyPlan::kReentryThenAll) return HomotopyPlan::kReentry;
  return plan;
}

TaskSolution SolveTaskOnMesh(
    const TaskSpec& task, const TaskMesh& mesh, const MeshWarmStart& warm_start,
    HomotopyPlan plan, const std::function<void(const SolveStage&)>& on_stage) {
  TaskSolution solution;
  const auto start = std::chrono::steady_clock::now();
  const TranscriptionOptions options = OptionsOnMesh(task, mesh);
  std::vector<double> all_steps;
  if (HasHomotopy(task)) all_steps = task.homotopy;
  // Without a warm start the homotopy cannot be shortened.
  if (!warm_start.trajectory.has_value()) plan = HomotopyPlan::kAllSteps;
  std::vector<double> first_try = all_steps;
  const bool reentry =
      plan == HomotopyPlan::kReentryThenAll || plan == HomotopyPlan::kReentry;
  if (reentry) {
    if (!IsHomotopyValue(all_steps, task.refine.reentry)) {
      ThrowInputError(task.source, 0, "refine.reentry",
                      "expected one of the task's homotopy values, got " +
                          FormatCsvNumber(task.refine.reentry));
    }
    first_try.assign(
        std::find(all_steps.begin(), all_steps.end(), task.refine.reentry),
        all_steps.end());
  } else if (plan != HomotopyPlan::kAllSteps && !all_steps.empty()) {
    first_try = {ReentryAtTheWarmStartsEnd(task, all_steps, warm_start)};
  }
  const bool shortened = first_try.size() < all_steps.size();
  // The multipliers fit a first solve at the homotopy value they came from;
  // a re-entry starts from them at its looser value too.
  const double first_value = first_try.empty() ? 0.0 : first_try.front();
  const bool first_duals =
      warm_start.has_multipliers() &&
      (first_value == warm_start.multipliers->homotopy || reentry);
  solution.converged = SolveMesh(task, options, first_try, warm_start,
                                 first_duals, &solution, on_stage);
  if (!solution.converged && shortened &&
      (plan == HomotopyPlan::kLastStepThenAll ||
       plan == HomotopyPlan::kReentryThenAll)) {
    // Fallback: the whole homotopy from the same warm start, primal only.
    solution.converged = SolveMesh(task, options, all_steps, warm_start, false,
                                   &solution, on_stage);
  }
  solution.wall_time = SecondsSince(start);
  return solution;
}

}  // namespace workbench
