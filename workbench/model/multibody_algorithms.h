#ifndef WORKBENCH_MODEL_MULTIBODY_ALGORITHMS_H_
#define WORKBENCH_MODEL_MULTIBODY_ALGORITHMS_H_

// Rigid-body algorithms for planar trees, templated on the scalar type
// (WORKBENCH_FOR_EACH_SCALAR: double, ceres::Jet, TapedJet2). Sizes: n =
// model.dof(), m = model.actuated_count(), c = model.contact_count().
//
// Two independent roads to the equations of motion (thesis eq. 3.3.1):
//  * MassMatrix sums m J_c^T J_c + I J_w^T J_w over the bodies (the
//    composite form of the Lagrangian kinetic energy, cf. Featherstone,
//    "Rigid Body Dynamics Algorithms", 2008, ch. 6);
//  * InverseDynamics is the recursive Newton-Euler algorithm (Featherstone
//    ch. 5) reduced to the plane, so RNEA(q, qd, 0) = C(q, qd) qd + g(q).
// Tests check one against the other.

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/multibody_model.h"

namespace workbench {

// World pose and motion of each body frame, from one forward pass.
template <typename T>
struct BodyMotion {
  Vector2<T> origin;        // m, world position of the body frame origin
  T angle;                  // rad, world orientation of the body frame
  Vector2<T> velocity;      // m/s, of the origin
  T angular_velocity;       // rad/s
  Vector2<T> acceleration;  // m/s^2, of the origin (includes -gravity)
  T angular_acceleration;   // rad/s^2
};

// Forward pass: positions, velocities and accelerations of every body
// frame. `qdd` may be zero to get the velocity-product (bias) terms.
// `gravity_offset` adds (0, g) to every acceleration (base-acceleration
// form of gravity used by RNEA); pass false for pure kinematics.
template <typename T>
void ComputeBodyMotion(const MultibodyModel& model,
                       const Eigen::Ref<const VectorX<T>>& q,
                       const Eigen::Ref<const VectorX<T>>& qd,
                       const Eigen::Ref<const VectorX<T>>& qdd,
                       bool gravity_offset, std::vector<BodyMotion<T>>* motion);

// World position (m) of a point given in body `body`'s frame.
template <typename T>
Vector2<T> PointPosition(const MultibodyModel& model,
                         const Eigen::Ref<const VectorX<T>>& q, int body,
                         const Eigen::Vector2d& local);

// Jacobian (2 x n) of the world position of a point fixed in `body`.
template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> PointJacobian(
    const MultibodyModel& model, const Eigen::Ref<const VectorX<T>>& q,
    int body, const Eigen::Vector2d& local);

// Angular Jacobian (1 x n) of body `body`: d(angle)/dq, constant in q.
Eigen::RowVectorXd AngularJacobian(const MultibodyModel& model, int body);

// Joint-space inertia matrix M(q), n x n, symmetric positive definite.
template <typename T>
MatrixX<T> MassMatrix(const MultibodyModel& model,
                      const Eigen::Ref<const VectorX<T>>& q);

// Recursive Newton-Euler: tau = M(q) qdd + C(q, qd) qd + g(q), n-vector.
template <typename T>
VectorX<T> InverseDynamics(const MultibodyModel& model,
                           const Eigen::Ref<const VectorX<T>>& q,
                           const Eigen::Ref<const VectorX<T>>& qd,
                           const Eigen::Ref<const VectorX<T>>& qdd);

// Bias forces C(q, qd) qd + g(q) (N or N m per coordinate).
template <typename T>
VectorX<T> BiasForces(const MultibodyModel& model,
                      const Eigen::Ref<const VectorX<T>>& q,
                      const Eigen::Ref<const VectorX<T>>& qd);

// Gravity forces g(q) = dV/dq.
template <typename T>
VectorX<T> GravityForces(const MultibodyModel& model,
                         const Eigen::Ref<const VectorX<T>>& q);

// Generalized contact force J^T lambda, lambda = [lambda_perp (c);
// lambda_par (c)] in N along the floor normal and tangent (eq. 3.3.7).
template <typename T>
VectorX<T> ContactGeneralizedForce(const MultibodyModel& model,
                                   const Eigen::Ref<const VectorX<T>>& q,
                                   const Eigen::Ref<const VectorX<T>>& lambda);

// Generalized forces B u + J^T lambda - C qd - g, the F of eq. 3.3.2.
// `lambda` may be empty (no contact force).
template <typename T>
VectorX<T> GeneralizedForces(const MultibodyModel& model,
                             const Eigen::Ref<const VectorX<T>>& q,
                             const Eigen::Ref<const VectorX<T>>& qd,
                             const Eigen::Ref<const VectorX<T>>& u,
                             const Eigen::Ref<const VectorX<T>>& lambda);

// Forward dynamics qdd = M^-1 (B u + J^T lambda - C qd - g) (eq. 3.3.2),
// by a Cholesky factorization of M. `lambda` may be empty.
template <typename T>
VectorX<T> ForwardDynamics(const MultibodyModel& model,
                           const Eigen::Ref<const VectorX<T>>& q,
                           const Eigen::Ref<const VectorX<T>>& qd,
                           const Eigen::Ref<const VectorX<T>>& u,
                           const Eigen::Ref<const VectorX<T>>& lambda);

// Inverse-dynamics residual M qdd + C qd + g - B u - J^T lambda, n-vector;
// zero when (qdd, u, lambda) satisfy eq. 3.3.1. `lambda` may be empty.
template <typename T>
VectorX<T> InverseDynamicsResidual(const MultibodyModel& model,
                                   const Eigen::Ref<const VectorX<T>>& q,
                                   const Eigen::Ref<const VectorX<T>>& qd,
                                   const Eigen::Ref<const VectorX<T>>& qdd,
                                   const Eigen::Ref<const VectorX<T>>& u,
                                   const Eigen::Ref<const VectorX<T>>& lambda);

// Contact point positions (2 x c, m) and velocities (2 x c, m/s), world.
template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> ContactPositions(
    const MultibodyModel& model, const Eigen::Ref<const VectorX<T>>& q);
template <typename T>
Eigen::Matrix<T, 2, Eigen::Dynamic> ContactVelocities(
    const MultibodyModel& model, const Eigen::Ref<const VectorX<T>>& q,
    const Eigen::Ref<const VectorX<T>>& qd);

// Unit normal n and tangent t of the floor (world frame). For a floor
// rising at angle s: n = (-sin s, cos s), t = (cos s, sin s).
Eigen::Vector2d FloorNormal(const FloorSpec& floor);
Eigen::Vector2d FloorTangent(const FloorSpec& floor);

// Gap phi(q) (c-vector, m): signed distance of each contact point from the
// floor along its normal, positive above (thesis eq. 3.3.6 with phi >= 0
// meaning no penetration).
template <typename T>
VectorX<T> Gap(const MultibodyModel& model,
               const Eigen::Ref<const VectorX<T>>& q);

// Contact Jacobians J_perp = n^T J_p and J_par = t^T J_p, each c x n
// (eq. 3.3.8); J_perp = d phi / dq, J_par qd is the slip velocity.
template <typename T>
MatrixX<T> NormalJacobian(const MultibodyModel& model,
                          const Eigen::Ref<const VectorX<T>>& q);
template <typename T>
MatrixX<T> TangentJacobian(const MultibodyModel& model,
                           const Eigen::Ref<const VectorX<T>>& q);

// Tangential (slip) velocity J_par(q) qd of each contact point (m/s).
template <typename T>
VectorX<T> SlipVelocity(const MultibodyModel& model,
                        const Eigen::Ref<const VectorX<T>>& q,
                        const Eigen::Ref<const VectorX<T>>& qd);

// Kinetic energy 1/2 qd^T M qd (J) and potential energy sum m g y_com (J).
template <typename T>
T KineticEnergy(const MultibodyModel& model,
                const Eigen::Ref<const VectorX<T>>& q,
                const Eigen::Ref<const VectorX<T>>& qd);
template <typename T>
T PotentialEnergy(const MultibodyModel& model,
                  const Eigen::Ref<const VectorX<T>>& q);

// Whole-body centre of mass (m, world).
template <typename T>
Vector2<T> CenterOfMass(const MultibodyModel& model,
                        const Eigen::Ref<const VectorX<T>>& q);

// Coriolis matrix from the Christoffel symbols of M (double only):
//   C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k,
// the choice for which Mdot - 2C is skew-symmetric (Appendix A, eq. A.0.4).
// dM/dq_k comes from M evaluated with a one-direction Jet.
Eigen::MatrixXd CoriolisMatrix(const MultibodyModel& model,
                               const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd);

// Mdot = sum_k dM/dq_k qd_k (double only, same Jet road as CoriolisMatrix).
Eigen::MatrixXd MassMatrixTimeDerivative(const MultibodyModel& model,
                                         const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& qd);

}  // namespace workbench

#endif  // WORKBENCH_MODEL_MULTIBODY_ALGORITHMS_H_
