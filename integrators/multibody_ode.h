#ifndef INTEGRATORS_MULTIBODY_ODE_H_
#define INTEGRATORS_MULTIBODY_ODE_H_

// First-order ODEs with exact Jacobians by forward-mode automatic
// differentiation, and the passive multibody system as one of them.
//
// The Jacobian df/dx (size x size) is assembled column chunk by column
// chunk: each pass evaluates f with ceres::Jet<double, kJetChunk> whose
// derivative parts are seeded with kJetChunk unit vectors, so
// ceil(size / kJetChunk) passes give the whole matrix (Griewank and
// Walther, "Evaluating Derivatives", 2nd ed., SIAM 2008, chapter 3, vector
// forward mode).

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/multibody_model.h"

namespace workbench::integrators {

// The Jet type of one Jacobian pass: kJetChunk directional derivatives.
using OdeJet = Jet1;

// f(t, x) written into *xdot (sized by the caller), for doubles and Jets.
// Both must compute the same function.
using ScalarRhs = std::function<void(double t, const Eigen::VectorXd& x,
                                     Eigen::VectorXd* xdot)>;
using JetRhs = std::function<void(double t, const VectorX<OdeJet>& x,
                                  VectorX<OdeJet>* xdot)>;

// df/dx at (t, x) from ceil(size / kJetChunk) Jet passes of `rhs_jet`.
Eigen::MatrixXd AutodiffJacobian(const JetRhs& rhs_jet, double t,
                                 const Eigen::VectorXd& x);

// An OdeSystem of dimension `size` with f from `rhs` and the exact dense
// Jacobian from `rhs_jet`: any model that can be evaluated with OdeJet.
OdeSystem MakeAutodiffOde(int size, ScalarRhs rhs, JetRhs rhs_jet);

// The same from one functor templated on the scalar:
//   struct F {
//     template <typename T>
//     void operator()(double t, const VectorX<T>& x, VectorX<T>* xdot) const;
//   };
// (a generic lambda with `const auto& x, auto* xdot` works too).
template <typename Functor>
OdeSystem MakeAutodiffOde(int size, const Functor& functor) {
  return MakeAutodiffOde(
      size,
      ScalarRhs([functor](double t, const Eigen::VectorXd& x,
                          Eigen::VectorXd* xdot) { functor(t, x, xdot); }),
      JetRhs([functor](double t, const VectorX<OdeJet>& x,
                       VectorX<OdeJet>* xdot) { functor(t, x, xdot); }));
}

// Passive multibody dynamics, no actuation and no contact force: with
// x = (q, qd) (2n entries),
//   xdot = (qd, M(q)^-1 (-C(q, qd) qd - g(q)))
// (thesis eq. 3.3.2 with u = 0 and lambda = 0), f from ForwardDynamics in
// multibody_algorithms.h and the Jacobian by automatic differentiation. The
// system keeps `model` alive.
OdeSystem MakeMultibodyOde(std::shared_ptr<const MultibodyModel> model);

// Any DynamicsModel (workbench/model/dynamics_model.h: a multibody tree or
// a functor model) under constant controls `u` (control_size() entries, in
// N m, N or the model's control units) and no contact force:
//   f(t, x) = StateDerivative(x, u, lambda = empty),
// with the Jacobian by automatic differentiation. Keeps `model` alive.
// Throws std::invalid_argument when `u` has the wrong size.
OdeSystem MakeDynamicsOde(std::shared_ptr<const DynamicsModel> model,
                          const Eigen::VectorXd& u);

// x = (q, qd) from its halves (sizes n and n).
Eigen::VectorXd MultibodyState(const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd);

// Kinetic, potential and total energy (J) of the model at x = (q, qd):
// T = 1/2 qd^T M(q) qd, V = sum_b m_b g y_com,b (multibody_algorithms.h).
struct Energy {
  double kinetic = 0.0;    // J
  double potential = 0.0;  // J
  double total() const { return kinetic + potential; }
};
Energy StateEnergy(const MultibodyModel& model, const Eigen::VectorXd& x);

}  // namespace workbench::integrators

#endif  // INTEGRATORS_MULTIBODY_ODE_H_
