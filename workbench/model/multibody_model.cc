#include "workbench/model/multibody_model.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "workbench/common/input_error.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {

const NameTable<JointType>& JointTypeNames() {
  static const NameTable<JointType> table({{JointType::kFloating, "floating"},
                                           {JointType::kRevolute, "revolute"},
                                           {JointType::kPrismatic, "prismatic"},
                                           {JointType::kFixed, "fixed"}});
  return table;
}

const char* JointTypeName(JointType type) {
  return JointTypeNames().Name(type);
}

namespace {

int ExpectedCoordinateCount(JointType type) {
  switch (type) {
    case JointType::kFloating:
      return 3;
    case JointType::kRevolute:
    case JointType::kPrismatic:
      return 1;
    case JointType::kFixed:
      return 0;
  }
  return 0;
}

void CheckFinite(const std::string& file, int line, const std::string& key,
                 double value, const std::string& what) {
  if (!std::isfinite(value)) {
    ThrowInputError(file, line, key, "expected a finite " + what);
  }
}

void CheckCoordinate(const std::string& file, int line,
                     const std::string& prefix, const CoordinateSpec& c) {
  if (c.name.empty()) {
    ThrowInputError(file, line, prefix + ".name",
                    "expected a non-empty coordinate name");
  }
  if (std::isnan(c.lower) || std::isnan(c.upper) || c.lower > c.upper) {
    ThrowInputError(file, line, prefix + ".limits",
                    "expected lower <= upper position limits, got [" +
                        std::to_string(c.lower) + ", " +
                        std::to_string(c.upper) + "]");
  }
  if (std::isnan(c.velocity_limit) || c.velocity_limit <= 0.0) {
    ThrowInputError(file, line, prefix + ".velocity_limit",
                    "expected a positive velocity limit");
  }
  if (std::isnan(c.effort_limit) || c.effort_limit < 0.0) {
    ThrowInputError(file, line, prefix + ".effort_limit",
                    "expected a non-negative effort limit");
  }
}

}  // namespace

namespace {

// gravity, friction, the floor and at least one body.
void CheckModelScalars(const ModelSpec& spec) {
  const std::string& file = spec.source;
  CheckFinite(file, 0, "gravity", spec.gravity, "gravity in m/s^2");
  if (!std::isfinite(spec.friction) || spec.friction < 0.0) {
    ThrowInputError(file, 0, "friction",
                    "expected a finite non-negative friction coefficient");
  }
  CheckFinite(file, 0, "floor.height", spec.floor.height, "floor height in m");
  if (!std::isfinite(spec.floor.slope) ||
      std::abs(spec.floor.slope) >= M_PI / 2) {
    ThrowInputError(file, 0, "floor.slope",
                    "expected a slope in (-pi/2, pi/2) rad");
  }
  if (spec.bodies.empty()) {
    ThrowInputError(file, 0, "body", "expected at least one [[body]]");
  }
}

// The bodies' indices in `spec`, parents first; throws for an empty or
// duplicate name, an unknown parent or a cycle.
std::vector<int> ParentsFirstOrder(const ModelSpec& spec) {
  const std::string& file = spec.source;
  std::map<std::string, int> spec_index;
  for (int b = 0; b < static_cast<int>(spec.bodies.size()); ++b) {
    const BodySpec& body = spec.bodies[b];
    if (body.name.empty() || body.name == "world") {
      ThrowInputError(file, body.line, "body.name",
                      "expected a body name other than '' and 'world'");
    }
    if (!spec_index.emplace(body.name, b).second) {
      ThrowInputError(file, body.line, "body.name",
                      "duplicate body name '" + body.name + "'");
    }
  }
  std::vector<int> order;
  std::vector<int> state(spec.bodies.size(), 0);  // 0 new, 1 visiting, 2 done
  std::function<void(int)> visit = [&](int b) {
    const BodySpec& body = spec.bodies[b];
    if (state[b] == 2) return;
    if (state[b] == 1) {
      ThrowInputError(file, body.line, "body.parent",
                      "body '" + body.name + "' is its own ancestor");
    }
    state[b] = 1;
    if (body.parent != "world") {
      auto it = spec_index.find(body.parent);
      if (it == spec_index.end()) {
        ThrowInputError(file, body.line, "body.parent",
                        "body '" + body.name + "' names parent '" +
                            body.parent +
                            "', expected 'world' or the name of a body");
      }
      visit(it->second);
    }
    state[b] = 2;
    order.push_back(b);
  };
  for (int b = 0; b < static_cast<int>(spec.bodies.size()); ++b) visit(b);

  return order;
}

// The checks of one body and its joint; returns the joint's name (the
// body's when the joint has none), unique in `joint_names`.
std::string CheckBody(const std::string& file, const BodySpec& s,
                      std::set<std::string>* joint_names) {
  const std::string prefix = "body." + s.name;
  if (!std::isfinite(s.mass) || s.mass < 0.0) {
    ThrowInputError(file, s.line, prefix + ".mass",
                    "expected a finite non-negative mass in kg");
  }
  if (!std::isfinite(s.inertia) || s.inertia < 0.0) {
    ThrowInputError(file, s.line, prefix + ".inertia",
                    "expected a finite non-negative inertia in kg m^2");
  }
  if (!s.com.allFinite()) {
    ThrowInputError(file, s.line, prefix + ".com",
                    "expected finite CoM coordinates in m");
  }
  const JointSpec& j = s.joint;
  if (!j.offset.allFinite() || !std::isfinite(j.angle_offset)) {
    ThrowInputError(file, s.line, prefix + ".joint",
                    "expected a finite joint offset and angle offset");
  }
  if (j.type == JointType::kFloating && s.parent != "world") {
    ThrowInputError(file, s.line, prefix + ".joint.type",
                    "a floating joint must have parent 'world'");
  }
  if (j.type == JointType::kPrismatic &&
      (!j.axis.allFinite() || j.axis.norm() < 1e-12)) {
    ThrowInputError(file, s.line, prefix + ".joint.axis",
                    "expected a non-zero prismatic axis");
  }
  if (static_cast<int>(j.coordinates.size()) !=
      ExpectedCoordinateCount(j.type)) {
    ThrowInputError(
        file, s.line, prefix + ".joint",
        std::string("a ") + JointTypeName(j.type) + " joint expects " +
            std::to_string(ExpectedCoordinateCount(j.type)) + " coordinate(s)");
  }
  const std::string joint_name = j.name.empty() ? s.name : j.name;
  if (!joint_names->insert(joint_name).second) {
    ThrowInputError(file, s.line, prefix + ".joint.name",
                    "duplicate joint name '" + joint_name + "'");
  }

  return joint_name;
}

}  // namespace

