#include "workbench/task/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/guess/physics_guess.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

bool IsFree(const StateBox& box, int i) {
  return box.lower.size() == 0 ||
         (std::isinf(box.lower[i]) && std::isinf(box.upper[i]));
}

Eigen::VectorXd Nominal(const StateBox& box, int nx) {
  return box.nominal.size() == nx ? box.nominal : Eigen::VectorXd::Zero(nx);
}

// Knot rows of a trajectory.csv written by WriteSolution, as samples.
struct FileGuess {
  std::vector<double> times;
  std::vector<TrajectorySample> samples;
};

FileGuess ReadTrajectoryCsv(const std::string& path,
                            const DynamicsModel& model) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, 0, "guess.file", "cannot read the file");
  std::string header_line;
  std::getline(in, header_line);
  std::vector<std::string> header;
  {
    std::stringstream ss(header_line);
    std::string field;
    while (std::getline(ss, field, ',')) {
      header.push_back(field.substr(0, field.find(" [")));
    }
  }
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    ThrowInputError(path, 1, name, "expected a column '" + name + "'");
  };
  const int t_col = column("t");
  const int kind_col = column("point");
  std::vector<int> x_cols, u_cols, ln_cols, lt_cols;
  for (const std::string& n : model.StateNames()) x_cols.push_back(column(n));
  for (const std::string& n : model.ControlNames()) u_cols.push_back(column(n));
  if (const MultibodyModel* mb = model.multibody()) {
    for (const auto& c : mb->contacts()) {
      ln_cols.push_back(column("lambda_n." + c.name));
      lt_cols.push_back(column("lambda_t." + c.name));
    }
  }
  FileGuess guess;
  std::string line;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    if (fields.size() != header.size()) {
      ThrowInputError(path, line_number, "",
                      "expected " + std::to_string(header.size()) + " fields");
    }
    if (fields[kind_col] != "knot") continue;
    auto number = [&](int col) {
      try {
        return std::stod(fields[col]);
      } catch (const std::exception&) {
        ThrowInputError(path, line_number, header[col], "expected a number");
      }
    };
    TrajectorySample s;
    s.x.resize(x_cols.size());
    for (size_t i = 0; i < x_cols.size(); ++i) s.x[i] = number(x_cols[i]);
    s.u.resize(u_cols.size());
    for (size_t i = 0; i < u_cols.size(); ++i) s.u[i] = number(u_cols[i]);
    const int nc = static_cast<int>(ln_cols.size());
    s.lambda.resize(2 * nc);
    for (int c = 0; c < nc; ++c) {
      s.lambda[c] = number(ln_cols[c]);
      s.lambda[nc + c] = number(lt_cols[c]);
    }
    guess.times.push_back(number(t_col));
    guess.samples.push_back(s);
  }
  if (guess.times.size() < 2) {
    ThrowInputError(path, 0, "guess.file", "expected at least 2 knot rows");
  }
  return guess;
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
    auto file =
        std::make_shared<FileGuess>(ReadTrajectoryCsv(task.guess.file, model));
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
// barrier).
constexpr const char* kWarmMuInit = "1e-4";

// Complementarity excess (m x body weights, N-scaled NLP units) above which
// a warm start's contact variables are repaired: a hundred times the 1e-4
// constraint violation Ipopt accepts (constr_viol_tol), so the points of a
// converged solve stay as they are.
constexpr double kContactRepairTolerance = 1e-2;

// Values a strategy may add after the schedule when its last step misses
// the complementarity target (ContactStrategy::ExtraHomotopyValue).
constexpr int kMaxScheduleExtensions = 4;

