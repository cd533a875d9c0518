// The physics-first guess (workbench/guess/physics_guess.h). References:
// the collocation residual of the linear-interpolation and hold guesses on
// the same mesh (MakeGuess packed by the transcription, a separate code
// path), the NLP's own variable bounds and the task's initial state, a
// second identical run (determinism), the standing pose (a PD posture hold
// on the compliant floor keeps it), and the task-file error format of
// workbench/common/input_error.h.

#include "workbench/guess/physics_guess.h"

#include <gtest/gtest.h>

#include <string>

#include "workbench/common/input_error.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench {
namespace {

// A shipped task on a small mesh with a short fit, so each test takes
// seconds.
TaskSpec SmallTask(const std::string& name, int knots) {
  TaskSpec task = LoadTask(name);
  task.knots = {knots};
  task.guess.method = GuessMethod::kPhysics;
  task.guess.noise = 0.0;
  task.guess.physics.max_iterations = 40;
  return task;
}

// The collocation residual of a non-physics guess on `transcription`.
double GuessResidual(TaskSpec task, GuessMethod method,
                     const Transcription& transcription) {
  task.guess.method = method;
  const Eigen::VectorXd z =
      transcription.Pack(MakeGuess(task), transcription.options().duration);
  return CollocationResidualNorm(transcription, z);
}

TEST(PhysicsGuessTest, DefectsFarBelowLinearInterpolationAndHold) {
  for (const std::string name : {"falling", "perturbation"}) {
    TaskSpec task = SmallTask(name, 15);
    if (name == "perturbation") {
      task.guess.physics.controller = PhysicsGuessOptions::Controller::kPd;
    }
    const Transcription transcription(task.model, FirstSolveOptions(task));
    const PhysicsGuess guess = FitPhysicsGuess(task, transcription);
    const double fitted = CollocationResidualNorm(transcription, guess.z);
    const double linear =
        GuessResidual(task, GuessMethod::kLinear, transcription);
    const double hold = GuessResidual(task, GuessMethod::kHold, transcription);
    EXPECT_EQ(guess.report.simulation_status, "success") << name;
    EXPECT_DOUBLE_EQ(guess.report.final_collocation_norm, fitted) << name;
    EXPECT_GE(linear / fitted, 10.0)
        << name << ": linear " << linear << ", physics " << fitted;
    EXPECT_GE(hold / fitted, 10.0)
        << name << ": hold " << hold << ", physics " << fitted;
    // The fit lowers the defect term it started from (the resampled
    // simulation) by more than an order of magnitude.
    for (const PhysicsGuessReport::Term& term : guess.report.terms) {
      if (term.name == "defect") {
        EXPECT_LT(term.final_cost, 0.1 * term.initial_cost) << name;
      }
    }
    RecordProperty(name + "_linear_over_physics",
                   std::to_string(linear / fitted));
    RecordProperty(name + "_hold_over_physics", std::to_string(hold / fitted));
    std::printf(
        "%s (15 knots): collocation residual linear %.3e, hold %.3e, "
        "physics %.3e (row units)\n%s",
        name.c_str(), linear, hold, fitted, guess.report.Format().c_str());
  }
}

TEST(PhysicsGuessTest, RespectsTheNlpBoundsAndTheInitialState) {
  const TaskSpec task = SmallTask("falling", 12);
  const Transcription transcription(task.model, FirstSolveOptions(task));
  const PhysicsGuess guess = FitPhysicsGuess(task, transcription);
  const SparseNlp& nlp = transcription.nlp();
  ASSERT_EQ(guess.z.size(), nlp.num_variables());
  for (int v = 0; v < guess.z.size(); ++v) {
    EXPECT_GE(guess.z[v], nlp.variable_lower()[v]) << "variable " << v;
    EXPECT_LE(guess.z[v], nlp.variable_upper()[v]) << "variable " << v;
  }
  const Transcription::PointLayout& first = transcription.points().front();
  const int nx = task.model->state_size();
  EXPECT_EQ(guess.z.segment(first.x, nx), task.initial.nominal)
      << "the fixed initial state";
}

TEST(PhysicsGuessTest, IsDeterministic) {
  const TaskSpec task = SmallTask("falling", 10);
  const Transcription transcription(task.model, FirstSolveOptions(task));
  const PhysicsGuess a = FitPhysicsGuess(task, transcription);
  const PhysicsGuess b = FitPhysicsGuess(task, transcription);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.report.fit_iterations, b.report.fit_iterations);
  ASSERT_EQ(a.report.terms.size(), b.report.terms.size());
  for (size_t k = 0; k < a.report.terms.size(); ++k) {
    EXPECT_EQ(a.report.terms[k].final_cost, b.report.terms[k].final_cost);
  }
}

