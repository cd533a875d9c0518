#ifndef WORKBENCH_MODEL_MULTIBODY_ALGORITHMS_IMPL_H_
#define WORKBENCH_MODEL_MULTIBODY_ALGORITHMS_IMPL_H_

// Definitions of the templates declared in multibody_algorithms.h. Include
// this header only to instantiate them for a scalar type the library does
// not already instantiate (see WORKBENCH_FOR_EACH_SCALAR).

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace internal {

template <typename T>
Eigen::Matrix<T, 2, 2> Rotation(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  Eigen::Matrix<T, 2, 2> r;
  r << c, -s, s, c;
  return r;
}

// z x v for a unit angular velocity about z: (-v_y, v_x).
template <typename T>
Vector2<T> Perp(const Vector2<T>& v) {
  return Vector2<T>(-v.y(), v.x());
}

// z-component of the planar cross product a x b.
template <typename T>
T Cross(const Vector2<T>& a, const Vector2<T>& b) {
  return a.x() * b.y() - a.y() * b.x();
}

template <typename T>
Vector2<T> Cast(const Eigen::Vector2d& v) {
  return Vector2<T>(FromDouble<T>(v.x()), FromDouble<T>(v.y()));
}

template <typename T>
struct BodyPose {
  Vector2<T> origin;
  T angle;
};

// World pose of body `b` from its parent's pose and its joint coordinate.
template <typename T>
BodyPose<T> ChildPose(const MultibodyModel::Body& link,
                      const BodyPose<T>& parent,
                      const Eigen::Ref<const VectorX<T>>& q) {
  BodyPose<T> pose;
  const int i = link.first_coordinate;
  const Vector2<T> d = Rotation(parent.angle) * Cast<T>(link.joint_offset);
  pose.origin = parent.origin + d;
  pose.angle = parent.angle + FromDouble<T>(link.angle_offset);
  switch (link.joint_type) {
    case JointType::kFloating:
      pose.origin += Vector2<T>(q[i], q[i + 1]);
      pose.angle += q[i + 2];
      break;
    case JointType::kRevolute:
      pose.angle += q[i];
      break;
    case JointType::kPrismatic:
      pose.origin += Rotation(parent.angle) * Cast<T>(link.axis) * q[i];
      break;
    case JointType::kFixed:
      break;
  }
  return pose;
}

template <typename T>
BodyPose<T> WorldPose() {
  return {Vector2<T>(FromDouble<T>(0), FromDouble<T>(0)), FromDouble<T>(0)};
}

// World pose of every body frame (positions-only forward pass).
template <typename T>
void ComputeBodyPoses(const MultibodyModel& model,
                      const Eigen::Ref<const VectorX<T>>& q,
                      std::vector<BodyPose<T>>* poses) {
  const auto& bodies = model.bodies();
  poses->resize(bodies.size());
  for (size_t b = 0; b < bodies.size(); ++b) {
    const MultibodyModel::Body& link = bodies[b];
    (*poses)[b] = ChildPose<T>(
        link, link.parent >= 0 ? (*poses)[link.parent] : WorldPose<T>(), q);
  }
}

// World poses of the bodies on the chain of `body` only (the others are
// left unset): what a point fixed in `body` needs.
template <typename T>
void ComputeChainPoses(const MultibodyModel& model,
                       const Eigen::Ref<const VectorX<T>>& q, int body,
                       std::vector<BodyPose<T>>* poses) {
  poses->resize(model.bodies().size());
  for (int b : model.chain(body)) {
    const MultibodyModel::Body& link = model.bodies()[b];
    (*poses)[b] = ChildPose<T>(
        link, link.parent >= 0 ? (*poses)[link.parent] : WorldPose<T>(), q);
  }
}

// Jacobian of a world point p attached to `body`, given the body poses.
template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> PointJacobianFromPoses(
    const MultibodyModel& model, const std::vector<BodyPose<T>>& poses,
    int body, const Vector2<T>& p) {
  Eigen::Matrix<T, 2, Eigen::Dynamic> jac(2, model.dof());
  jac.setConstant(FromDouble<T>(0));
  for (int k = body; k >= 0; k = model.bodies()[k].parent) {
    const MultibodyModel::Body& link = model.bodies()[k];
    const int i = link.first_coordinate;
    switch (link.joint_type) {
      case JointType::kFloating:
        jac(0, i) = FromDouble<T>(1);
        jac(1, i + 1) = FromDouble<T>(1);
        jac.col(i + 2) = Perp<T>(p - poses[k].origin);
        break;
      case JointType::kRevolute:
        jac.col(i) = Perp<T>(p - poses[k].origin);
        break;
      case JointType::kPrismatic: {
        const T parent_angle =
            link.parent >= 0 ? poses[link.parent].angle : FromDouble<T>(0);
        jac.col(i) = Rotation(parent_angle) * Cast<T>(link.axis);
        break;
      }
      case JointType::kFixed:
        break;
    }
  }
  return jac;
}

template <typename T>
Vector2<T> PointFromPoses(const std::vector<BodyPose<T>>& poses, int body,
                          const Eigen::Vector2d& local) {
  return poses[body].origin + Rotation(poses[body].angle) * Cast<T>(local);
}

}  // namespace internal

