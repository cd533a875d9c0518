#include "workbench/integrators/compliant_ground.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "workbench/integrators/multibody_ode.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {

double CompliantGroundOptions::FrictionCoefficient(
    const MultibodyModel& model) const {
  return friction_coefficient.has_value() ? *friction_coefficient
                                          : model.friction();
}

bool CompliantGroundOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!std::isfinite(stiffness) || stiffness <= 0.0) {
    return fail("stiffness: expected a finite value > 0 N/m");
  }
  if (!std::isfinite(damping) || damping < 0.0) {
    return fail("damping: expected a finite value >= 0 N s/m");
  }
  if (friction_coefficient.has_value() &&
      (!std::isfinite(*friction_coefficient) || *friction_coefficient < 0.0)) {
    return fail("friction_coefficient: expected a finite value >= 0");
  }
  if (!std::isfinite(friction_smoothing) || friction_smoothing <= 0.0) {
    return fail("friction_smoothing: expected a finite value > 0 m/s");
  }
  if (!std::isfinite(penetration_smoothing) || penetration_smoothing <= 0.0) {
    return fail("penetration_smoothing: expected a finite value > 0 m");
  }
  if (!std::isfinite(force_smoothing) || force_smoothing <= 0.0) {
    return fail("force_smoothing: expected a finite value > 0 N");
  }
  return true;
}

namespace {

// P_w(x) = x^3 / (x^2 + w^2) for x > 0, else 0 (header, smoothing).
template <typename T>
T SmoothPositivePart(const T& x, double width) {
  if (!(ToDouble(x) > 0.0)) return FromDouble<T>(0.0);
  const T x2 = x * x;
  return x2 * x / (x2 + FromDouble<T>(width * width));
}

// S_w(x) = x^2 / (x^2 + w^2) for x > 0, else 0.
template <typename T>
T SmoothStep(const T& x, double width) {
  if (!(ToDouble(x) > 0.0)) return FromDouble<T>(0.0);
  const T x2 = x * x;
  return x2 / (x2 + FromDouble<T>(width * width));
}

}  // namespace

template <typename T>
VectorX<T> CompliantContactForces(const MultibodyModel& model,
                                  const Eigen::Ref<const VectorX<T>>& q,
                                  const Eigen::Ref<const VectorX<T>>& qd,
                                  const CompliantGroundOptions& options) {
  using std::sqrt;
  const int c = model.contact_count();
  VectorX<T> lambda(2 * c);
  if (c == 0) return lambda;
  const VectorX<T> gap = Gap<T>(model, q);
  const Eigen::Matrix<T, 2, Eigen::Dynamic> velocity =
      ContactVelocities<T>(model, q, qd);
  const VectorX<T> slip = SlipVelocity<T>(model, q, qd);
  const Eigen::Vector2d normal = FloorNormal(model.floor());
  const double mu = options.FrictionCoefficient(model);
  const T slip_smoothing2 =
      FromDouble<T>(options.friction_smoothing * options.friction_smoothing);
  for (int i = 0; i < c; ++i) {
    const T penetration = -gap[i];  // m
    T normal_force = FromDouble<T>(0.0);
    if (ToDouble(penetration) > 0.0) {
      // Penetration rate -n^T v (m/s).
      const T penetration_rate = -(FromDouble<T>(normal[0]) * velocity(0, i) +
                                   FromDouble<T>(normal[1]) * velocity(1, i));
      const T spring =
          FromDouble<T>(options.stiffness) *
          SmoothPositivePart(penetration, options.penetration_smoothing);
      const T damper = FromDouble<T>(options.damping) *
                       SmoothStep(penetration, options.penetration_smoothing) *
                       penetration_rate;
      normal_force =
          SmoothPositivePart<T>(spring + damper, options.force_smoothing);
    }
    lambda[i] = normal_force;  // eq. (1), N
    // Eq. (2), N; zero whenever the normal force is.
    lambda[c + i] = FromDouble<T>(-mu) * normal_force * slip[i] /
                    sqrt(slip[i] * slip[i] + slip_smoothing2);
  }
  return lambda;
}

#define WORKBENCH_INSTANTIATE_COMPLIANT_GROUND(T)                 \
  template VectorX<T> CompliantContactForces<T>(                  \
      const MultibodyModel&, const Eigen::Ref<const VectorX<T>>&, \
      const Eigen::Ref<const VectorX<T>>&, const CompliantGroundOptions&);
WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_INSTANTIATE_COMPLIANT_GROUND)
#undef WORKBENCH_INSTANTIATE_COMPLIANT_GROUND

namespace {

// xdot = (qd, ForwardDynamics(q, qd, u, lambda(q, qd))) for any scalar,
// with u already evaluated (doubles).
template <typename T>
void CompliantGroundRhs(const MultibodyModel& model,
                        const CompliantGroundOptions& options,
                        const Eigen::VectorXd& u, const VectorX<T>& x,
                        VectorX<T>* xdot) {
  const int n = model.dof();
  const VectorX<T> q = x.head(n);
  const VectorX<T> qd = x.tail(n);
  const VectorX<T> lambda = CompliantContactForces<T>(model, q, qd, options);
  const VectorX<T> u_t = u.cast<T>();
  xdot->head(n) = qd;
  xdot->tail(n) = ForwardDynamics<T>(model, q, qd, u_t, lambda);
}

// u(t, x) checked for size; zero torque without a law.
Eigen::VectorXd EvaluateControl(const MultibodyModel& model,
                                const ControlLaw& control, double t,
                                const Eigen::VectorXd& x) {
  if (!control) return Eigen::VectorXd::Zero(model.actuated_count());
  Eigen::VectorXd u = control(t, x);
  if (u.size() != model.actuated_count()) {
    throw std::invalid_argument(
        "compliant ground ODE: the control law returned " +
        std::to_string(u.size()) + " torques, expected " +
        std::to_string(model.actuated_count()));
  }
  return u;
}

Eigen::VectorXd JetValues(const VectorX<OdeJet>& x) {
  Eigen::VectorXd values(x.size());
  for (int i = 0; i < x.size(); ++i) values[i] = x[i].a;
  return values;
}

}  // namespace

OdeSystem MakeCompliantGroundOde(std::shared_ptr<const MultibodyModel> model,
                                 const CompliantGroundOptions& options,
                                 ControlLaw control) {
  if (model == nullptr) {
    throw std::invalid_argument("MakeCompliantGroundOde: null model");
  }
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("MakeCompliantGroundOde: " + why);
  }
  auto shared_control = std::make_shared<const ControlLaw>(std::move(control));
  return MakeAutodiffOde(
      model->state_size(),
      [model, options, shared_control](double t, const Eigen::VectorXd& x,
                                       Eigen::VectorXd* xdot) {
        const Eigen::VectorXd u =
            EvaluateControl(*model, *shared_control, t, x);
        CompliantGroundRhs<double>(*model, options, u, x, xdot);
      },
      [model, options, shared_control](double t, const VectorX<OdeJet>& x,
                                       VectorX<OdeJet>* xdot) {
        // The control law is held constant in the Jacobian (header).
        const Eigen::VectorXd u =
            EvaluateControl(*model, *shared_control, t, JetValues(x));
        CompliantGroundRhs<OdeJet>(*model, options, u, x, xdot);
      });
}

}  // namespace workbench::integrators