MultibodyModel::MultibodyModel(const ModelSpec& spec)
    : name_(spec.name),
      description_(spec.description),
      source_(spec.source),
      gravity_(spec.gravity),
      friction_(spec.friction),
      floor_(spec.floor) {
  CheckModelScalars(spec);
  std::map<std::string, int> body_index;
  std::set<std::string> joint_names;
  std::map<std::string, int> coordinate_index;
  for (int b : ParentsFirstOrder(spec)) {
    const BodySpec& s = spec.bodies[b];
    const std::string joint_name = CheckBody(spec.source, s, &joint_names);
    AddBody(spec.source, s, joint_name, &coordinate_index, &body_index);
  }
  BuildChains();
  if (coordinates_.empty()) {
    ThrowInputError(spec.source, 0, "body",
                    "expected at least one moving joint (all are fixed)");
  }
  AddContacts(spec, body_index);
  AddPoses(spec);
  CheckMassMatrix();
}

void MultibodyModel::AddBody(const std::string& file, const BodySpec& s,
                             const std::string& joint_name,
                             std::map<std::string, int>* coordinate_index,
                             std::map<std::string, int>* body_index) {
  const std::string prefix = "body." + s.name;
  const JointSpec& j = s.joint;
  Body body;
  body.name = s.name;
  body.parent = s.parent == "world" ? -1 : body_index->at(s.parent);
  body.joint_type = j.type;
  body.joint_name = joint_name;
  body.joint_offset = j.offset;
  body.angle_offset = j.angle_offset;
  body.axis = j.axis.normalized();
  body.mass = s.mass;
  body.inertia = s.inertia;
  body.com = s.com;
  body.first_coordinate =
      j.coordinates.empty() ? -1 : static_cast<int>(coordinates_.size());
  const int body_id = static_cast<int>(bodies_.size());
  for (size_t c = 0; c < j.coordinates.size(); ++c) {
    const CoordinateSpec& coordinate = j.coordinates[c];
    CheckCoordinate(file, s.line, prefix + ".joint", coordinate);
    if (!coordinate_index
             ->emplace(coordinate.name, static_cast<int>(coordinates_.size()))
             .second) {
      ThrowInputError(file, s.line, prefix + ".joint",
                      "duplicate coordinate name '" + coordinate.name + "'");
    }
    if (coordinate.actuated) {
      actuated_.push_back(static_cast<int>(coordinates_.size()));
    }
    coordinates_.push_back(coordinate);
    coordinate_body_.push_back(body_id);
    const bool rotates = j.type == JointType::kRevolute ||
                         (j.type == JointType::kFloating && c == 2);
    coordinate_rotates_.push_back(rotates);
    coordinates_.back().angular = rotates;
  }
  body_index->emplace(s.name, body_id);
  bodies_.push_back(body);
}

void MultibodyModel::BuildChains() {
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    std::vector<int> chain;
    std::vector<int> coordinates;
    for (int k = b; k >= 0; k = bodies_[k].parent) {
      chain.insert(chain.begin(), k);
      const int first = bodies_[k].first_coordinate;
      const int count = bodies_[k].joint_type == JointType::kFloating ? 3
                        : bodies_[k].joint_type == JointType::kFixed  ? 0
                                                                      : 1;
      for (int i = 0; i < count; ++i) coordinates.push_back(first + i);
    }
    std::sort(coordinates.begin(), coordinates.end());
    chains_.push_back(chain);
    chain_coordinates_.push_back(coordinates);
  }
}

