#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "workbench/common/input_error.h"
#include "workbench/model/model_file.h"
#include "workbench/nlp/ipopt_solver.h"
#include "workbench/task/task.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The task-file format, every key annotated. Walker state order: q then v
// of x, y, theta, hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l.
constexpr const char* kAnnotatedExample =
    R"(# A task: one trajectory-optimization problem.
name = "gait"                      # required
description = "every key of a task file"
model = "walker"                   # shipped model name, model file path or
                                   # built-in model ("double_integrator")

[horizon]
duration = 2.0                     # s, required, > 0
free = false                       # free final time (thesis 6.2.2.2)
min = 1.0                          # s, required when free
max = 3.0                          # s, required when free

[mesh]
knots = [4, 49]                    # knots of successive warm-started solves
scheme = "trapezoidal"             # a collocation scheme name
degree = 3                         # Radau degree 1..9
form = "explicit"                  # explicit | implicit

[contact]
strategy = "relaxed"               # strict | relaxed | penalty
homotopy = [1.0, 0.1, 0.01]        # relaxation epsilons (penalty: weights)
slip = false                       # sticking contacts only
at = "knots"                       # collocation_points | knots
gap_shift = false                  # force paired with the gap at its point
disabled = ["head", "hip_l"]       # contact names of the model
force_scale = 100.0                # N per force variable, 0 = model weight

[objective]
control_weight = 10.0              # w_u per (N m)^2
force_weight = 2.0                 # w_lambda per N^2
form = "sum"                       # integral | sum
contact_weights = { head = 10.0, toe_l = 0.5 }  # others 1
control_rate_weight = 0.25         # w_du
final_state_weight = 3.0           # w_f
final_state = { x = 2.0, "v.x" = 1.0 }  # targets, others NaN (ignored)

[initial]                          # the initial-state box
pose = "standing"                  # fixes every q and v to the pose
q = { x = 0.0, theta = "pi/8" }    # fixes positions (m, rad)
v = { x = -1.0 }                   # fixes velocities (m/s, rad/s)
free = ["x", "v.theta"]            # frees entries, nominal kept
lower = { y = 0.5 }                # one side (m)
upper = { y = 2.0 }

[final]                            # without pose/q/v everything is free
lower = { x = 0.5 }                # m
upper = { "v.x" = 3.0 }            # m/s

[controls]                         # the box on the controls
effort_scale = 1.5                 # times the model's effort limits
lower = { knee_r = -60.0 }         # N m, after the scale
upper = { hip_l = inf }

[guess]
method = "hold"                    # linear | hold | file
noise = 0.01                       # standard deviation
seed = 7
file = "path/to/trajectory.csv"    # used by method = "file" only

[ipopt]
max_iter = 500
tol = 1e-6
acceptable_tol = 1e-4
hessian = "limited-memory"         # exact | limited-memory
max_wall_time = 600                # s
print_level = 5                    # 0..12
carry_hessian_shift = true
inertia_forecast = true
linear_solver = "ldl"              # ldl | mumps
options = { mu_strategy = "adaptive", bound_relax_factor = 0.0, max_soc = 2, warm_start_init_point = true }

[[perturbation]]                   # an external push
body = "upper_body"
point = [0.0, 0.1]                 # m, body frame
force = [-100.0, 0.0]              # N, world frame
start = 0.0                        # s
end = 0.1                          # s

[[perturbation]]
body = "foot_r"
force = [0.0, 50.0]                # N
end = 0.5                          # s; start 0, point [0, 0]
)";

