#include "workbench/model/multibody_algorithms.h"

#include <cmath>

#include "workbench/model/multibody_algorithms_impl.h"

namespace workbench {

Eigen::RowVectorXd AngularJacobian(const MultibodyModel& model, int body) {
  Eigen::RowVectorXd jac = Eigen::RowVectorXd::Zero(model.dof());
  for (int k = body; k >= 0; k = model.bodies()[k].parent) {
    const MultibodyModel::Body& link = model.bodies()[k];
    if (link.joint_type == JointType::kRevolute) {
      jac[link.first_coordinate] = 1.0;
    } else if (link.joint_type == JointType::kFloating) {
      jac[link.first_coordinate + 2] = 1.0;
    }
  }
  return jac;
}

Eigen::Vector2d FloorNormal(const FloorSpec& floor) {
  return Eigen::Vector2d(-std::sin(floor.slope), std::cos(floor.slope));
}

Eigen::Vector2d FloorTangent(const FloorSpec& floor) {
  return Eigen::Vector2d(std::cos(floor.slope), std::sin(floor.slope));
}

namespace {

using Jet1D = ceres::Jet<double, 1>;

// dM/dq_k: M evaluated on q with a unit derivative seed on coordinate k.
Eigen::MatrixXd MassMatrixPartial(const MultibodyModel& model,
                                  const Eigen::VectorXd& q, int k) {
  VectorX<Jet1D> q_jet(q.size());
  for (int i = 0; i < q.size(); ++i) q_jet[i] = Jet1D(q[i]);
  q_jet[k].v[0] = 1.0;
  const MatrixX<Jet1D> mass = MassMatrix<Jet1D>(model, q_jet);
  Eigen::MatrixXd partial(mass.rows(), mass.cols());
  for (int i = 0; i < mass.rows(); ++i) {
    for (int j = 0; j < mass.cols(); ++j) partial(i, j) = mass(i, j).v[0];
  }
  return partial;
}

}  // namespace

Eigen::MatrixXd CoriolisMatrix(const MultibodyModel& model,
                               const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd) {
  const int n = model.dof();
  std::vector<Eigen::MatrixXd> partials(n);
  for (int k = 0; k < n; ++k) partials[k] = MassMatrixPartial(model, q, k);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        c(i, j) += 0.5 *
                   (partials[k](i, j) + partials[j](i, k) - partials[i](j, k)) *
                   qd[k];
      }
    }
  }
  return c;
}

Eigen::MatrixXd MassMatrixTimeDerivative(const MultibodyModel& model,
                                         const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& qd) {
  const int n = model.dof();
  Eigen::MatrixXd mdot = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) mdot += MassMatrixPartial(model, q, k) * qd[k];
  return mdot;
}

#define WORKBENCH_INSTANTIATE_ALGORITHMS(T)                                    \
  template void ComputeBodyMotion<T>(                                          \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&,              \
      const Eigen::Ref<const VectorX<T>>&,                                     \
      const Eigen::Ref<const VectorX<T>>&, bool, std::vector<BodyMotion<T>>*); \
  template Vector2<T> PointPosition<T>(const MultibodyModel&,                  \
                                       const Eigen::Ref<const VectorX<T>>&,    \
                                       int, const Eigen::Vector2d&);           \
  template Eigen::Matrix<T, 2, Eigen::Dynamic> PointJacobian<T>(               \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&, int,         \
      const Eigen::Vector2d&);                                                 \
  template MatrixX<T> MassMatrix<T>(const MultibodyModel&,                     \
                                    const Eigen::Ref<const VectorX<T>>&);      \
  template VectorX<T> InverseDynamics<T>(const MultibodyModel&,                \
                                         const Eigen::Ref<const VectorX<T>>&,  \
                                         const Eigen::Ref<const VectorX<T>>&,  \
                                         const Eigen::Ref<const VectorX<T>>&); \
  template VectorX<T> BiasForces<T>(const MultibodyModel&,                     \
                                    const Eigen::Ref<const VectorX<T>>&,       \
                                    const Eigen::Ref<const VectorX<T>>&);      \
  template VectorX<T> GravityForces<T>(const MultibodyModel&,                  \
                                       const Eigen::Ref<const VectorX<T>>&);   \
  template VectorX<T> ContactGeneralizedForce<T>(                              \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&,              \
      const Eigen::Ref<const VectorX<T>>&);                                    \
  template VectorX<T> GeneralizedForces<T>(                                    \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&,              \
      const Eigen::Ref<const VectorX<T>>&,                                     \
      const Eigen::Ref<const VectorX<T>>&,                                     \
      const Eigen::Ref<const VectorX<T>>&);                                    \
  template VectorX<T> ForwardDynamics<T>(const MultibodyModel&,                \
                                         const Eigen::Ref<const VectorX<T>>&,  \
                                         const Eigen::Ref<const VectorX<T>>&,  \
                                         const Eigen::Ref<const VectorX<T>>&,  \
                                         const Eigen::Ref<const VectorX<T>>&); \
  template VectorX<T> InverseDynamicsResidual<T>(                              \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&,              \
      const Eigen::Ref<const VectorX<T>>&,                                     \
      const Eigen::Ref<const VectorX<T>>&,                                     \
      const Eigen::Ref<const VectorX<T>>&,                                     \
      const Eigen::Ref<const VectorX<T>>&);                                    \
  template Eigen::Matrix<T, 2, Eigen::Dynamic> ContactPositions<T>(            \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&);             \
  template Eigen::Matrix<T, 2, Eigen::Dynamic> ContactVelocities<T>(           \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&,              \
      const Eigen::Ref<const VectorX<T>>&);                                    \
  template VectorX<T> Gap<T>(const MultibodyModel&,                            \
                             const Eigen::Ref<const VectorX<T>>&);             \
  template MatrixX<T> NormalJacobian<T>(const MultibodyModel&,                 \
                                        const Eigen::Ref<const VectorX<T>>&);  \
  template MatrixX<T> TangentJacobian<T>(const MultibodyModel&,                \
                                         const Eigen::Ref<const VectorX<T>>&); \
  template VectorX<T> SlipVelocity<T>(const MultibodyModel&,                   \
                                      const Eigen::Ref<const VectorX<T>>&,     \
                                      const Eigen::Ref<const VectorX<T>>&);    \
  template T KineticEnergy<T>(const MultibodyModel&,                           \
                              const Eigen::Ref<const VectorX<T>>&,             \
                              const Eigen::Ref<const VectorX<T>>&);            \
  template T PotentialEnergy<T>(const MultibodyModel&,                         \
                                const Eigen::Ref<const VectorX<T>>&);          \
  template Vector2<T> CenterOfMass<T>(const MultibodyModel&,                   \
                                      const Eigen::Ref<const VectorX<T>>&);

WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_INSTANTIATE_ALGORITHMS)
#undef WORKBENCH_INSTANTIATE_ALGORITHMS

}  // namespace workbench
