#ifndef WORKBENCH_MODEL_DOUBLE_INTEGRATOR_H_
#define WORKBENCH_MODEL_DOUBLE_INTEGRATOR_H_

#include <memory>

#include "workbench/model/dynamics_model.h"

namespace workbench {

// A unit mass on a line, pushed by a force: x = (p [m], v [m/s]),
// u = a [m/s^2], pdot = v, vdot = u. The example of a model written as a
// templated functor instead of a multibody file; its block-move problem
// (p: 0 -> 1 m in 1 s, at rest at both ends, minimum integral of u^2) has
// the closed-form optimum u(t) = 6 - 12 t, integral u^2 dt = 12 m^2/s^3.
struct DoubleIntegratorDynamics {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

inline std::shared_ptr<const DynamicsModel> MakeDoubleIntegrator() {
  FunctorModelInfo info;
  info.name = "double_integrator";
  info.state_names = {"q.p", "v.p"};
  info.state_units = {"m", "m/s"};
  info.control_names = {"u.p"};
  info.control_units = {"m/s^2"};
  info.position_size = 1;
  return MakeFunctorModel(DoubleIntegratorDynamics{}, std::move(info));
}

}  // namespace workbench

#endif  // WORKBENCH_MODEL_DOUBLE_INTEGRATOR_H_
