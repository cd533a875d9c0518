#ifndef WORKBENCH_MODEL_MULTIBODY_MODEL_H_
#define WORKBENCH_MODEL_MULTIBODY_MODEL_H_

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/model_spec.h"

namespace workbench {

// A planar rigid-body tree in the sagittal (x, y) plane, x forward, y up,
// angles counter-clockwise. Immutable once built; the algorithms in
// multibody_algorithms.h are free functions templated on the scalar type and
// keep their scratch data on the stack of the call, so one model serves any
// number of threads.
//
// Equations of motion (thesis eq. 3.3.1):
//   M(q) qdd + C(q, qd) qd + g(q) = B u + J(q)^T lambda,
// with lambda = [lambda_perp; lambda_par] (eq. 3.3.7), one normal and one
// tangential component per contact point, and J = [J_perp; J_par] (eq. 3.3.8).
class MultibodyModel {
 public:
  struct Body {
    std::string name;
    int parent = -1;  // index into bodies(), -1 for the world
    JointType joint_type = JointType::kRevolute;
    std::string joint_name;
    int first_coordinate = -1;  // index of the joint's first coordinate, or -1
    Eigen::Vector2d joint_offset = Eigen::Vector2d::Zero();  // m, parent frame
    double angle_offset = 0.0;                               // rad
    Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // prismatic, parent frame
    double mass = 0.0;                                // kg
    double inertia = 0.0;                             // kg m^2 about the CoM
    Eigen::Vector2d com = Eigen::Vector2d::Zero();    // m, body frame
  };

  struct ContactPoint {
    std::string name;
    int body = -1;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, body frame
  };

  struct Pose {
    std::string name;
    Eigen::VectorXd q;   // rad or m per coordinate
    Eigen::VectorXd qd;  // rad/s or m/s per coordinate
  };

  // Validates `spec` and builds the model. Throws InputError naming
  // spec.source and the offending body, joint or contact point.
  explicit MultibodyModel(const ModelSpec& spec);

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  const std::string& source() const { return source_; }
  double gravity() const { return gravity_; }    // m/s^2 along -y
  double friction() const { return friction_; }  // Coulomb mu
  const FloorSpec& floor() const { return floor_; }

  int dof() const { return static_cast<int>(coordinates_.size()); }
  int actuated_count() const { return static_cast<int>(actuated_.size()); }
  int contact_count() const { return static_cast<int>(contacts_.size()); }
  int state_size() const { return 2 * dof(); }

  // Bodies in topological order: a parent always precedes its children.
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<CoordinateSpec>& coordinates() const {
    return coordinates_;
  }
  const std::vector<ContactPoint>& contacts() const { return contacts_; }
  const std::vector<Pose>& poses() const { return poses_; }
  // Coordinate index of each actuated coordinate, in control order.
  const std::vector<int>& actuated_coordinates() const { return actuated_; }

  // The body that moves coordinate i.
  int coordinate_body(int i) const { return coordinate_body_[i]; }
  // True when coordinate i rotates its body (revolute or floating theta).
  bool coordinate_rotates(int i) const { return coordinate_rotates_[i]; }
  // True when coordinate i translates the root body (floating x, y or a
  // prismatic root joint). Gravity is uniform and the floor enters only
  // through the gap, so M, C, g, every point Jacobian and every point
  // velocity are independent of such a coordinate and of its rate
  // (translation and Galilean invariance); point positions are affine in it.
  bool coordinate_translates_root(int i) const {
    return !coordinate_rotates_[i] && bodies_[coordinate_body_[i]].parent < 0;
  }

  double total_mass() const;  // kg

  // Bodies from the root to `body` (its ancestors and itself), and the
  // coordinates that move it (sorted): a point fixed in `body` depends on
  // these coordinates only.
  const std::vector<int>& chain(int body) const { return chains_[body]; }
  const std::vector<int>& chain_coordinates(int body) const {
    return chain_coordinates_[body];
  }

  // Index lookups; -1 when absent.
  int FindBody(const std::string& name) const;
  int FindCoordinate(const std::string& name) const;
  int FindContact(const std::string& name) const;
  const Pose* FindPose(const std::string& name) const;

  // Actuation (selection) matrix B, dof x actuated_count (eq. 3.3.1).
  Eigen::MatrixXd ActuationMatrix() const;

  // Limits as vectors, by coordinate (position, velocity) or by control.
  Eigen::VectorXd PositionLower() const;
  Eigen::VectorXd PositionUpper() const;
  Eigen::VectorXd VelocityLimit() const;
  Eigen::VectorXd EffortLimit() const;  // per actuated coordinate

  // Unit strings for coordinate i: "rad" / "m", and of its derivatives.
  std::string PositionUnit(int i) const;
  std::string VelocityUnit(int i) const;
  std::string AccelerationUnit(int i) const;
  std::string EffortUnit(int control) const;

 private:
  // The constructor's steps: one body (its coordinates, actuators), the
  // chains to the root, the contact points, the poses, and the mass
  // matrix at the first pose (throws when singular).
  void AddBody(const std::string& file, const BodySpec& s,
               const std::string& joint_name,
               std::map<std::string, int>* coordinate_index,
               std::map<std::string, int>* body_index);
  void BuildChains();
  void AddContacts(const ModelSpec& spec,
                   const std::map<std::string, int>& body_index);
  void AddPoses(const ModelSpec& spec);
  void CheckMassMatrix() const;

  std::string name_;
  std::string description_;
  std::string source_;
  double gravity_ = 9.81;
  double friction_ = 1.0;
  FloorSpec floor_;
  std::vector<Body> bodies_;
  std::vector<CoordinateSpec> coordinates_;
  std::vector<int> coordinate_body_;
  std::vector<bool> coordinate_rotates_;
  std::vector<ContactPoint> contacts_;
  std::vector<Pose> poses_;
  std::vector<int> actuated_;
  std::vector<std::vector<int>> chains_;
  std::vector<std::vector<int>> chain_coordinates_;
};

}  // namespace workbench

#endif  // WORKBENCH_MODEL_MULTIBODY_MODEL_H_
