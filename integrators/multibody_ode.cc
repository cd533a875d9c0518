#include "workbench/integrators/multibody_ode.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {

Eigen::MatrixXd AutodiffJacobian(const JetRhs& rhs_jet, double t,
                                 const Eigen::VectorXd& x) {
  const int size = static_cast<int>(x.size());
  constexpr int kChunk = kJetChunk;
  const OdeJet nan(std::numeric_limits<double>::quiet_NaN());
  Eigen::MatrixXd jac(size, size);
  VectorX<OdeJet> x_jet(size);
  VectorX<OdeJet> f_jet(size);
  for (int start = 0; start < size; start += kChunk) {
    // Seed columns start .. start + kChunk - 1 with unit directions.
    for (int i = 0; i < size; ++i) {
      x_jet[i] = OdeJet(x[i]);
      if (i >= start && i < start + kChunk) x_jet[i].v[i - start] = 1.0;
    }
    f_jet.setConstant(nan);
    rhs_jet(t, x_jet, &f_jet);
    if (f_jet.size() != size) {
      throw std::logic_error(
          "AutodiffJacobian: the Jet right-hand side "
          "resized xdot to " +
          std::to_string(f_jet.size()) + ", expected " + std::to_string(size));
    }
    const int columns = std::min(kChunk, size - start);
    for (int r = 0; r < size; ++r) {
      for (int c = 0; c < columns; ++c) jac(r, start + c) = f_jet[r].v[c];
    }
  }
  return jac;
}

OdeSystem MakeAutodiffOde(int size, ScalarRhs rhs, JetRhs rhs_jet) {
  OdeSystem system;
  system.size = size;
  system.rhs = std::move(rhs);
  system.jacobian = [rhs_jet = std::move(rhs_jet)](double t,
                                                   const Eigen::VectorXd& x,
                                                   Eigen::MatrixXd* jac) {
    *jac = AutodiffJacobian(rhs_jet, t, x);
  };
  return system;
}

namespace {

// xdot = (qd, ForwardDynamics(q, qd, u = 0, lambda = empty)), any scalar.
template <typename T>
void PassiveRhs(const MultibodyModel& model, const VectorX<T>& x,
                VectorX<T>* xdot) {
  const int n = model.dof();
  const VectorX<T> u =
      VectorX<T>::Constant(model.actuated_count(), FromDouble<T>(0.0));
  const VectorX<T> lambda(0);
  xdot->head(n) = x.tail(n);
  xdot->tail(n) = ForwardDynamics<T>(model, x.head(n), x.tail(n), u, lambda);
}

}  // namespace

OdeSystem MakeMultibodyOde(std::shared_ptr<const MultibodyModel> model) {
  if (model == nullptr) {
    throw std::invalid_argument("MakeMultibodyOde: null model");
  }
  const int size = model->state_size();
  return MakeAutodiffOde(
      size,
      [model](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
        PassiveRhs<double>(*model, x, xdot);
      },
      [model](double, const VectorX<OdeJet>& x, VectorX<OdeJet>* xdot) {
        PassiveRhs<OdeJet>(*model, x, xdot);
      });
}

OdeSystem MakeDynamicsOde(std::shared_ptr<const DynamicsModel> model,
                          const Eigen::VectorXd& u) {
  if (model == nullptr) {
    throw std::invalid_argument("MakeDynamicsOde: null model");
  }
  if (u.size() != model->control_size()) {
    throw std::invalid_argument("MakeDynamicsOde: model '" + model->name() +
                                "' expects " +
                                std::to_string(model->control_size()) +
                                " controls, got " + std::to_string(u.size()));
  }
  const VectorX<OdeJet> u_jet = u.cast<OdeJet>();
  return MakeAutodiffOde(
      model->state_size(),
      [model, u](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
        model->StateDerivative(x, u, Eigen::VectorXd(), xdot);
      },
      [model, u_jet](double, const VectorX<OdeJet>& x, VectorX<OdeJet>* xdot) {
        model->StateDerivative(x, u_jet, VectorX<OdeJet>(), xdot);
      });
}

Eigen::VectorXd MultibodyState(const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd) {
  if (q.size() != qd.size()) {
    throw std::invalid_argument("MultibodyState: q and qd differ in size");
  }
  Eigen::VectorXd x(q.size() + qd.size());
  x << q, qd;
  return x;
}

Energy StateEnergy(const MultibodyModel& model, const Eigen::VectorXd& x) {
  const int n = model.dof();
  if (x.size() != 2 * n) {
    throw std::invalid_argument("StateEnergy: expected a state of size " +
                                std::to_string(2 * n));
  }
  const Eigen::VectorXd q = x.head(n);
  const Eigen::VectorXd qd = x.tail(n);
  Energy energy;
  energy.kinetic = KineticEnergy<double>(model, q, qd);
  energy.potential = PotentialEnergy<double>(model, q);
  return energy;
}

}  // namespace workbench::integrators