TEST(TaskFileTest, AnnotatedExampleSetsEveryField) {
  const TaskSpec task = ParseTask(kAnnotatedExample, "gait.toml");
  EXPECT_EQ(task.name, "gait");
  EXPECT_EQ(task.description, "every key of a task file");
  EXPECT_EQ(task.source, "gait.toml");
  EXPECT_EQ(task.model_name, "walker");
  ASSERT_NE(task.model, nullptr);
  EXPECT_EQ(task.model->name(), "walker");
  const int n = task.model->state_size();
  ASSERT_EQ(n, 18);

  const TranscriptionOptions& tr = task.transcription;
  EXPECT_DOUBLE_EQ(tr.duration, 2.0);
  EXPECT_FALSE(tr.free_final_time);
  EXPECT_DOUBLE_EQ(tr.min_duration, 1.0);
  EXPECT_DOUBLE_EQ(tr.max_duration, 3.0);
  EXPECT_EQ(task.knots, (std::vector<int>{4, 49}));
  EXPECT_EQ(tr.knots, 4);
  EXPECT_TRUE(tr.mesh.empty());
  EXPECT_EQ(tr.scheme, "trapezoidal");
  EXPECT_EQ(tr.degree, 3);
  EXPECT_EQ(tr.form, DynamicsForm::kExplicit);

  EXPECT_EQ(tr.contact.strategy, "relaxed");
  EXPECT_EQ(task.homotopy, (std::vector<double>{1.0, 0.1, 0.01}));
  EXPECT_DOUBLE_EQ(tr.contact.homotopy_value.value_or(0.0),
                   1.0);  // the first step
  EXPECT_FALSE(tr.contact.slip);
  EXPECT_FALSE(tr.contact.at_collocation_points);
  EXPECT_FALSE(tr.contact.gap_shift);
  EXPECT_EQ(tr.contact.disabled, (std::vector<std::string>{"head", "hip_l"}));
  EXPECT_DOUBLE_EQ(tr.contact.force_scale, 100.0);

  const ObjectiveOptions& obj = tr.objective;
  EXPECT_DOUBLE_EQ(obj.control_weight, 10.0);
  EXPECT_DOUBLE_EQ(obj.force_weight, 2.0);
  EXPECT_FALSE(obj.integral);
  const MultibodyModel& mb = *task.model->multibody();
  ASSERT_EQ(obj.contact_weights.size(), 11u);
  for (int c = 0; c < 11; ++c) {
    const std::string& name = mb.contacts()[c].name;
    const double expected =
        name == "head" ? 10.0 : (name == "toe_l" ? 0.5 : 1.0);
    EXPECT_DOUBLE_EQ(obj.contact_weights[c], expected) << name;
  }
  EXPECT_DOUBLE_EQ(obj.control_rate_weight, 0.25);
  EXPECT_DOUBLE_EQ(obj.final_state_weight, 3.0);
  ASSERT_EQ(obj.final_state_target.size(), n);
  for (int i = 0; i < n; ++i) {
    if (i == 0) {
      EXPECT_DOUBLE_EQ(obj.final_state_target[i], 2.0);
    } else if (i == 9) {
      EXPECT_DOUBLE_EQ(obj.final_state_target[i], 1.0);
    } else {
      EXPECT_TRUE(std::isnan(obj.final_state_target[i])) << i;
    }
  }

  // Initial box: standing pose, then x = 0 (freed again), theta = pi/8,
  // v.x = -1, v.theta freed, 0.5 <= y <= 2.
  const MultibodyModel::Pose& standing = *mb.FindPose("standing");
  Eigen::VectorXd lower(n), upper(n), nominal(n);
  nominal << standing.q, standing.qd;
  nominal[2] = kPi / 8;
  nominal[9] = -1.0;
  lower = upper = nominal;
  lower[0] = lower[11] = -kInf;
  upper[0] = upper[11] = kInf;
  lower[1] = 0.5;
  upper[1] = 2.0;
  EXPECT_EQ(task.initial.lower, lower);
  EXPECT_EQ(task.initial.upper, upper);
  EXPECT_EQ(task.initial.nominal, nominal);
  EXPECT_EQ(tr.initial_lower, lower);
  EXPECT_EQ(tr.initial_upper, upper);

  // Final box: free but x >= 0.5 m and v.x <= 3 m/s.
  Eigen::VectorXd final_lower = Eigen::VectorXd::Constant(n, -kInf);
  Eigen::VectorXd final_upper = Eigen::VectorXd::Constant(n, kInf);
  Eigen::VectorXd final_nominal = Eigen::VectorXd::Zero(n);
  final_lower[0] = 0.5;
  final_nominal[0] = 0.5;  // moved into the box
  final_upper[9] = 3.0;
  EXPECT_EQ(task.final.lower, final_lower);
  EXPECT_EQ(task.final.upper, final_upper);
  EXPECT_EQ(task.final.nominal, final_nominal);
  EXPECT_EQ(tr.final_lower, final_lower);
  EXPECT_EQ(tr.final_upper, final_upper);

  // Controls hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l: Table 4.1's
  // limits (100, 50, 100 N m) times 1.5, then the two entries.
  Eigen::VectorXd u_upper(6), u_lower(6);
  u_upper << 150.0, 75.0, 150.0, kInf, 75.0, 150.0;
  u_lower << -150.0, -60.0, -150.0, -150.0, -75.0, -150.0;
  EXPECT_EQ(tr.control_lower, u_lower);
  EXPECT_EQ(tr.control_upper, u_upper);

  EXPECT_EQ(task.guess.method, GuessMethod::kHold);
  EXPECT_DOUBLE_EQ(task.guess.noise, 0.01);
  EXPECT_EQ(task.guess.seed, 7u);
  EXPECT_EQ(task.guess.file, "path/to/trajectory.csv");

  EXPECT_EQ(task.ipopt.max_iterations, 500);
  EXPECT_DOUBLE_EQ(task.ipopt.tolerance, 1e-6);
  EXPECT_DOUBLE_EQ(task.ipopt.acceptable_tolerance, 1e-4);
  EXPECT_FALSE(task.ipopt.exact_hessian);
  EXPECT_DOUBLE_EQ(task.ipopt.max_wall_time, 600.0);
  EXPECT_EQ(task.ipopt.print_level, 5);
  EXPECT_TRUE(task.ipopt.carry_hessian_shift);
  EXPECT_TRUE(task.ipopt.inertia_forecast);
  EXPECT_EQ(task.ipopt.linear_solver, "ldl");
  using Option = std::pair<std::string, std::string>;
  EXPECT_EQ(task.ipopt.options,
            (std::vector<Option>{{"mu_strategy", "adaptive"},
                                 {"bound_relax_factor", "0"},
                                 {"max_soc", "2"},
                                 {"warm_start_init_point", "yes"}}));

  ASSERT_EQ(tr.perturbations.size(), 2u);
  EXPECT_EQ(tr.perturbations[0].body, "upper_body");
  EXPECT_EQ(tr.perturbations[0].point, Eigen::Vector2d(0.0, 0.1));
  EXPECT_EQ(tr.perturbations[0].force, Eigen::Vector2d(-100.0, 0.0));
  EXPECT_DOUBLE_EQ(tr.perturbations[0].start, 0.0);
  EXPECT_DOUBLE_EQ(tr.perturbations[0].end, 0.1);
  EXPECT_EQ(tr.perturbations[1].body, "foot_r");
  EXPECT_EQ(tr.perturbations[1].point, Eigen::Vector2d::Zero());
  EXPECT_EQ(tr.perturbations[1].force, Eigen::Vector2d(0.0, 50.0));
  EXPECT_DOUBLE_EQ(tr.perturbations[1].start, 0.0);
  EXPECT_DOUBLE_EQ(tr.perturbations[1].end, 0.5);
}

