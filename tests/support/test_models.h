#ifndef WORKBENCH_TESTS_SUPPORT_TEST_MODELS_H_
#define WORKBENCH_TESTS_SUPPORT_TEST_MODELS_H_

// Small model specs built in code, shared by the model and integrator tests.

#include <Eigen/Core>
#include <string>

#include "workbench/model/model_spec.h"

namespace workbench::testing {

// A coordinate named `name`, its limits unbounded.
inline CoordinateSpec Coordinate(const std::string& name,
                                 bool actuated = false) {
  CoordinateSpec c;
  c.name = name;
  c.actuated = actuated;
  return c;
}

// A body on a joint of `type` with origin `offset` in the parent frame. A
// floating joint gets the coordinates x, y and theta, a revolute or
// prismatic joint one coordinate named after the body, a fixed joint none.
inline BodySpec Body(const std::string& name, const std::string& parent,
                     JointType type, const Eigen::Vector2d& offset, double mass,
                     double inertia, const Eigen::Vector2d& com) {
  BodySpec body;
  body.name = name;
  body.parent = parent;
  body.joint.type = type;
  body.joint.offset = offset;
  body.mass = mass;
  body.inertia = inertia;
  body.com = com;
  if (type == JointType::kFloating) {
    body.joint.coordinates = {Coordinate("x"), Coordinate("y"),
                              Coordinate("theta")};
  } else if (type != JointType::kFixed) {
    body.joint.coordinates = {Coordinate(name)};
  }
  return body;
}

// A uniform 1 m rod of 1 kg on a pivot at the world origin (fixed base).
inline ModelSpec RodPendulumSpec() {
  ModelSpec spec;
  spec.name = "rod_pendulum";
  spec.bodies.push_back(Body("rod", "world", JointType::kRevolute,
                             Eigen::Vector2d::Zero(), 1.0, 1.0 / 12,
                             Eigen::Vector2d(0.0, -0.5)));
  return spec;
}

// A floating base carrying a chain of three revolute links.
inline ModelSpec FloatingChainSpec() {
  ModelSpec spec;
  spec.name = "floating_chain";
  spec.bodies.push_back(Body("base", "world", JointType::kFloating,
                             Eigen::Vector2d::Zero(), 3.0, 0.2,
                             Eigen::Vector2d(0.05, 0.1)));
  spec.bodies.push_back(Body("link1", "base", JointType::kRevolute,
                             Eigen::Vector2d(0.2, -0.1), 1.0, 0.03,
                             Eigen::Vector2d(0.0, -0.2)));
  spec.bodies.push_back(Body("link2", "link1", JointType::kRevolute,
                             Eigen::Vector2d(0.0, -0.4), 0.8, 0.02,
                             Eigen::Vector2d(0.01, -0.15)));
  spec.bodies.push_back(Body("link3", "link2", JointType::kRevolute,
                             Eigen::Vector2d(0.0, -0.3), 0.5, 0.01,
                             Eigen::Vector2d(0.0, -0.1)));
  return spec;
}

// A floating base with a prismatic slider, a revolute link on the slider
// and a welded tip mass.
inline ModelSpec FloatingPrismaticChainSpec() {
  ModelSpec spec;
  spec.name = "floating_prismatic_chain";
  spec.bodies.push_back(Body("base", "world", JointType::kFloating,
                             Eigen::Vector2d::Zero(), 4.0, 0.3,
                             Eigen::Vector2d(0.0, 0.05)));
  BodySpec slider =
      Body("slider", "base", JointType::kPrismatic, Eigen::Vector2d(0.1, -0.2),
           1.5, 0.04, Eigen::Vector2d(0.0, -0.1));
  slider.joint.axis = Eigen::Vector2d(0.2, -1.0);
  slider.joint.coordinates[0].angular = false;
  spec.bodies.push_back(slider);
  spec.bodies.push_back(Body("arm", "slider", JointType::kRevolute,
                             Eigen::Vector2d(0.0, -0.3), 0.6, 0.02,
                             Eigen::Vector2d(0.1, -0.2)));
  spec.bodies.push_back(Body("tip", "arm", JointType::kFixed,
                             Eigen::Vector2d(0.0, -0.5), 0.3, 0.001,
                             Eigen::Vector2d::Zero()));
  return spec;
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_TEST_MODELS_H_
