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
// moment).
inline std::shared_ptr<const MultibodyModel> SlidingBlockModel() {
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

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_SLIDING_BLOCK_H_