TEST(TaskFileTest, DefaultsOfAMinimalTask) {
  const TaskSpec task = ParseTask(
      "name = \"m\"\nmodel = \"pendulum\"\n[horizon]\nduration = 1.5\n",
      "m.toml");
  const TranscriptionOptions defaults;
  EXPECT_EQ(task.knots, std::vector<int>{20});
  EXPECT_EQ(task.transcription.scheme, defaults.scheme);
  EXPECT_DOUBLE_EQ(task.transcription.duration, 1.5);
  EXPECT_TRUE(task.homotopy.empty());
  EXPECT_TRUE(task.transcription.objective.contact_weights.empty());
  EXPECT_EQ(task.transcription.objective.final_state_target.size(), 0);
  EXPECT_EQ(task.guess.method, GuessMethod::kLinear);
  EXPECT_TRUE(task.ipopt.options.empty());
  ASSERT_EQ(task.initial.lower.size(), 2);
  EXPECT_TRUE(std::isinf(task.initial.lower[0]));
  EXPECT_TRUE(std::isinf(task.final.upper[1]));
}

TEST(TaskFileTest, ShippedTasksLoad) {
  const std::vector<std::string> names = ShippedTaskNames();
  for (const char* expected : {"block_move", "pendulum_swing_up"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end())
        << expected;
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const TaskSpec task = LoadTask(name);
    EXPECT_EQ(task.name, name);
    ASSERT_NE(task.model, nullptr);
    EXPECT_EQ(task.initial.lower.size(), task.model->state_size());
    // By path as well as by name.
    EXPECT_EQ(LoadTask(ResolveShippedFile("tasks", name, ".toml")).name, name);
  }

  const TaskSpec block = LoadTask("block_move");
  EXPECT_EQ(block.model->name(), "double_integrator");
  EXPECT_EQ(block.knots, std::vector<int>{11});
  EXPECT_EQ(block.transcription.scheme, "hermite_simpson");
  EXPECT_EQ(block.transcription.initial_lower, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(block.transcription.initial_upper, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(block.transcription.final_lower, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(block.transcription.final_upper, Eigen::Vector2d(1.0, 0.0));
  EXPECT_DOUBLE_EQ(block.transcription.objective.control_weight, 1.0);
  EXPECT_DOUBLE_EQ(block.transcription.objective.force_weight, 0.0);
  EXPECT_EQ(block.guess.method, GuessMethod::kLinear);

  const TaskSpec swing = LoadTask("pendulum_swing_up.toml");
  EXPECT_EQ(swing.model->name(), "pendulum");
  EXPECT_EQ(swing.knots, std::vector<int>{40});
  EXPECT_EQ(swing.transcription.scheme, "trapezoidal");
  EXPECT_DOUBLE_EQ(swing.transcription.duration, 2.0);
  EXPECT_EQ(swing.transcription.contact.disabled,
            std::vector<std::string>{"tip"});
  EXPECT_EQ(swing.initial.lower, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(swing.initial.upper, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(swing.final.lower, Eigen::Vector2d(kPi, 0.0));
  EXPECT_EQ(swing.final.upper, Eigen::Vector2d(kPi, 0.0));
  EXPECT_DOUBLE_EQ(swing.transcription.objective.control_weight, 1.0);
  EXPECT_DOUBLE_EQ(swing.transcription.objective.force_weight, 0.0);
  EXPECT_EQ(swing.guess.method, GuessMethod::kLinear);
}

// The shipped block move reaches its closed-form optimum integral u^2 = 12.
TEST(TaskFileTest, ShippedBlockMoveReachesItsOptimum) {
  const TaskSpec task = LoadTask("block_move");
  const Transcription transcription(task.model, task.transcription);
  const IpoptResult result = SolveWithIpopt(transcription.nlp(), task.ipopt);
  ASSERT_TRUE(result.converged) << result.status;
  EXPECT_NEAR(result.objective, 12.0, 1e-6);
}

// The shipped swing-up solves from its linear guess within the torque limit.
TEST(TaskFileTest, ShippedPendulumSwingUpSolves) {
  const TaskSpec task = LoadTask("pendulum_swing_up");
  const double duration = task.transcription.duration;  // s
  const Transcription transcription(task.model, task.transcription);
  IpoptSettings settings = task.ipopt;
  settings.x0 = transcription.Pack(
      [&](double fraction) {
        TrajectorySample s;
        s.x = Eigen::Vector2d(fraction * kPi, kPi / duration);  // rad, rad/s
        s.xdot = Eigen::Vector2d(kPi / duration, 0.0);
        s.u = Eigen::VectorXd::Zero(1);
        s.lambda = Eigen::VectorXd::Zero(2);
        return s;
      },
      duration);
  const IpoptResult result = SolveWithIpopt(transcription.nlp(), settings);
  ASSERT_TRUE(result.converged) << result.status;
  const CollocationTrajectory trajectory = transcription.Unpack(result.x);
  const TrajectoryPoint& last = trajectory.points().back();
  EXPECT_NEAR(last.x[0], kPi, 1e-6);
  for (const TrajectoryPoint& p : trajectory.points()) {
    EXPECT_LE(std::abs(p.u[0]), 10.0 + 1e-6);  // N m
  }
}

TEST(TaskFileTest, FindBuiltinModel) {
  const auto model = FindBuiltinModel("double_integrator");
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->state_size(), 2);
  EXPECT_EQ(FindBuiltinModel("walker"), nullptr);
}

constexpr const char* kWalkerHeader =
    "name = \"box\"\nmodel = \"walker\"\n[horizon]\nduration = 1.0\n";

TEST(TaskFileTest, BoxSemantics) {
  const std::string text = std::string(kWalkerHeader) + R"([initial]
pose = "standing"
q = { hip_r = "0.9*pi", knee_l = "-pi/4" }
v = { ankle_r = 2.0 }
free = ["v", "theta", "q.knee_r"]
lower = { v.theta = -1.0, "v.ankle_l" = -inf, theta = -0.5 }
upper = { knee_r = -0.1, v = { hip_l = 4.0 } }
[final]
q = { y = 3.0 }
free = ["q"]
upper = { y = 1.0 }
)";
  const TaskSpec task = ParseTask(text, "box.toml");
  const MultibodyModel& mb = *task.model->multibody();
  const MultibodyModel::Pose& standing = *mb.FindPose("standing");
  const int n = 9;
  auto q = [&](const char* name) { return mb.FindCoordinate(name); };
  auto v = [&](const char* name) { return n + mb.FindCoordinate(name); };

  Eigen::VectorXd nominal(2 * n);
  nominal << standing.q, standing.qd;
  nominal[q("hip_r")] = 0.9 * kPi;
  nominal[q("knee_l")] = -kPi / 4;
  nominal[v("ankle_r")] = 2.0;
  Eigen::VectorXd lower = nominal, upper = nominal;
  // Every velocity freed (v.ankle_r too), then bounded on one side.
  lower.tail(n).setConstant(-kInf);
  upper.tail(n).setConstant(kInf);
  lower[v("theta")] = -1.0;
  upper[v("hip_l")] = 4.0;
  lower[q("theta")] = -0.5;
  upper[q("theta")] = kInf;
  lower[q("knee_r")] = -kInf;
  upper[q("knee_r")] = -0.1;
  EXPECT_EQ(task.initial.lower, lower);
  EXPECT_EQ(task.initial.upper, upper);
  // Nominals kept where inside the box, else moved into it (knee_r: 0 ->
  // -0.1 rad).
  nominal[q("knee_r")] = -0.1;
  EXPECT_EQ(task.initial.nominal, nominal);

  // Final: y fixed to 3, then every position freed, then y <= 1: the
  // nominal 3 m is moved to 1 m.
  EXPECT_EQ(task.final.lower, Eigen::VectorXd::Constant(2 * n, -kInf));
  Eigen::VectorXd final_upper = Eigen::VectorXd::Constant(2 * n, kInf);
  final_upper[q("y")] = 1.0;
  EXPECT_EQ(task.final.upper, final_upper);
  Eigen::VectorXd final_nominal = Eigen::VectorXd::Zero(2 * n);
  final_nominal[q("y")] = 1.0;
  EXPECT_EQ(task.final.nominal, final_nominal);
}

// Relative paths: the model and the guess file from the task file's
// directory first.
// [controls] reaches the NLP: every point's control variables carry the
// scaled effort limits (Table 4.1: hip 100, knee 50, ankle 100 N m).
TEST(TaskFileTest, ControlBoxBoundsEveryControlVariable) {
  const std::string text = std::string(kWalkerHeader) +
                           "[mesh]\nknots = 3\n[controls]\neffort_scale = 2.0\n"
                           "upper = { ankle_l = 120.0 }\n";
  const TaskSpec task = ParseTask(text, "controls.toml");
  TranscriptionOptions options = task.transcription;
  options.knots = 3;
  const Transcription tr(task.model, options);
  Eigen::VectorXd lower(6), upper(6);
  lower << -200.0, -100.0, -200.0, -200.0, -100.0, -200.0;
  upper << 200.0, 100.0, 200.0, 200.0, 100.0, 120.0;
  ASSERT_FALSE(tr.points().empty());
  for (const auto& pt : tr.points()) {
    ASSERT_GE(pt.u, 0);
    EXPECT_EQ(tr.nlp().variable_lower().segment(pt.u, 6), lower);
    EXPECT_EQ(tr.nlp().variable_upper().segment(pt.u, 6), upper);
  }
}

TEST(TaskFileTest, PathsRelativeToTheTaskFile) {
  const fs::path dir = fs::temp_directory_path() /
                       ("task_file_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  fs::copy_file(ResolveShippedFile("models", "pendulum", ".toml"),
                dir / "sub" / "rod.toml", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "guess.csv") << "t [s]\n";
  const std::string text = R"(name = "rel"
model = "sub/rod.toml"
[horizon]
duration = 1.0
[guess]
method = "file"
file = "guess.csv"
)";
  const fs::path task_path = dir / "rel.toml";
  std::ofstream(task_path) << text;
  const TaskSpec task = LoadTask(task_path.string());
  EXPECT_EQ(task.model->name(), "pendulum");
  EXPECT_EQ(task.guess.method, GuessMethod::kFile);
  EXPECT_EQ(fs::path(task.guess.file), dir / "guess.csv");
  // From elsewhere the same relative names do not resolve.
  EXPECT_THROW(ParseTask(text, "rel.toml"), InputError);
  fs::remove_all(dir);
}

struct BadCase {
  const char* name;
  std::string text;
  int line;
  std::string key;
  std::string detail = "";  // also in the message when non-empty
};

void PrintTo(const BadCase& c, std::ostream* out) { *out << c.name; }

// A valid pendulum task of 4 lines followed by `rest` from line 5.
std::string Pendulum(const std::string& rest) {
  return "name = \"bad\"\nmodel = \"pendulum\"\n[horizon]\nduration = 1.0\n" +
         rest;
}

std::string Walker(const std::string& rest) { return kWalkerHeader + rest; }

const std::vector<BadCase>& BadCases() {
  static const std::vector<BadCase> cases = {
      {"UnknownTopLevelKey",
       "name = \"x\"\nmodel = \"pendulum\"\nspeed = 3\n[horizon]\n"
       "duration = 1.0\n",
       3, "speed", "horizon"},
      {"UnknownHorizonKey", Pendulum("speed = 3\n"), 5, "horizon.speed",
       "duration"},
      {"UnknownSectionKey", Pendulum("[mesh]\nknot = 4\n"), 6, "mesh.knot",
       "knots"},
      {"SectionNotATable",
       "name = \"x\"\nmodel = \"pendulum\"\nmesh = 3\n[horizon]\n"
       "duration = 1.0\n",
       3, "mesh", "table"},
      {"TomlSyntax", Pendulum("[mesh]\nknots = [4,, 5]\n"), 6, "knots", "TOML"},
      {"MissingName", "model = \"pendulum\"\n[horizon]\nduration = 1.0\n", 1,
       "name"},
      {"MissingModel", "name = \"x\"\n[horizon]\nduration = 1.0\n", 1, "model"},
      {"UnknownModel",
       "name = \"x\"\nmodel = \"no_such_model\"\n[horizon]\nduration = 1.0\n",
       2, "model", "double_integrator"},
      {"MissingHorizon", "name = \"x\"\nmodel = \"pendulum\"\n", 1,
       "horizon.duration"},
      {"MissingDuration",
       "name = \"x\"\nmodel = \"pendulum\"\n[horizon]\nfree = false\n", 3,
       "horizon.duration"},
      {"NegativeDuration",
       "name = \"x\"\nmodel = \"pendulum\"\n[horizon]\nduration = -1.0\n", 4,
       "horizon.duration", "positive"},
      {"FreeHorizonWithoutMin",
       "name = \"x\"\nmodel = \"pendulum\"\n[horizon]\nduration = 1.0\n"
       "free = true\nmax = 2.0\n",
       3, "horizon.min"},
      {"MinAboveDuration",
       "name = \"x\"\nmodel = \"pendulum\"\n[horizon]\nduration = 1.0\n"
       "free = true\nmin = 1.5\nmax = 2.0\n",
       6, "horizon.min"},
      {"TooFewKnots", Pendulum("[mesh]\nknots = [4, 1]\n"), 6, "mesh.knots[1]",
       ">= 2"},
      {"KnotsNotInteger", Pendulum("[mesh]\nknots = 4.5\n"), 6, "mesh.knots",
       "integer"},
      {"EmptyKnots", Pendulum("[mesh]\nknots = []\n"), 6, "mesh.knots"},
      {"UnknownScheme", Pendulum("[mesh]\nscheme = \"rk4\"\n"), 6,
       "mesh.scheme", "hermite_simpson"},
      {"DegreeOutOfRange",
       Pendulum("[mesh]\nscheme = \"radau\"\ndegree = 12\n"), 7, "mesh.degree",
       "1..9"},
      {"UnknownForm", Pendulum("[mesh]\nform = \"semi\"\n"), 6, "mesh.form",
       "implicit"},
      {"UnknownStrategy", Pendulum("[contact]\nstrategy = \"soft\"\n"), 6,
       "contact.strategy", "penalty"},
      {"NonPositiveHomotopy", Pendulum("[contact]\nhomotopy = [1.0, 0.0]\n"), 6,
       "contact.homotopy[1]"},
      {"UnknownContactAt", Pendulum("[contact]\nat = \"everywhere\"\n"), 6,
       "contact.at", "collocation_points"},
      {"UnknownDisabledContact", Pendulum("[contact]\ndisabled = [\"toe\"]\n"),
       6, "contact.disabled[0]", "tip"},
      {"NegativeForceScale", Pendulum("[contact]\nforce_scale = -9.81\n"), 6,
       "contact.force_scale"},
      {"NaNWeight", Pendulum("[objective]\ncontrol_weight = nan\n"), 6,
       "objective.control_weight", "nan"},
      {"NegativeWeight", Pendulum("[objective]\nforce_weight = -1.0\n"), 6,
       "objective.force_weight", "non-negative"},
      {"NegativeContactWeight",
       Pendulum("[objective]\ncontact_weights = { tip = -2.0 }\n"), 6,
       "objective.contact_weights.tip"},
      {"UnknownContactWeight",
       Pendulum("[objective]\ncontact_weights = { toe = 2.0 }\n"), 6,
       "objective.contact_weights.toe", "tip"},
      {"UnknownObjectiveForm", Pendulum("[objective]\nform = \"max\"\n"), 6,
       "objective.form"},
      {"UnknownFinalStateEntry",
       Pendulum("[objective]\nfinal_state = { \"v.phi\" = 1.0 }\n"), 6,
       "objective.final_state.v.phi", "theta"},
      {"FinalStateWeightWithoutTarget",
       Pendulum("[objective]\nfinal_state_weight = 1.0\n"), 6,
       "objective.final_state_weight"},
      {"UnknownCoordinate", Pendulum("[initial]\nq = { phi = 1.0 }\n"), 6,
       "initial.q.phi", "theta"},
      {"BadPiExpression", Pendulum("[initial]\nq = { theta = \"pie\" }\n"), 6,
       "initial.q.theta", "pi expression"},
      {"UnknownPose", Pendulum("[initial]\npose = \"standing\"\n"), 6,
       "initial.pose", "hanging"},
      {"PoseOfAFunctorModel",
       "name = \"x\"\nmodel = \"double_integrator\"\n[horizon]\n"
       "duration = 1.0\n[initial]\npose = \"rest\"\n",
       6, "initial.pose"},
      {"UnknownFreeEntry", Pendulum("[final]\nfree = [\"v.phi\"]\n"), 6,
       "final.free[0]"},
      {"UnknownBoxKey", Pendulum("[final]\nfixed = { theta = 1.0 }\n"), 6,
       "final.fixed", "lower"},
      {"LowerAboveUpper",
       Pendulum("[final]\nlower = { theta = 2.0 }\nupper = { theta = 1.0 }\n"),
       7, "final.upper.theta", "lower <= upper"},
      {"LowerBoundInfinite", Pendulum("[initial]\nlower = { theta = inf }\n"),
       6, "initial.lower.theta"},
      {"FixedVelocityOutsideLimits",
       Pendulum("[initial]\nv = { theta = 25 }\n"), 6, "initial.v.theta",
       "limits"},
      {"FixedPositionOutsideLimits",
       Walker("[final]\npose = \"standing\"\nq = { knee_r = 0.5 }\n"), 7,
       "final.q.knee_r", "limits"},
      {"UnknownControl", Walker("[controls]\nupper = { knee = 60.0 }\n"), 6,
       "controls.upper.knee", "hip_r"},
      {"ControlLowerAboveUpper",
       Walker(
           "[controls]\nlower = { knee_r = 10.0 }\nupper = { knee_r = 5.0 }\n"),
       7, "controls.upper.knee_r", "lower <= upper"},
      {"ControlUpperMinusInfinity",
       Walker("[controls]\nupper = { knee_r = -inf }\n"), 6,
       "controls.upper.knee_r", "above -inf"},
      {"EffortScaleNotPositive", Walker("[controls]\neffort_scale = 0.0\n"), 6,
       "controls.effort_scale", "positive"},
      {"ControlNaN", Walker("[controls]\nlower = { hip_l = nan }\n"), 6,
       "controls.lower.hip_l"},
      {"UnknownGuessMethod", Pendulum("[guess]\nmethod = \"random\"\n"), 6,
       "guess.method", "linear"},
      {"FileGuessWithoutFile", Pendulum("[guess]\nmethod = \"file\"\n"), 5,
       "guess.file"},
      {"FileGuessMissingFile",
       Pendulum("[guess]\nmethod = \"file\"\nfile = \"missing.csv\"\n"), 7,
       "guess.file", "no such file"},
      {"NegativeNoise", Pendulum("[guess]\nnoise = -0.1\n"), 6, "guess.noise"},
      {"UnknownHessian", Pendulum("[ipopt]\nhessian = \"bfgs\"\n"), 6,
       "ipopt.hessian", "limited-memory"},
      {"PrintLevelOutOfRange", Pendulum("[ipopt]\nprint_level = 20\n"), 6,
       "ipopt.print_level", "0..12"},
      {"NonPositiveTolerance", Pendulum("[ipopt]\ntol = 0\n"), 6, "ipopt.tol"},
      {"CarryShiftNotBoolean", Pendulum("[ipopt]\ncarry_hessian_shift = 1\n"),
       6, "ipopt.carry_hessian_shift"},
      {"ForecastNotBoolean", Pendulum("[ipopt]\ninertia_forecast = \"yes\"\n"),
       6, "ipopt.inertia_forecast"},
      {"UnknownLinearSolver", Pendulum("[ipopt]\nlinear_solver = \"ma57\"\n"),
       6, "ipopt.linear_solver", "mumps"},
      {"LinearSolverAsOption",
       Pendulum("[ipopt]\noptions = { linear_solver = \"ma27\" }\n"), 6,
       "ipopt.options.linear_solver", "ipopt.linear_solver"},
      {"OptionArrayValue", Pendulum("[ipopt]\noptions = { foo = [1] }\n"), 6,
       "ipopt.options.foo"},
      {"OptionWithDedicatedKey",
       Pendulum("[ipopt]\noptions = { tol = 1e-3 }\n"), 6, "ipopt.options.tol",
       "ipopt.tol"},
      {"UnknownPerturbationBody",
       Pendulum("[[perturbation]]\nbody = \"arm\"\nforce = [1.0, 0.0]\n"
                "end = 0.1\n"),
       6, "perturbation[0].body", "rod"},
      {"PerturbationEndBeforeStart",
       Pendulum("[[perturbation]]\nbody = \"rod\"\nforce = [1.0, 0.0]\n"
                "start = 0.5\nend = 0.1\n"),
       9, "perturbation[0].end"},
      {"PerturbationForceNotAPair",
       Pendulum("[[perturbation]]\nbody = \"rod\"\nforce = [1.0]\nend = 0.1\n"),
       7, "perturbation[0].force"},
  };
  return cases;
}

class BadTaskTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadTaskTest, ThrowsOneLineInputError) {
  const BadCase& c = GetParam();
  try {
    ParseTask(c.text, "bad_task.toml");
    FAIL() << "no InputError for:\n" << c.text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(
        message.rfind("bad_task.toml:" + std::to_string(c.line) + ": ", 0), 0u)
        << message;
    const std::string key = "key '" + c.key + "': ";
    EXPECT_EQ(message.find(key), message.find(": ") + 2) << message;
    EXPECT_NE(message.find("expected", message.find(key)), std::string::npos)
        << message;
    if (!c.detail.empty()) {
      EXPECT_NE(message.find(c.detail), std::string::npos) << message;
    }
  }
}

std::string CaseName(const ::testing::TestParamInfo<BadCase>& param) {
  return param.param.name;
}

INSTANTIATE_TEST_SUITE_P(TaskFile, BadTaskTest, ::testing::ValuesIn(BadCases()),
                         CaseName);

TEST(TaskFileTest, UnknownShippedTask) {
  EXPECT_THROW(LoadTask("no_such_task"), InputError);
}

}  // namespace
}  // namespace workbench
