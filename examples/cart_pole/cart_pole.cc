// Cart-pole swing-up with the installed workbench: a model written here as
// a templated functor, solved by workbench::Solve. Nothing of the
// workbench's sources names it.
//
// State x = (q.x [m], q.theta [rad], v.x [m/s], v.theta [rad/s]), theta = 0
// hanging down; control u = force on the cart [N]. With cart mass m1, pole
// mass m2 at length l (Kelly, "An Introduction to Trajectory Optimization",
// SIAM Review 2017, eqs. (6.1)-(6.2)):
//   xdd     = (l m2 sin(th) thd^2 + u + m2 g cos(th) sin(th))
//             / (m1 + m2 (1 - cos^2(th)))
//   theta_dd = -(l m2 cos(th) sin(th) thd^2 + u cos(th) + (m1 + m2) g sin(th))
//             / (l m1 + l m2 (1 - cos^2(th)))
// Task: from rest at x = 0, hanging, to rest at x = 1 m, upright, in 2 s,
// |u| <= 20 N, minimizing the integral of u^2.

#include <cmath>
#include <iostream>

#include "workbench/model/dynamics_model.h"
#include "workbench/solver/solver.h"

namespace {

struct CartPoleDynamics {
  double cart_mass = 1.0;  // kg
  double pole_mass = 0.3;  // kg
  double length = 0.5;     // m
  double gravity = 9.81;   // m/s^2

  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::cos;
    using std::sin;
    const T s = sin(x[1]);
    const T c = cos(x[1]);
    const T thd2 = x[3] * x[3];
    const T denominator = cart_mass + pole_mass * (1.0 - c * c);
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (length * pole_mass * s * thd2 + u[0] +
               pole_mass * gravity * c * s) /
              denominator;
    xdot[3] = -(length * pole_mass * c * s * thd2 + u[0] * c +
                (cart_mass + pole_mass) * gravity * s) /
              (length * denominator);
  }
};

std::shared_ptr<const workbench::DynamicsModel> MakeCartPole() {
  workbench::FunctorModelInfo info;
  info.name = "cart_pole";
  info.state_names = {"q.x", "q.theta", "v.x", "v.theta"};
  info.state_units = {"m", "rad", "m/s", "rad/s"};
  info.control_names = {"u.x"};
  info.control_units = {"N"};
  info.control_lower = Eigen::VectorXd::Constant(1, -20.0);
  info.control_upper = Eigen::VectorXd::Constant(1, 20.0);
  info.position_size = 2;
  return workbench::MakeFunctorModel(CartPoleDynamics{}, std::move(info));
}

}  // namespace

int main() {
  const Eigen::Vector4d hanging(0.0, 0.0, 0.0, 0.0);
  const Eigen::Vector4d upright(1.0, M_PI, 0.0, 0.0);
  const workbench::TaskSpec task = workbench::TaskForModel(
      "cart_pole_swing_up", MakeCartPole(), 2.0, 25, hanging, upright);
  workbench::SolveOptions options;
  workbench::SolveSummary summary;
  workbench::Solve(task, options, &summary);
  std::cout << summary.FullReport();
  return summary.converged ? 0 : 1;
}