TEST(PhysicsGuessTest, PostureHoldKeepsTheWalkerStanding) {
  // Standing still, the PD hold of the standing pose on the compliant floor
  // keeps the upper body's CoM within 1 cm of its height for 0.5 s (a joint
  // space hold does not balance: later the rigid walker tips over), where
  // the passive walker sinks by more than 3 cm (its knees and hips give way
  // down to the joint stops).
  TaskSpec task = LoadTask("falling");
  const int n = task.model->position_size();
  task.initial.nominal.tail(n).setZero();
  task.guess.physics.posture = "standing";
  const std::vector<double> times = {0.0, 0.25, 0.5};
  const double y0 = task.initial.nominal[1];
  task.guess.physics.controller = PhysicsGuessOptions::Controller::kPd;
  PhysicsGuessReport report;
  const std::vector<TrajectorySample> held =
      SimulatePhysics(task, times, &report);
  ASSERT_EQ(report.simulation_status, "success") << report.simulation_message;
  EXPECT_NEAR(held.back().x[1], y0, 0.01) << "m";
  task.guess.physics.controller = PhysicsGuessOptions::Controller::kPassive;
  const std::vector<TrajectorySample> passive =
      SimulatePhysics(task, times, &report);
  EXPECT_LT(passive.back().x[1], y0 - 0.03) << "m";
  std::printf(
      "upper-body CoM height after 0.5 s: %.4f m held, %.4f m passive, from "
      "%.4f m\n",
      held.back().x[1], passive.back().x[1], y0);
  // Torques within the effort limits, contact forces only pushing.
  const Eigen::VectorXd limit = task.model->ControlUpper();
  for (const TrajectorySample& s : held) {
    EXPECT_TRUE((s.u.array().abs() <= limit.array()).all());
    const int c = task.model->contact_count();
    EXPECT_GE(s.lambda.head(c).minCoeff(), 0.0);
  }
}

constexpr const char* kPhysicsTask = R"(name = "fall"
model = "walker"
[horizon]
duration = 1.0
[initial]
pose = "standing"
[guess]
method = "physics"
controller = "pd"
kp = 300.0
kd = 20.0
posture = "kneeling"
ground = { stiffness = 2e5, damping = 500.0, friction = 0.8, friction_smoothing = 0.02 }
fit = { sample = 2.0, defect = 50.0, smoothness = 0.5, max_iterations = 30 }
)";

TEST(PhysicsGuessTest, TaskFileOptions) {
  const TaskSpec task = ParseTask(kPhysicsTask, "fall.toml");
  const PhysicsGuessOptions& p = task.guess.physics;
  EXPECT_EQ(task.guess.method, GuessMethod::kPhysics);
  EXPECT_EQ(p.controller, PhysicsGuessOptions::Controller::kPd);
  EXPECT_EQ(p.kp, 300.0);
  EXPECT_EQ(p.kd, 20.0);
  EXPECT_EQ(p.posture, "kneeling");
  EXPECT_EQ(p.ground.stiffness, 2e5);
  EXPECT_EQ(p.ground.damping, 500.0);
  EXPECT_EQ(p.ground.friction_coefficient.value(), 0.8);
  EXPECT_EQ(p.ground.friction_smoothing, 0.02);
  EXPECT_EQ(p.sample_weight, 2.0);
  EXPECT_EQ(p.defect_weight, 50.0);
  EXPECT_EQ(p.smoothness_weight, 0.5);
  EXPECT_EQ(p.max_iterations, 30);
  EXPECT_EQ(p.contact_weight, PhysicsGuessOptions().contact_weight);
}

TEST(PhysicsGuessTest, BadTaskFileValuesNameFileLineAndKey) {
  struct Case {
    std::string replace, with, key;
    int line;
  };
  const std::vector<Case> cases = {
      {"controller = \"pd\"", "controller = \"pid\"", "guess.controller", 9},
      {"kp = 300.0", "kp = -1.0", "guess.kp", 10},
      {"posture = \"kneeling\"", "posture = \"sitting\"", "guess.posture", 12},
      {"stiffness = 2e5", "stiffness = 0.0", "guess.ground.stiffness", 13},
      {"damping = 500.0", "dampin = 500.0", "guess.ground.dampin", 13},
      {"defect = 50.0", "defect = nan", "guess.fit.defect", 14},
      {"max_iterations = 30", "max_iterations = 0", "guess.fit.max_iterations",
       14},
  };
  for (const Case& c : cases) {
    std::string text = kPhysicsTask;
    text.replace(text.find(c.replace), c.replace.size(), c.with);
    try {
      ParseTask(text, "fall.toml");
      ADD_FAILURE() << "no InputError for " << c.with;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind("fall.toml:" + std::to_string(c.line) + ": ", 0),
                0u)
          << message;
      const size_t key = message.find("key '" + c.key + "': ");
      EXPECT_NE(key, std::string::npos) << message;
      EXPECT_NE(message.find("expected", key), std::string::npos) << message;
    }
  }
}

TEST(PhysicsGuessTest, PhysicsNeedsAMultibodyModel) {
  const std::string text = R"(name = "di"
model = "double_integrator"
[horizon]
duration = 1.0
[guess]
method = "physics"
)";
  try {
    ParseTask(text, "di.toml");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("di.toml:6: key 'guess.method'", 0),
              0u)
        << e.what();
  }
}

}  // namespace
}  // namespace workbench