// The solves of one mesh, the stage loop SolveTask and SolveTaskOnMesh
// share: one Ipopt solve per homotopy value in `steps` (a single solve at
// the options' own complementarity setting when `steps` is empty). The
// first is warm-started from `warm_start` (primal, through Pack), or from
// the task's guess when there is none; each next step on the same layout
// from the previous solve's primal and dual point. `first_duals`, when
// true, starts the first solve primal-dual from `warm_start`'s multipliers
// carried to this mesh. Every stage is appended
// to `solution`, with the transcription, NLP vector and trajectory of the
// last one that returned an iterate. Stops at the first failure; true when
// every solve converged.
bool SolveMesh(const TaskSpec& task, const TranscriptionOptions& mesh_options,
               const std::vector<double>& steps,
               const MeshWarmStart& warm_start, bool first_duals,
               TaskSolution* solution,
               const std::function<void(const SolveStage&)>& on_stage) {
  // The schedule may grow: a strategy whose target is a product bound
  // (elastic) takes further values while a converged last step misses it.
  std::vector<double> schedule = steps;
  int extensions = 0;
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
      settings.x0 = last.x;
      settings.z_lower0 = last.z_lower;
      settings.z_upper0 = last.z_upper;
      settings.multipliers0 = last.multipliers;
      settings.options.insert(settings.options.begin(),
                              {"mu_init", kWarmMuInit});
    } else if (warm_start.trajectory.has_value()) {
      settings.x0 = transcription->Pack(*warm_start.trajectory);
      // Interpolated contact states at new points disagree with their own
      // gaps and slip speeds (Transcription::ProjectContacts).
      transcription->ProjectContacts(&settings.x0, kContactRepairTolerance);
      transcription->SettleAccelerations(&settings.x0);
      if (first_duals && warm_start.has_multipliers()) {
        const Transcription::Multipliers m =
            transcription->ImportMultipliers(*warm_start.multipliers);
        settings.z_lower0 = m.z_lower;
        settings.z_upper0 = m.z_upper;
        settings.multipliers0 = m.constraints;
        settings.options.insert(settings.options.begin(),
                                {"mu_init", kWarmMuInit});
      }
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
    SolveStage stage;
    stage.knots = options.mesh.empty() ? options.knots
                                       : static_cast<int>(options.mesh.size());
    stage.homotopy = schedule.empty() ? 0.0 : schedule[h];
    stage.result = last;
    stage.variables = transcription->nlp().num_variables();
    stage.constraints = transcription->nlp().num_constraints();
    if (last.x.size() == transcription->nlp().num_variables()) {
      stage.complementarity = transcription->Complementarity(last.x);
      solution->trajectory = transcription->Unpack(last.x);
      solution->z = last.x;
    }
    solution->stages.push_back(stage);
    if (last.converged && solution->trajectory.has_value()) {
      solution->converged_stage = static_cast<int>(solution->stages.size()) - 1;
      solution->converged_trajectory = solution->trajectory;
      solution->converged_multipliers.reset();
      const int n = transcription->nlp().num_variables();
      if (last.z_lower.size() == n && last.z_upper.size() == n &&
          last.multipliers.size() == transcription->nlp().num_constraints()) {
        auto tracks =
            std::make_shared<MultiplierTracks>(transcription->ExportMultipliers(
                {last.z_lower, last.z_upper, last.multipliers}));
        tracks->homotopy = stage.homotopy;
        solution->converged_multipliers = std::move(tracks);
      }
    }
    if (on_stage) on_stage(stage);
    solution->transcription = transcription;
    same_layout = transcription;
    if (!last.converged) return false;
    const ContactStrategy& strategy = transcription->contact_strategy();
    const bool met = strategy.MeetsTarget(
        options.contact, transcription->strategy_variables(), last.x);
    // A strategy with a variable relaxation (elastic) may reach the
    // complementarity target before the schedule ends...
    if (!last_step && met) return true;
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
  solution.converged =
      !solution.stages.empty() &&
      std::all_of(solution.stages.begin(), solution.stages.end(),
                  [](const SolveStage& st) { return st.result.converged; });
  solution.wall_time = SecondsSince(start);
  return solution;
}

MeshWarmStart MeshWarmStart::FromSolution(const TaskSolution& solution) {
  if (!solution.converged_trajectory.has_value()) {
    return MeshWarmStart(solution.trajectory);
  }
  MeshWarmStart warm(solution.converged_trajectory);
  warm.multipliers = solution.converged_multipliers;
  return warm;
}

