#ifndef WORKBENCH_TESTS_SUPPORT_SLIDING_BLOCK_H_
#define WORKBENCH_TESTS_SUPPORT_SLIDING_BLOCK_H_

// A block sliding on the floor with Coulomb friction, shared by the
// contact tests: 2 kg, mu = 0.5, from v0 = 2 m/s; it stops at
// t = v0 / (mu g) = 0.408 s after x = v0^2 / (2 mu g) = 0.408 m.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "workbench/contact/contact_strategy.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_spec.h"
#include "workbench/model/multibody_model.h"
#include "workbench/task/task.h"

namespace workbench::testing {

constexpr double kBlockMass = 2.0;        // kg
constexpr double kBlockFriction = 0.5;    // friction coefficient
constexpr double kBlockGravity = 9.81;    // m/s^2
constexpr double kBlockInitialSpeed = 2;  // m/s

// One floating body with a contact point at its CoM (the floor exerts no
// moment); with `pushed`, a horizontal force u [N] acts on it (x actuated).
inline std::shared_ptr<const MultibodyModel> SlidingBlockModel(
    bool pushed = false) {
  ModelSpec spec;
  spec.name = "block";
  spec.source = "<test>";
  spec.gravity = kBlockGravity;
  spec.friction = kBlockFriction;
  BodySpec block;
  block.name = "block";
  block.parent = "world";
  block.mass = kBlockMass;
  block.inertia = 0.1;
  block.joint.type = JointType::kFloating;
  for (const char* name : {"x", "y", "theta"}) {
    CoordinateSpec c;
    c.name = name;
    c.actuated = pushed && c.name == "x";
    block.joint.coordinates.push_back(c);
  }
  spec.bodies = {block};
  spec.contacts = {ContactPointSpec{"bottom", "block", {0.0, 0.0}, 0}};
  return std::make_shared<const MultibodyModel>(spec);
}

// The block sliding from v0 for 0.6 s on `knots` knots, free at the end,
// with a small force cost (it picks the smooth split among knot forces the
// trapezoid leaves free, its alternating null-space mode of thesis
// §6.2.3), the relaxed homotopy 1e-1 .. 1e-8 (another strategy: its
// default schedule), a held guess and Ipopt tol 1e-9.
inline TaskSpec SlidingBlockTask(const std::string& scheme, int knots,
                                 DynamicsForm form = DynamicsForm::kImplicit,
                                 const std::string& strategy = "relaxed") {
  TaskSpec task;
  task.name = "sliding_block";
  task.model = std::make_shared<const MultibodyDynamics>(SlidingBlockModel());
  TranscriptionOptions& options = task.transcription;
  options.scheme = scheme;
  options.form = form;
  options.contact.strategy = strategy;
  options.duration = 0.6;  // s, past the stop
  task.knots = {knots};
  if (strategy == "relaxed") {
    task.homotopy = {1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8};
  } else if (const ContactStrategy* s = FindContactStrategy(strategy)) {
    task.homotopy = s->DefaultHomotopy();
  }
  // Products down to 1e-8, as the relaxed schedule's last epsilon (the
  // elastic strategies' target).
  options.contact.complementarity_tolerance = 1e-8;
  options.objective.force_weight = 1e-2;
  options.objective.control_weight = 0.0;
  Eigen::VectorXd x0(6);
  x0 << 0, 0, 0, kBlockInitialSpeed, 0, 0;  // m, m, rad, m/s, m/s, rad/s
  options.initial_lower = options.initial_upper = x0;
  task.initial = {x0, x0, x0};
  task.final = {Eigen::VectorXd::Constant(6, -kInfinity),
                Eigen::VectorXd::Constant(6, kInfinity), x0};
  task.guess.method = GuessMethod::kHold;
  task.ipopt.tolerance = 1e-9;
  return task;
}

// The block pushed to a stop: from x = 0 at v0 to rest at x = 0.5 m by
// t = 0.8 s, minimizing the integral of u^2 (with a 1e-3 force cost for the
// trapezoid's free force split, as above), the relaxed homotopy 1e-1 ..
// 1e-8 and Ipopt tol 1e-10. Its optimum slides with u linear in t (the
// double integrator's minimum-effort control under the constant
// deceleration mu g), reaches rest at about 0.47 s with u = 0 there, and
// sticks with u = 0 after: a slide-stick switch inside a segment of a
// uniform mesh, where the friction force jumps from mu m g to 0.
inline constexpr double kPushedBlockTarget = 0.5;    // m
inline constexpr double kPushedBlockDuration = 0.8;  // s
inline TaskSpec PushedBlockTask(const std::string& scheme, int knots) {
  TaskSpec task = SlidingBlockTask(scheme, knots);
  task.name = "pushed_block";
  task.model =
      std::make_shared<const MultibodyDynamics>(SlidingBlockModel(true));
  TranscriptionOptions& options = task.transcription;
  options.duration = kPushedBlockDuration;
  options.objective.control_weight = 1.0;
  options.objective.force_weight = 1e-3;
  Eigen::VectorXd final_lower = Eigen::VectorXd::Constant(6, -kInfinity);
  Eigen::VectorXd final_upper = Eigen::VectorXd::Constant(6, kInfinity);
  final_lower[0] = final_upper[0] = kPushedBlockTarget;  // x [m]
  final_lower[3] = final_upper[3] = 0.0;                 // xdot [m/s]
  Eigen::VectorXd final_guess(6);
  final_guess << kPushedBlockTarget, 0, 0, 0, 0, 0;
  task.final = {final_lower, final_upper, final_guess};
  options.final_lower = final_lower;
  options.final_upper = final_upper;
  task.guess.method = GuessMethod::kLinear;
  task.ipopt.tolerance = 1e-10;
  return task;
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_SLIDING_BLOCK_H_