template <typename T>
void ComputeBodyMotion(const MultibodyModel& model,
                       const Eigen::Ref<const VectorX<T>>& q,
                       const Eigen::Ref<const VectorX<T>>& qd,
                       const Eigen::Ref<const VectorX<T>>& qdd,
                       bool gravity_offset,
                       std::vector<BodyMotion<T>>* motion) {
  using internal::Cast;
  using internal::Perp;
  using internal::Rotation;
  const auto& bodies = model.bodies();
  motion->resize(bodies.size());
  for (size_t b = 0; b < bodies.size(); ++b) {
    const MultibodyModel::Body& body = bodies[b];
    BodyMotion<T> parent;
    if (body.parent >= 0) {
      parent = (*motion)[body.parent];
    } else {
      parent.origin.setConstant(FromDouble<T>(0));
      parent.angle = FromDouble<T>(0);
      parent.velocity.setConstant(FromDouble<T>(0));
      parent.angular_velocity = FromDouble<T>(0);
      // Gravity as an upward acceleration of the world (RNEA base trick).
      parent.acceleration =
          Vector2<T>(FromDouble<T>(0),
                     FromDouble<T>(gravity_offset ? model.gravity() : 0.0));
      parent.angular_acceleration = FromDouble<T>(0);
    }
    BodyMotion<T>& m = (*motion)[b];
    const int i = body.first_coordinate;
    const T& w = parent.angular_velocity;
    Vector2<T> d = Rotation(parent.angle) * Cast<T>(body.joint_offset);
    // Motion of a point fixed in the parent frame at offset d.
    m.angle = parent.angle + FromDouble<T>(body.angle_offset);
    m.angular_velocity = w;
    m.angular_acceleration = parent.angular_acceleration;
    switch (body.joint_type) {
      case JointType::kFloating:
        d += Vector2<T>(q[i], q[i + 1]);
        m.angle += q[i + 2];
        m.angular_velocity += qd[i + 2];
        m.angular_acceleration += qdd[i + 2];
        break;
      case JointType::kRevolute:
        m.angle += q[i];
        m.angular_velocity += qd[i];
        m.angular_acceleration += qdd[i];
        break;
      case JointType::kPrismatic:
        d += Rotation(parent.angle) * Cast<T>(body.axis) * q[i];
        break;
      case JointType::kFixed:
        break;
    }
    m.origin = parent.origin + d;
    m.velocity = parent.velocity + Perp<T>(d) * w;
    m.acceleration = parent.acceleration +
                     Perp<T>(d) * parent.angular_acceleration - d * (w * w);
    if (body.joint_type == JointType::kFloating) {
      // The floating joint's parent is the world: w = 0.
      m.velocity += Vector2<T>(qd[i], qd[i + 1]);
      m.acceleration += Vector2<T>(qdd[i], qdd[i + 1]);
    } else if (body.joint_type == JointType::kPrismatic) {
      const Vector2<T> axis = Rotation(parent.angle) * Cast<T>(body.axis);
      m.velocity += axis * qd[i];
      m.acceleration +=
          Perp<T>(axis) * (FromDouble<T>(2) * w * qd[i]) + axis * qdd[i];
    }
  }
}

template <typename T>
Vector2<T> PointPosition(const MultibodyModel& model,
                         const Eigen::Ref<const VectorX<T>>& q, int body,
                         const Eigen::Vector2d& local) {
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeChainPoses<T>(model, q, body, &poses);
  return internal::PointFromPoses(poses, body, local);
}

template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> PointJacobian(
    const MultibodyModel& model, const Eigen::Ref<const VectorX<T>>& q,
    int body, const Eigen::Vector2d& local) {
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeChainPoses<T>(model, q, body, &poses);
  return internal::PointJacobianFromPoses<T>(
      model, poses, body, internal::PointFromPoses(poses, body, local));
}

