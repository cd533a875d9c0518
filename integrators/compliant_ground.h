#ifndef INTEGRATORS_COMPLIANT_GROUND_H_
#define INTEGRATORS_COMPLIANT_GROUND_H_

// A compliant floor for forward simulation: every contact point that
// penetrates the floor feels a stiff spring-damper normal force and a
// regularized Coulomb friction force, both smooth functions of (q, qd), so
// the motion is an ordinary differential equation CVODE's BDF can
// integrate (in place of the complementarity conditions of thesis
// eqs. 4.3.1g-k, which the collocation transcription imposes exactly).
//
// Per contact point i, with the gap phi_i(q) (m, positive above the floor,
// multibody_algorithms.h Gap), the penetration delta_i = -phi_i and its rate
// ddelta_i = -J_perp,i qd (m/s):
//
//   normal (linear spring-damper, Kelvin-Voigt; Gilardi and Sharf,
//   "Literature survey of contact dynamics modelling", Mechanism and Machine
//   Theory 37(10), 2002, sec. 3.1, with the damping switched on only while
//   penetrating as Hunt and Crossley, ASME J. Appl. Mech. 42, 1975, argue):
//     lambda_perp,i = P_f(k P_d(delta_i) + d S_d(delta_i) ddelta_i)     (1)
//   friction (regularized Coulomb, ibid. sec. 4; the square-root form):
//     lambda_par,i = -mu lambda_perp,i v_t,i / sqrt(v_t,i^2 + v_s^2)    (2)
//   with v_t,i = J_par,i qd the slip velocity (m/s), k the stiffness (N/m),
//   d the damping (N s/m), mu the friction coefficient and v_s the
//   friction smoothing velocity (m/s). |lambda_par| < mu lambda_perp, and it
//   tends to mu lambda_perp as |v_t| / v_s grows; it always opposes slip.
//
// Smoothing (so the right-hand side is twice continuously differentiable
// and exactly zero above the floor):
//   P_w(x) = x^3 / (x^2 + w^2) for x > 0, else 0    (smooth positive part,
//            P_w(x) = x - w^2 / x + O(w^4 / x^3) for x >> w)
//   S_w(x) = x^2 / (x^2 + w^2) for x > 0, else 0    (smooth step 0 -> 1)
// with w = penetration_smoothing (m) in P_d, S_d and w = force_smoothing (N)
// in P_f, which keeps the normal force >= 0 when the damper would pull.
//
// At rest on the floor (ddelta = 0, v_t = 0) a body of weight m g carried
// by one point sinks to P_d(delta) = m g / k, i.e. delta = m g / k to within
// penetration_smoothing^2 / delta.
//
// lambda = [lambda_perp (c); lambda_par (c)] in N, the layout of
// ForwardDynamics, GeneralizedForces and the transcription (eq. 3.3.7).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/model/multibody_model.h"

namespace workbench::integrators {

// Parameters of eqs. (1)-(2). The defaults suit the 9-DOF walker (113 kg,
// 1108 N, standing on two to four of its 11 contact points): 3-6 mm of
// penetration, and on two points a vertical natural frequency
// sqrt(2 k / m) / 2 pi = 6.7 Hz with damping ratio d / sqrt(2 k m) = 0.21.
struct CompliantGroundOptions {
  double stiffness = 1e5;  // k, N/m per contact point
  double damping = 1e3;    // d, N s/m per contact point, while penetrating
  // mu; unset: the model's friction coefficient (MultibodyModel::friction).
  std::optional<double> friction_coefficient;
  double friction_smoothing = 1e-2;     // v_s, m/s
  double penetration_smoothing = 1e-4;  // m, width of P_d and S_d
  double force_smoothing = 1.0;         // N, width of P_f

  // mu for `model`: friction_coefficient or model.friction().
  double FrictionCoefficient(const MultibodyModel& model) const;

  // True when every value is finite, stiffness > 0, damping >= 0, mu >= 0
  // and the smoothing widths > 0; otherwise says which option and what was
  // expected in *why (may be null).
  bool IsValid(std::string* why) const;
};

// Contact forces of eqs. (1)-(2) at (q, qd): [lambda_perp (c); lambda_par
// (c)] in N, for double and ceres::Jet scalars (instantiated for
// WORKBENCH_FOR_EACH_SCALAR's types). `options` must be valid.
template <typename T>
VectorX<T> CompliantContactForces(const MultibodyModel& model,
                                  const Eigen::Ref<const VectorX<T>>& q,
                                  const Eigen::Ref<const VectorX<T>>& qd,
                                  const CompliantGroundOptions& options);

// Joint torques u(t, x) (actuated_count() entries, N m or N) at time t (s)
// and state x = (q, qd). An empty function means zero torque (passive).
using ControlLaw =
    std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x)>;

// The multibody system on the compliant floor: with x = (q, qd),
//   xdot = (qd, M(q)^-1 (B u(t, x) + J(q)^T lambda(q, qd) - C qd - g))
// (thesis eq. 3.3.2 with lambda from eqs. (1)-(2)). The dense Jacobian is
// exact for the passive and contact terms (automatic differentiation of
// ForwardDynamics and CompliantContactForces); the control law is held
// constant in it (du/dx is left out), which is the approximate Newton matrix
// CVODE accepts (its Newton iteration converges to the exact BDF solution
// regardless). Keeps `model` alive. Throws std::invalid_argument on a null
// model or invalid options; a control law that returns the wrong size makes
// the right-hand side throw, which CVODE reports as kRhsFailure.
OdeSystem MakeCompliantGroundOde(std::shared_ptr<const MultibodyModel> model,
                                 const CompliantGroundOptions& options,
                                 ControlLaw control = {});

}  // namespace workbench::integrators

#endif  // INTEGRATORS_COMPLIANT_GROUND_H_
