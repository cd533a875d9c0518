#include "workbench/integrators/collocation_error.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "workbench/common/time_window.h"
#include "workbench/integrators/quadrature.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {

template <typename T>
VectorX<T> PerturbationAcceleration(
    const MultibodyModel& model, const std::vector<Perturbation>& perturbations,
    double t, const VectorX<T>& q) {
  const int n = model.dof();
  VectorX<T> force = VectorX<T>::Zero(n);
  bool active = false;
  for (const Perturbation& push : perturbations) {
    if (!InTimeWindow(t, push.start, push.end)) continue;
    const int body = model.FindBody(push.body);
    if (body < 0) {
      throw std::invalid_argument("perturbation on unknown body '" + push.body +
                                  "'");
    }
    const Eigen::Matrix<T, 2, Eigen::Dynamic> jacobian =
        PointJacobian<T>(model, q, body, push.point);
    force += jacobian.transpose() * push.force.cast<T>();
    active = true;
  }
  if (!active) return force;
  const MatrixX<T> mass = MassMatrix<T>(model, q);
  return mass.llt().solve(force);
}

template <typename T>
void PlanStateDerivative(const DynamicsModel& model,
                         const std::vector<Perturbation>& perturbations,
                         double t, const VectorX<T>& x, const VectorX<T>& u,
                         const VectorX<T>& lambda, VectorX<T>* xdot) {
  model.StateDerivative(x, u, lambda, xdot);
  const MultibodyModel* mb = model.multibody();
  if (mb == nullptr || perturbations.empty()) return;
  const int n = mb->dof();
  xdot->tail(n) +=
      PerturbationAcceleration<T>(*mb, perturbations, t, x.head(n));
}

template Eigen::VectorXd PerturbationAcceleration<double>(
    const MultibodyModel&, const std::vector<Perturbation>&, double,
    const Eigen::VectorXd&);
template VectorX<Jet1> PerturbationAcceleration<Jet1>(
    const MultibodyModel&, const std::vector<Perturbation>&, double,
    const VectorX<Jet1>&);
template void PlanStateDerivative<double>(const DynamicsModel&,
                                          const std::vector<Perturbation>&,
                                          double, const Eigen::VectorXd&,
                                          const Eigen::VectorXd&,
                                          const Eigen::VectorXd&,
                                          Eigen::VectorXd*);
template void PlanStateDerivative<Jet1>(const DynamicsModel&,
                                        const std::vector<Perturbation>&,
                                        double, const VectorX<Jet1>&,
                                        const VectorX<Jet1>&,
                                        const VectorX<Jet1>&, VectorX<Jet1>*);

namespace {

void CheckSizes(const DynamicsModel& model,
                const CollocationTrajectory& trajectory) {
  const TrajectoryPoint& p = trajectory.points().front();
  if (p.x.size() != model.state_size() || p.u.size() != model.control_size() ||
      p.lambda.size() != 2 * model.contact_count() ||
      trajectory.position_size() != model.position_size()) {
    throw std::invalid_argument(
        "collocation error: the trajectory does not "
        "fit model '" +
        model.name() + "'");
  }
}

}  // namespace

Eigen::VectorXd CollocationResidualOnSegment(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    int segment, double t, const std::vector<Perturbation>& perturbations) {
  const TrajectorySample s = trajectory.EvaluateOnSegment(segment, t);
  Eigen::VectorXd f;
  PlanStateDerivative<double>(model, perturbations, t, s.x, s.u, s.lambda, &f);
  return f - s.xdot;
}

Eigen::VectorXd CollocationResidual(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    double t, const std::vector<Perturbation>& perturbations) {
  return CollocationResidualOnSegment(
      model, trajectory, trajectory.FindSegment(t), t, perturbations);
}

Eigen::VectorXd CollocationResidual(const DynamicsModel& model,
                                    const CollocationTrajectory& trajectory,
                                    double t) {
  return CollocationResidual(model, trajectory, t, {});
}

Eigen::VectorXd RelativeErrorScale(const CollocationTrajectory& trajectory) {
  const int nx = static_cast<int>(trajectory.points().front().x.size());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(nx);
  for (const TrajectoryPoint& p : trajectory.points()) {
    w = w.cwiseMax(p.x.cwiseAbs());
    if (p.xdot.size() == nx) w = w.cwiseMax(p.xdot.cwiseAbs());
  }
  return w;
}

std::vector<SegmentError> ComputeCollocationErrors(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    const CollocationErrorOptions& options) {
  CheckSizes(model, trajectory);
  const int nx = model.state_size();
  const Eigen::VectorXd scale =
      Eigen::VectorXd::Ones(nx) + RelativeErrorScale(trajectory);
  AbsoluteIntegralOptions quadrature;
  quadrature.points = options.quadrature_points;
  quadrature.samples = options.scan_samples;
  quadrature.rtol = options.quadrature_rtol;
  quadrature.max_pieces = options.max_pieces;
  std::vector<SegmentError> errors;
  for (int s = 0; s < trajectory.segment_count(); ++s) {
    const double t0 = trajectory.knot_times()[s];
    const double t1 = trajectory.knot_times()[s + 1];
    quadrature.component_atol =
        options.quadrature_atol_scale * (t1 - t0) * scale;
    const AbsoluteIntegralResult r = IntegrateAbsolute(
        [&](double t) {
          return CollocationResidualOnSegment(model, trajectory, s, t,
                                              options.perturbations);
        },
        nx, t0, t1, quadrature);
    SegmentError e;
    e.segment = s;
    e.t_start = t0;
    e.t_end = t1;
    e.eta = r.integral;
    e.relative_eta = r.integral.cwiseQuotient(scale);
    e.eta_error = r.error_estimate;
    e.max_residual = r.max_abs;
    e.max_residual_time = r.argmax;
    e.quadrature_converged = r.converged;
    errors.push_back(std::move(e));
  }
  return errors;
}

std::string PerSecond(const std::string& unit) {
  if (unit.size() >= 2 && unit.compare(unit.size() - 2, 2, "/s") == 0) {
    return unit + "^2";
  }
  return unit + "/s";
}

std::vector<std::string> ResidualUnits(const DynamicsModel& model) {
  std::vector<std::string> units = model.StateUnits();
  for (std::string& u : units) u = PerSecond(u);
  return units;
}

std::vector<std::string> EtaUnits(const DynamicsModel& model) {
  return model.StateUnits();
}

}  // namespace workbench::integrators