template <typename T>
MatrixX<T> MassMatrix(const MultibodyModel& model,
                      const Eigen::Ref<const VectorX<T>>& q) {
  const int n = model.dof();
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeBodyPoses<T>(model, q, &poses);
  MatrixX<T> mass(n, n);
  mass.setConstant(FromDouble<T>(0));
  for (int b = 0; b < static_cast<int>(model.bodies().size()); ++b) {
    const MultibodyModel::Body& body = model.bodies()[b];
    const Vector2<T> com = internal::PointFromPoses(poses, b, body.com);
    const Eigen::Matrix<T, 2, Eigen::Dynamic> jc =
        internal::PointJacobianFromPoses<T>(model, poses, b, com);
    mass.noalias() += (jc.transpose() * jc) * FromDouble<T>(body.mass);
    const Eigen::RowVectorXd jw = AngularJacobian(model, b);
    mass += (jw.transpose() * jw * body.inertia).template cast<T>();
  }
  return mass;
}

template <typename T>
VectorX<T> InverseDynamics(const MultibodyModel& model,
                           const Eigen::Ref<const VectorX<T>>& q,
                           const Eigen::Ref<const VectorX<T>>& qd,
                           const Eigen::Ref<const VectorX<T>>& qdd) {
  using internal::Cast;
  using internal::Cross;
  using internal::Perp;
  using internal::Rotation;
  const auto& bodies = model.bodies();
  const int nb = static_cast<int>(bodies.size());
  std::vector<BodyMotion<T>> motion;
  ComputeBodyMotion<T>(model, q, qd, qdd, /*gravity_offset=*/true, &motion);
  // Net force (N) on each subtree and its moment (N m) about the body origin.
  std::vector<Vector2<T>> force(nb);
  std::vector<T> moment(nb);
  for (int b = 0; b < nb; ++b) {
    const BodyMotion<T>& m = motion[b];
    const Vector2<T> r = Rotation(m.angle) * Cast<T>(bodies[b].com);
    const Vector2<T> a_com = m.acceleration +
                             Perp<T>(r) * m.angular_acceleration -
                             r * (m.angular_velocity * m.angular_velocity);
    force[b] = a_com * FromDouble<T>(bodies[b].mass);
    moment[b] = FromDouble<T>(bodies[b].inertia) * m.angular_acceleration +
                Cross<T>(r, force[b]);
  }
  VectorX<T> tau(model.dof());
  for (int b = nb - 1; b >= 0; --b) {
    const MultibodyModel::Body& body = bodies[b];
    const int i = body.first_coordinate;
    switch (body.joint_type) {
      case JointType::kFloating:
        tau[i] = force[b].x();
        tau[i + 1] = force[b].y();
        tau[i + 2] = moment[b];
        break;
      case JointType::kRevolute:
        tau[i] = moment[b];
        break;
      case JointType::kPrismatic: {
        const T parent_angle =
            body.parent >= 0 ? motion[body.parent].angle : FromDouble<T>(0);
        tau[i] = (Rotation(parent_angle) * Cast<T>(body.axis)).dot(force[b]);
        break;
      }
      case JointType::kFixed:
        break;
    }
    if (body.parent >= 0) {
      const int p = body.parent;
      force[p] += force[b];
      moment[p] +=
          moment[b] + Cross<T>(motion[b].origin - motion[p].origin, force[b]);
    }
  }
  return tau;
}

template <typename T>
VectorX<T> BiasForces(const MultibodyModel& model,
                      const Eigen::Ref<const VectorX<T>>& q,
                      const Eigen::Ref<const VectorX<T>>& qd) {
  const VectorX<T> zero = VectorX<T>::Constant(model.dof(), FromDouble<T>(0));
  return InverseDynamics<T>(model, q, qd, zero);
}

template <typename T>
VectorX<T> GravityForces(const MultibodyModel& model,
                         const Eigen::Ref<const VectorX<T>>& q) {
  const VectorX<T> zero = VectorX<T>::Constant(model.dof(), FromDouble<T>(0));
  return InverseDynamics<T>(model, q, zero, zero);
}

