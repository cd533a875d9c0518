#ifndef WORKBENCH_MODEL_CHAIN_DYNAMICS_H_
#define WORKBENCH_MODEL_CHAIN_DYNAMICS_H_

// Inverse dynamics of a planar tree of revolute and fixed joints below a
// floating or revolute root, with closed-form first and second derivatives,
// in double. Projecting each body's Newton-Euler equations on its CoM
// Jacobian J_b (2 x n, eqs. K.1-K.2 of chain_kinematics.h for the point
// c_b) and its angular Jacobian rho (1 on rotating coordinates of its
// chain):
//
//   tau = sum_b m_b J_b^T (A_b + g e_y) + I_b rho_b^T (rho_b qdd)     (D.1)
//   A_b = J_b qdd + sum_ij d2c_b/dq_i dq_j qd_i qd_j                  (D.2)
//
// (D.2 is the CoM acceleration), the same tau = M qdd + C qd + g as RNEA.
// Its derivatives follow from eq. K.3: every derivative of c_b along
// rotating coordinates is P^n (c_b - o_max), so with the sums of
// ChainPoint::MaxArmSum (S1(x, l)) and MaxArmSum2 (S2(x, l)):
//
//   dA/dqd_l = -2 S1(qd, l),  dA/dq_l = -S1(qdd, l) + P^3 S2(qd, l)   (D.3)
//
// and for the weighted sum w^T tau, with u = J_b w, u_l = -S1(w, l),
// u_lm = P^3 S1(w, M), A_l as in D.3, A_lm = P^3 S1(qdd, M) + S2(qd, M),
// V_l = -S1(qd, l), V_lm = P^3 S1(qd, M), M = max(l, m):
//
//   d2/dq_l dq_m   = m_b (u_lm.A + u_l.A_m + u_m.A_l + u.A_lm)
//   d2/dq_m dqd_l  = 2 m_b (u_m.V_l + u.V_lm)
//   d2/dqd_l dqd_m = -2 m_b u.(c_b - o_M)
//   d2/dq_m dqdd_l = m_b (u_m.J_b,l + u.d2c_b/dq_l dq_m)              (D.4)
//
// (the inertia term is linear in qdd). Rows and columns are the model's
// coordinates; derivatives along root translations are zero (D.3, D.4).

#include <Eigen/Core>

#include "workbench/model/multibody_model.h"

namespace workbench {

// True when ChainPoint covers every body's chain
// (ChainKinematicsSupported).
bool ChainDynamicsSupported(const MultibodyModel& model);

struct InverseDynamicsJacobian {
  Eigen::VectorXd tau;               // N or N m per coordinate (D.1)
  Eigen::MatrixXd d_q, d_qd, d_qdd;  // n x n: dtau/dq, dtau/dqd, M(q)
};

// Hessian blocks of w^T tau (D.4): qq (n x n, symmetric), q_qd(i, j) =
// d2/dq_i dqd_j, qd_qd (symmetric), q_qdd(i, j) = d2/dq_i dqdd_j.
struct InverseDynamicsHessian {
  Eigen::MatrixXd qq, q_qd, qd_qd, q_qdd;
};

// tau(q, qd, qdd) and its Jacobian (D.1-D.3). The outputs are resized
// and overwritten (no allocation once sized).
void ComputeInverseDynamicsJacobian(const MultibodyModel& model,
                                    const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd,
                                    const Eigen::VectorXd& qdd,
                                    InverseDynamicsJacobian* out);

// The Hessian of w^T tau at (q, qd, qdd) (D.4).
void ComputeInverseDynamicsHessian(const MultibodyModel& model,
                                   const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd,
                                   const Eigen::VectorXd& qdd,
                                   const Eigen::VectorXd& w,
                                   InverseDynamicsHessian* out);

}  // namespace workbench

#endif  // WORKBENCH_MODEL_CHAIN_DYNAMICS_H_
