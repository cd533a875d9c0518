#ifndef WORKBENCH_MODEL_MODEL_SPEC_H_
#define WORKBENCH_MODEL_MODEL_SPEC_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "workbench/common/name_table.h"

namespace workbench {

// Plain description of a planar rigid-body tree, as a model file states it.
// MultibodyModel validates it and builds the immutable model the algorithms
// use. All quantities are SI: m, kg, kg m^2, rad, s, N, N m.

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

enum class JointType {
  kFloating,   // planar free joint to the world: x, y (m), theta (rad)
  kRevolute,   // one angle (rad) about the joint origin
  kPrismatic,  // one displacement (m) along an axis fixed in the parent
  kFixed,      // welded, no coordinate
};

// The joint types by their model-file names.
const NameTable<JointType>& JointTypeNames();
const char* JointTypeName(JointType type);

// One generalized coordinate with its limits.
struct CoordinateSpec {
  std::string name;
  bool angular = true;        // rad (rad/s, N m) when true, else m (m/s, N)
  double lower = -kInfinity;  // position lower limit (rad or m)
  double upper = kInfinity;   // position upper limit (rad or m)
  double velocity_limit = kInfinity;  // |qdot| bound (rad/s or m/s)
  double effort_limit = kInfinity;    // |u| bound (N m or N), if actuated
  bool actuated = false;
};

struct JointSpec {
  JointType type = JointType::kRevolute;
  std::string name;
  // Joint origin in the parent frame (m). For a floating joint, the body
  // origin is offset + (x, y) in the world.
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  // Rotation of the child frame relative to the parent frame at zero
  // coordinate (rad); a revolute child is rotated by angle_offset + q.
  double angle_offset = 0.0;
  // Unit axis of a prismatic joint, in the parent frame.
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  // 3 for floating (x, y, theta), 1 for revolute and prismatic, 0 for fixed.
  std::vector<CoordinateSpec> coordinates;
};

struct BodySpec {
  std::string name;
  std::string parent;  // "world" for the root body
  JointSpec joint;
  double mass = 0.0;                              // kg
  double inertia = 0.0;                           // kg m^2 about the CoM
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  // m, in the body frame
  int line = 0;  // line in the model file, for messages
};

struct ContactPointSpec {
  std::string name;
  std::string body;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, in the body frame
  int line = 0;
};

// Floor: the line through (0, height) rising at `slope` (rad) in +x.
// The flat floor of the thesis is height = 0, slope = 0.
struct FloorSpec {
  double height = 0.0;  // m
  double slope = 0.0;   // rad
};

// A named configuration (positions and velocities by coordinate name).
struct PoseSpec {
  std::string name;
  std::vector<std::pair<std::string, double>> positions;   // rad or m
  std::vector<std::pair<std::string, double>> velocities;  // rad/s or m/s
  int line = 0;
};

struct ModelSpec {
  std::string name;
  std::string description;
  std::string source;     // file it was read from, for messages
  double gravity = 9.81;  // m/s^2, acting along -y of the world
  double friction = 1.0;  // Coulomb coefficient mu (dimensionless)
  FloorSpec floor;
  std::vector<BodySpec> bodies;
  std::vector<ContactPointSpec> contacts;
  std::vector<PoseSpec> poses;
};

}  // namespace workbench

#endif  // WORKBENCH_MODEL_MODEL_SPEC_H_