template <typename T>
VectorX<T> ContactGeneralizedForce(const MultibodyModel& model,
                                   const Eigen::Ref<const VectorX<T>>& q,
                                   const Eigen::Ref<const VectorX<T>>& lambda) {
  const int c = model.contact_count();
  VectorX<T> generalized = VectorX<T>::Constant(model.dof(), FromDouble<T>(0));
  if (lambda.size() == 0) return generalized;
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeBodyPoses<T>(model, q, &poses);
  const Vector2<T> normal = internal::Cast<T>(FloorNormal(model.floor()));
  const Vector2<T> tangent = internal::Cast<T>(FloorTangent(model.floor()));
  for (int k = 0; k < c; ++k) {
    const MultibodyModel::ContactPoint& point = model.contacts()[k];
    const Vector2<T> p =
        internal::PointFromPoses(poses, point.body, point.position);
    const Vector2<T> world_force = normal * lambda[k] + tangent * lambda[c + k];
    generalized.noalias() +=
        internal::PointJacobianFromPoses<T>(model, poses, point.body, p)
            .transpose() *
        world_force;
  }
  return generalized;
}

template <typename T>
VectorX<T> GeneralizedForces(const MultibodyModel& model,
                             const Eigen::Ref<const VectorX<T>>& q,
                             const Eigen::Ref<const VectorX<T>>& qd,
                             const Eigen::Ref<const VectorX<T>>& u,
                             const Eigen::Ref<const VectorX<T>>& lambda) {
  VectorX<T> forces = ContactGeneralizedForce<T>(model, q, lambda) -
                      BiasForces<T>(model, q, qd);
  const std::vector<int>& actuated = model.actuated_coordinates();
  for (size_t j = 0; j < actuated.size(); ++j) forces[actuated[j]] += u[j];
  return forces;
}

template <typename T>
VectorX<T> ForwardDynamics(const MultibodyModel& model,
                           const Eigen::Ref<const VectorX<T>>& q,
                           const Eigen::Ref<const VectorX<T>>& qd,
                           const Eigen::Ref<const VectorX<T>>& u,
                           const Eigen::Ref<const VectorX<T>>& lambda) {
  const MatrixX<T> mass = MassMatrix<T>(model, q);
  return mass.llt().solve(GeneralizedForces<T>(model, q, qd, u, lambda));
}

template <typename T>
VectorX<T> InverseDynamicsResidual(const MultibodyModel& model,
                                   const Eigen::Ref<const VectorX<T>>& q,
                                   const Eigen::Ref<const VectorX<T>>& qd,
                                   const Eigen::Ref<const VectorX<T>>& qdd,
                                   const Eigen::Ref<const VectorX<T>>& u,
                                   const Eigen::Ref<const VectorX<T>>& lambda) {
  VectorX<T> residual = InverseDynamics<T>(model, q, qd, qdd) -
                        ContactGeneralizedForce<T>(model, q, lambda);
  const std::vector<int>& actuated = model.actuated_coordinates();
  for (size_t j = 0; j < actuated.size(); ++j) residual[actuated[j]] -= u[j];
  return residual;
}

template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> ContactPositions(
    const MultibodyModel& model, const Eigen::Ref<const VectorX<T>>& q) {
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeBodyPoses<T>(model, q, &poses);
  Eigen::Matrix<T, 2, Eigen::Dynamic> positions(2, model.contact_count());
  for (int k = 0; k < model.contact_count(); ++k) {
    const MultibodyModel::ContactPoint& point = model.contacts()[k];
    positions.col(k) =
        internal::PointFromPoses(poses, point.body, point.position);
  }
  return positions;
}

template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> ContactVelocities(
    const MultibodyModel& model, const Eigen::Ref<const VectorX<T>>& q,
    const Eigen::Ref<const VectorX<T>>& qd) {
  std::vector<BodyMotion<T>> motion;
  const VectorX<T> zero = VectorX<T>::Constant(model.dof(), FromDouble<T>(0));
  ComputeBodyMotion<T>(model, q, qd, zero, false, &motion);
  Eigen::Matrix<T, 2, Eigen::Dynamic> velocities(2, model.contact_count());
  for (int k = 0; k < model.contact_count(); ++k) {
    const MultibodyModel::ContactPoint& point = model.contacts()[k];
    const BodyMotion<T>& m = motion[point.body];
    const Vector2<T> r =
        internal::Rotation(m.angle) * internal::Cast<T>(point.position);
    velocities.col(k) = m.velocity + internal::Perp<T>(r) * m.angular_velocity;
  }
  return velocities;
}

template <typename T>
VectorX<T> Gap(const MultibodyModel& model,
               const Eigen::Ref<const VectorX<T>>& q) {
  const Eigen::Matrix<T, 2, Eigen::Dynamic> positions =
      ContactPositions<T>(model, q);
  const Vector2<T> normal = internal::Cast<T>(FloorNormal(model.floor()));
  const Vector2<T> on_floor(FromDouble<T>(0),
                            FromDouble<T>(model.floor().height));
  VectorX<T> gap(model.contact_count());
  for (int k = 0; k < model.contact_count(); ++k) {
    gap[k] = normal.dot(positions.col(k) - on_floor);
  }
  return gap;
}