void MultibodyModel::AddContacts(const ModelSpec& spec,
                                 const std::map<std::string, int>& body_index) {
  const std::string& file = spec.source;
  std::set<std::string> contact_names;
  for (const ContactPointSpec& s : spec.contacts) {
    if (s.name.empty() || !contact_names.insert(s.name).second) {
      ThrowInputError(
          file, s.line, "contact.name",
          "expected a unique non-empty contact name, got '" + s.name + "'");
    }
    auto it = body_index.find(s.body);
    if (it == body_index.end()) {
      ThrowInputError(file, s.line, "contact." + s.name + ".body",
                      "expected the name of a body, got '" + s.body + "'");
    }
    if (!s.position.allFinite()) {
      ThrowInputError(file, s.line, "contact." + s.name + ".position",
                      "expected finite coordinates in m");
    }
    contacts_.push_back(ContactPoint{s.name, it->second, s.position});
  }
}

void MultibodyModel::AddPoses(const ModelSpec& spec) {
  const std::string& file = spec.source;
  for (const PoseSpec& s : spec.poses) {
    Pose pose{s.name, Eigen::VectorXd::Zero(dof()),
              Eigen::VectorXd::Zero(dof())};
    auto assign = [&](const std::vector<std::pair<std::string, double>>& from,
                      Eigen::VectorXd* to, const char* what) {
      for (const auto& [coordinate, value] : from) {
        const int i = FindCoordinate(coordinate);
        if (i < 0) {
          ThrowInputError(
              file, s.line, "pose." + s.name + "." + coordinate,
              std::string("expected a coordinate name for a ") + what);
        }
        if (!std::isfinite(value)) {
          ThrowInputError(file, s.line, "pose." + s.name + "." + coordinate,
                          "expected a finite value");
        }
        (*to)[i] = value;
      }
    };
    assign(s.positions, &pose.q, "position");
    assign(s.velocities, &pose.qd, "velocity");
    if (FindPose(s.name) != nullptr) {
      ThrowInputError(file, s.line, "pose." + s.name, "duplicate pose name");
    }
    poses_.push_back(pose);
  }
}

void MultibodyModel::CheckMassMatrix() const {
  const std::string& file = source_;
  // A singular mass matrix means a coordinate moves no mass (a massless
  // chain end); the dynamics would be undefined.
  const Eigen::VectorXd q0 =
      poses_.empty() ? Eigen::VectorXd::Zero(dof()) : poses_.front().q;
  const Eigen::MatrixXd mass = MassMatrix<double>(*this, q0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(mass);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (!(smallest > 1e-12 * std::max(1.0, eigen.eigenvalues().maxCoeff()))) {
    ThrowInputError(file, 0, "body",
                    "the mass matrix is singular: every coordinate must move "
                    "some mass or inertia");
  }
}

double MultibodyModel::total_mass() const {
  double mass = 0.0;
  for (const Body& body : bodies_) mass += body.mass;
  return mass;
}

int MultibodyModel::FindBody(const std::string& name) const {
  for (size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_[b].name == name) return static_cast<int>(b);
  }
  return -1;
}

int MultibodyModel::FindCoordinate(const std::string& name) const {
  for (size_t i = 0; i < coordinates_.size(); ++i) {
    if (coordinates_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int MultibodyModel::FindContact(const std::string& name) const {
  for (size_t k = 0; k < contacts_.size(); ++k) {
    if (contacts_[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

const MultibodyModel::Pose* MultibodyModel::FindPose(
    const std::string& name) const {
  for (const Pose& pose : poses_) {
    if (pose.name == name) return &pose;
  }
  return nullptr;
}

Eigen::MatrixXd MultibodyModel::ActuationMatrix() const {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(dof(), actuated_count());
  for (int j = 0; j < actuated_count(); ++j) b(actuated_[j], j) = 1.0;
  return b;
}

Eigen::VectorXd MultibodyModel::PositionLower() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = coordinates_[i].lower;
  return v;
}

Eigen::VectorXd MultibodyModel::PositionUpper() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = coordinates_[i].upper;
  return v;
}

Eigen::VectorXd MultibodyModel::VelocityLimit() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = coordinates_[i].velocity_limit;
  return v;
}

Eigen::VectorXd MultibodyModel::EffortLimit() const {
  Eigen::VectorXd v(actuated_count());
  for (int j = 0; j < actuated_count(); ++j) {
    v[j] = coordinates_[actuated_[j]].effort_limit;
  }
  return v;
}

std::string MultibodyModel::PositionUnit(int i) const {
  return coordinate_rotates_[i] ? "rad" : "m";
}
std::string MultibodyModel::VelocityUnit(int i) const {
  return coordinate_rotates_[i] ? "rad/s" : "m/s";
}
std::string MultibodyModel::AccelerationUnit(int i) const {
  return coordinate_rotates_[i] ? "rad/s^2" : "m/s^2";
}
std::string MultibodyModel::EffortUnit(int control) const {
  return coordinate_rotates_[actuated_[control]] ? "N m" : "N";
}

}  // namespace workbench