TranscriptionOptions OptionsOnMesh(const TaskSpec& task, const TaskMesh& mesh) {
  TranscriptionOptions options = task.transcription;
  if (!mesh.scheme.empty()) options.scheme = mesh.scheme;
  options.mesh = mesh.fractions;
  options.degrees = mesh.degrees;
  options.knots = static_cast<int>(mesh.fractions.size());
  return options;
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
  if (plan == HomotopyPlan::kReentryThenAll) {
    if (!IsHomotopyValue(all_steps, task.refine.reentry)) {
      ThrowInputError(task.source, 0, "refine.reentry",
                      "expected one of the task's homotopy values, got " +
                          FormatCsvNumber(task.refine.reentry));
    }
    first_try.assign(
        std::find(all_steps.begin(), all_steps.end(), task.refine.reentry),
        all_steps.end());
  } else if (plan != HomotopyPlan::kAllSteps && !all_steps.empty()) {
    first_try = {all_steps.back()};
  }
  const bool shortened = first_try.size() < all_steps.size();
  // The multipliers fit a first solve at the homotopy value they came from;
  // a re-entry starts from them at its looser value too.
  const double first_value = first_try.empty() ? 0.0 : first_try.front();
  const bool first_duals = warm_start.has_multipliers() &&
                           (first_value == warm_start.multipliers->homotopy ||
                            plan == HomotopyPlan::kReentryThenAll);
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

namespace {

// "rad/s" -> "rad/s^2", "m/s" -> "m/s^2", other units U -> "U/s".
std::string AccelerationUnit(const std::string& velocity_unit) {
  if (velocity_unit == "rad/s") return "rad/s^2";
  if (velocity_unit == "m/s") return "m/s^2";
  return velocity_unit + "/s";
}

std::vector<std::string> Header(const DynamicsModel& model, bool points) {
  std::vector<std::string> h = {"t [s]"};
  if (points) {
    h.push_back("point");
    h.push_back("segment");
  }
  const std::vector<std::string> names = model.StateNames();
  const std::vector<std::string> units = model.StateUnits();
  for (size_t i = 0; i < names.size(); ++i) {
    h.push_back(names[i] + " [" + units[i] + "]");
  }
  const int nq = model.position_size();
  const int nx = model.state_size();
  if (nq > 0) {
    for (int i = nq; i < nx; ++i) {
      h.push_back("a." + names[i].substr(2) + " [" +
                  AccelerationUnit(units[i]) + "]");
    }
  } else {
    for (int i = 0; i < nx; ++i) {
      h.push_back("xdot." + names[i] + " [" + units[i] + "/s]");
    }
  }
  const std::vector<std::string> cn = model.ControlNames();
  const std::vector<std::string> cu = model.ControlUnits();
  for (size_t i = 0; i < cn.size(); ++i)
    h.push_back(cn[i] + " [" + cu[i] + "]");
  if (const MultibodyModel* mb = model.multibody()) {
    for (const auto& c : mb->contacts()) {
      h.push_back("lambda_n." + c.name + " [N]");
      h.push_back("lambda_t." + c.name + " [N]");
      if (points) h.push_back("gamma." + c.name + " [m/s]");
      h.push_back("gap." + c.name + " [m]");
      h.push_back("slip." + c.name + " [m/s]");
    }
  }
  return h;
}

void AppendRow(const DynamicsModel& model, double t, const Eigen::VectorXd& x,
               const Eigen::VectorXd& xdot, const Eigen::VectorXd& u,
               const Eigen::VectorXd& lambda, const Eigen::VectorXd* gamma,
               std::vector<std::string>* row) {
  row->push_back(FormatCsvNumber(t));
  for (int i = 0; i < x.size(); ++i) row->push_back(FormatCsvNumber(x[i]));
  const int nq = model.position_size();
  const int start = nq > 0 ? nq : 0;
  for (int i = start; i < xdot.size(); ++i) {
    row->push_back(FormatCsvNumber(xdot[i]));
  }
  for (int i = 0; i < u.size(); ++i) row->push_back(FormatCsvNumber(u[i]));
  if (const MultibodyModel* mb = model.multibody()) {
    const int nc = mb->contact_count();
    const Eigen::VectorXd gap = Gap<double>(*mb, x.head(nq));
    const Eigen::VectorXd slip =
        SlipVelocity<double>(*mb, x.head(nq), x.tail(nq));
    for (int c = 0; c < nc; ++c) {
      row->push_back(FormatCsvNumber(lambda[c]));
      row->push_back(FormatCsvNumber(lambda[nc + c]));
      if (gamma != nullptr) row->push_back(FormatCsvNumber((*gamma)[c]));
      row->push_back(FormatCsvNumber(gap[c]));
      row->push_back(FormatCsvNumber(slip[c]));
    }
  }
}

const char* FormName(DynamicsForm form) {
  return form == DynamicsForm::kExplicit ? "explicit" : "implicit";
}

}  // namespace

namespace {

// trajectory.csv and dense.csv of one trajectory in `directory`.
void WriteTrajectoryFiles(const DynamicsModel& model,
                          const CollocationTrajectory& traj,
                          const std::filesystem::path& directory,
                          int samples_per_segment) {
  std::string points = CsvLine(Header(model, true));
  for (int s = 0; s < traj.segment_count(); ++s) {
    const std::vector<int>& ids = traj.segment_points()[s];
    for (size_t i = 0; i < ids.size(); ++i) {
      // Shared knots appear once: as the start of their segment, and the
      // final knot at the end of the last segment.
      if (i + 1 == ids.size() && s + 1 < traj.segment_count()) continue;
      const TrajectoryPoint& p = traj.points()[ids[i]];
      std::vector<std::string> row;
      AppendRow(model, p.time, p.x, p.xdot, p.u, p.lambda, &p.gamma, &row);
      row.insert(row.begin() + 1, std::to_string(s));
      row.insert(row.begin() + 1, p.is_knot ? "knot" : "collocation");
      points += CsvLine(row);
    }
  }
  WriteFileAtomically(directory / "trajectory.csv", points);
  std::string dense = CsvLine(Header(model, false));
  for (int s = 0; s < traj.segment_count(); ++s) {
    const double t0 = traj.knot_times()[s];
    const double t1 = traj.knot_times()[s + 1];
    const int count = samples_per_segment + (s + 1 == traj.segment_count());
    for (int k = 0; k < count; ++k) {
      const double t = t0 + (t1 - t0) * k / samples_per_segment;
      const TrajectorySample sample = traj.EvaluateOnSegment(s, t);
      std::vector<std::string> row;
      AppendRow(model, t, sample.x, sample.xdot, sample.u, sample.lambda,
                nullptr, &row);
      dense += CsvLine(row);
    }
  }
  WriteFileAtomically(directory / "dense.csv", dense);
}

}  // namespace

void WriteSolution(const TaskSpec& task, const TaskSolution& solution,
                   const std::string& directory, int samples_per_segment) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    ThrowInputError(directory, 0, "--out",
                    "cannot create the directory: " + error.message());
  }
  const DynamicsModel& model = *task.model;
  const int last_stage = static_cast<int>(solution.stages.size()) - 1;
  const bool earlier_result = !solution.converged &&
                              solution.converged_trajectory.has_value() &&
                              solution.converged_stage < last_stage;
  if (earlier_result) {
    // The usable result is the last converged stage; the failed stage's
    // iterate is kept beside it.
    WriteTrajectoryFiles(model, *solution.converged_trajectory, directory,
                         samples_per_segment);
    if (solution.trajectory.has_value()) {
      const fs::path failed = fs::path(directory) / "last_iterate";
      fs::create_directories(failed, error);
      if (error) {
        ThrowInputError(failed.string(), 0, "--out",
                        "cannot create the directory: " + error.message());
      }
      WriteTrajectoryFiles(model, *solution.trajectory, failed,
                           samples_per_segment);
    }
  } else if (solution.trajectory.has_value()) {
    WriteTrajectoryFiles(model, *solution.trajectory, directory,
                         samples_per_segment);
  }
  // The multipliers of the stage trajectory.csv holds, when it converged
  // (restarts primal-dual on any mesh); none from an older run stays.
  const fs::path multipliers_file = fs::path(directory) / "multipliers.csv";
  const bool with_multipliers = (earlier_result || solution.converged) &&
                                solution.converged_multipliers != nullptr;
  if (with_multipliers) {
    WriteFileAtomically(multipliers_file,
                        MultiplierTracksCsv(*solution.converged_multipliers));
  } else {
    fs::remove(multipliers_file, error);
  }
  nlohmann::json summary;
  summary["task"] = task.name;
  summary["task_file"] = task.source;
  summary["model"] = task.model_name;
  // The solved mesh's scheme (a refinement pass may differ from the task's).
  summary["scheme"] = solution.transcription != nullptr
                          ? solution.transcription->scheme().name()
                          : task.transcription.scheme;
  summary["dynamics_form"] = FormName(task.transcription.form);
  summary["complementarity_strategy"] = task.transcription.contact.strategy;
  summary["hessian"] = task.ipopt.exact_hessian ? "exact" : "limited-memory";
  summary["converged"] = solution.converged;
  summary["wall_time_s"] = solution.wall_time;
  // Index into "stages" of the stage trajectory.csv holds (-1: none).
  summary["result_stage"] = earlier_result || solution.converged
                                ? solution.converged_stage
                                : last_stage;
  if (with_multipliers) {
    // Their complementarity setting (epsilon or rho of that stage).
    summary["multipliers_homotopy"] = solution.converged_multipliers->homotopy;
  }
  int iterations = 0;
  double function_time = 0.0, linear_time = 0.0;
  double cpu_time = 0.0, linear_cpu = 0.0, hessian_cpu = 0.0,
         jacobian_cpu = 0.0;
  nlohmann::json stages = nlohmann::json::array();
  for (const SolveStage& st : solution.stages) {
    nlohmann::json j;
    j["knots"] = st.knots;
    j["homotopy"] = st.homotopy;
    j["status"] = st.result.status;
    j["converged"] = st.result.converged;
    j["iterations"] = st.result.iterations;
    j["objective"] = st.result.objective;
    j["max_constraint_violation"] = st.result.constraint_violation;
    j["complementarity_normal_m_N"] = st.complementarity.normal;
    j["complementarity_friction_N_m_per_s"] = st.complementarity.friction;
    j["complementarity_max_scaled"] = st.complementarity.max_scaled;
    if (st.complementarity.slack >= 0.0) {
      j["complementarity_slack"] = st.complementarity.slack;
    }
    // The objective without the strategy's own terms (penalty, slack).
    j["task_objective"] =
        st.result.objective - st.complementarity.objective_term;
    j["wall_time_s"] = st.result.wall_time;
    j["function_time_s"] = st.result.function_time;
    j["linear_solver_time_s"] = st.result.linear_solver_time;
    j["cpu_time_s"] = st.result.cpu_time;
    j["linear_solver_cpu_time_s"] = st.result.linear_solver_cpu_time;
    j["hessian_cpu_time_s"] = st.result.hessian_cpu_time;
    j["jacobian_cpu_time_s"] = st.result.jacobian_cpu_time;
    j["variables"] = st.variables;
    j["constraints"] = st.constraints;
    iterations += st.result.iterations;
    function_time += st.result.function_time;
    linear_time += st.result.linear_solver_time;
    cpu_time += st.result.cpu_time;
    linear_cpu += st.result.linear_solver_cpu_time;
    hessian_cpu += st.result.hessian_cpu_time;
    jacobian_cpu += st.result.jacobian_cpu_time;
    stages.push_back(j);
  }
  summary["stages"] = stages;
  if (solution.physics_guess.has_value()) {
    summary["guess"] = nlohmann::json::parse(solution.physics_guess->Json());
  }
  summary["iterations"] = iterations;
  summary["function_time_s"] = function_time;
  summary["linear_solver_time_s"] = linear_time;
  // Ipopt's process CPU time of all stages, and its parts.
  summary["cpu_time_s"] = cpu_time;
  summary["linear_solver_cpu_time_s"] = linear_cpu;
  summary["hessian_cpu_time_s"] = hessian_cpu;
  summary["jacobian_cpu_time_s"] = jacobian_cpu;
  if (!solution.stages.empty()) {
    const SolveStage& final_stage = solution.stages.back();
    summary["status"] = final_stage.result.status;
    summary["objective"] = final_stage.result.objective;
    summary["task_objective"] = final_stage.result.objective -
                                final_stage.complementarity.objective_term;
    summary["max_constraint_violation"] =
        final_stage.result.constraint_violation;
    summary["complementarity_normal_m_N"] = final_stage.complementarity.normal;
    summary["complementarity_friction_N_m_per_s"] =
        final_stage.complementarity.friction;
    summary["complementarity_max_scaled"] =
        final_stage.complementarity.max_scaled;
  }
  WriteFileAtomically(fs::path(directory) / "summary.json",
                      summary.dump(2) + "\n");
}

}  // namespace workbench