namespace internal {
template <typename T>
MatrixX<T> ProjectedContactJacobian(const MultibodyModel& model,
                                    const Eigen::Ref<const VectorX<T>>& q,
                                    const Eigen::Vector2d& direction) {
  std::vector<BodyPose<T>> poses;
  ComputeBodyPoses<T>(model, q, &poses);
  MatrixX<T> jac(model.contact_count(), model.dof());
  const Vector2<T> dir = Cast<T>(direction);
  for (int k = 0; k < model.contact_count(); ++k) {
    const MultibodyModel::ContactPoint& point = model.contacts()[k];
    const Vector2<T> p = PointFromPoses(poses, point.body, point.position);
    jac.row(k) = dir.transpose() *
                 PointJacobianFromPoses<T>(model, poses, point.body, p);
  }
  return jac;
}
}  // namespace internal

template <typename T>
MatrixX<T> NormalJacobian(const MultibodyModel& model,
                          const Eigen::Ref<const VectorX<T>>& q) {
  return internal::ProjectedContactJacobian<T>(model, q,
                                               FloorNormal(model.floor()));
}

template <typename T>
MatrixX<T> TangentJacobian(const MultibodyModel& model,
                           const Eigen::Ref<const VectorX<T>>& q) {
  return internal::ProjectedContactJacobian<T>(model, q,
                                               FloorTangent(model.floor()));
}

template <typename T>
VectorX<T> SlipVelocity(const MultibodyModel& model,
                        const Eigen::Ref<const VectorX<T>>& q,
                        const Eigen::Ref<const VectorX<T>>& qd) {
  const Eigen::Matrix<T, 2, Eigen::Dynamic> velocities =
      ContactVelocities<T>(model, q, qd);
  const Vector2<T> tangent = internal::Cast<T>(FloorTangent(model.floor()));
  return velocities.transpose() * tangent;
}

template <typename T>
T KineticEnergy(const MultibodyModel& model,
                const Eigen::Ref<const VectorX<T>>& q,
                const Eigen::Ref<const VectorX<T>>& qd) {
  std::vector<BodyMotion<T>> motion;
  const VectorX<T> zero = VectorX<T>::Constant(model.dof(), FromDouble<T>(0));
  ComputeBodyMotion<T>(model, q, qd, zero, false, &motion);
  T energy = FromDouble<T>(0);
  for (size_t b = 0; b < motion.size(); ++b) {
    const MultibodyModel::Body& body = model.bodies()[b];
    const BodyMotion<T>& m = motion[b];
    const Vector2<T> r =
        internal::Rotation(m.angle) * internal::Cast<T>(body.com);
    const Vector2<T> v = m.velocity + internal::Perp<T>(r) * m.angular_velocity;
    energy += FromDouble<T>(0.5 * body.mass) * v.squaredNorm() +
              FromDouble<T>(0.5 * body.inertia) * m.angular_velocity *
                  m.angular_velocity;
  }
  return energy;
}

template <typename T>
T PotentialEnergy(const MultibodyModel& model,
                  const Eigen::Ref<const VectorX<T>>& q) {
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeBodyPoses<T>(model, q, &poses);
  T energy = FromDouble<T>(0);
  for (size_t b = 0; b < poses.size(); ++b) {
    const MultibodyModel::Body& body = model.bodies()[b];
    energy +=
        FromDouble<T>(body.mass * model.gravity()) *
        internal::PointFromPoses(poses, static_cast<int>(b), body.com).y();
  }
  return energy;
}

template <typename T>
Vector2<T> CenterOfMass(const MultibodyModel& model,
                        const Eigen::Ref<const VectorX<T>>& q) {
  std::vector<internal::BodyPose<T>> poses;
  internal::ComputeBodyPoses<T>(model, q, &poses);
  Vector2<T> weighted(FromDouble<T>(0), FromDouble<T>(0));
  for (size_t b = 0; b < poses.size(); ++b) {
    const MultibodyModel::Body& body = model.bodies()[b];
    weighted += internal::PointFromPoses(poses, static_cast<int>(b), body.com) *
                FromDouble<T>(body.mass);
  }
  return weighted / FromDouble<T>(model.total_mass());
}

}  // namespace workbench

#endif  // WORKBENCH_MODEL_MULTIBODY_ALGORITHMS_IMPL_H_
