#include "workbench/integrators/rollout.h"

#include <memory>
#include <stdexcept>

#include "workbench/integrators/collocation_error.h"

namespace workbench::integrators {

CvodeOptions RolloutCvodeDefaults() {
  CvodeOptions options;
  options.method = CvodeOptions::kBdf;
  options.rtol = 1e-8;
  options.atol = 1e-9;
  return options;
}

namespace {

// The compliant-ground ODE of one segment, u(t) from its interpolant, plus
// the pushes.
OdeSystem SegmentOde(const MultibodyModel& model,
                     const CollocationTrajectory& trajectory, int segment,
                     const RolloutOptions& options) {
  // Non-owning: the system lives only during this call's integration.
  const std::shared_ptr<const MultibodyModel> shared(
      &model, [](const MultibodyModel*) {});
  const CollocationTrajectory* traj = &trajectory;
  OdeSystem system =
      MakeCompliantGroundOde(shared, options.ground,
                             [traj, segment](double t, const Eigen::VectorXd&) {
                               return traj->EvaluateOnSegment(segment, t).u;
                             });
  if (options.perturbations.empty()) return system;
  const std::vector<Perturbation>* pushes = &options.perturbations;
  const int n = model.dof();
  system.rhs = [base = system.rhs, &model, pushes, n](
                   double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    base(t, x, xdot);
    const Eigen::VectorXd q = x.head(n);
    xdot->tail(n) += PerturbationAcceleration<double>(model, *pushes, t, q);
  };
  return system;
}

}  // namespace

RolloutResult RolloutOnCompliantGround(const DynamicsModel& model,
                                       const CollocationTrajectory& trajectory,
                                       const RolloutOptions& options) {
  const MultibodyModel* mb = model.multibody();
  if (mb == nullptr) {
    throw std::invalid_argument("rollout: model '" + model.name() +
                                "' is not a multibody tree");
  }
  const TrajectoryPoint& first = trajectory.points().front();
  if (first.x.size() != model.state_size() ||
      first.u.size() != model.control_size()) {
    throw std::invalid_argument("rollout: the trajectory does not fit model '" +
                                model.name() + "'");
  }
  if (options.samples_per_segment < 1) {
    throw std::invalid_argument("rollout: samples_per_segment must be >= 1");
  }
  const int nx = model.state_size();
  const Eigen::VectorXd thresholds = DivergenceThresholds(
      model, options.position_threshold, options.angle_threshold);
  RolloutResult result;
  result.status = IntegrationResult::kSuccess;
  result.max_drift = Eigen::VectorXd::Zero(nx);
  result.max_drift_time = Eigen::VectorXd::Zero(nx);
  auto record = [&](int segment, double t, const Eigen::VectorXd& sim) {
    const Eigen::VectorXd plan = trajectory.EvaluateOnSegment(segment, t).x;
    const Eigen::VectorXd drift = (sim - plan).cwiseAbs();
    result.times.push_back(t);
    result.simulated.push_back(sim);
    result.planned.push_back(plan);
    result.drift.push_back(drift);
    for (int i = 0; i < nx; ++i) {
      if (!(drift[i] <= result.max_drift[i])) {
        result.max_drift[i] = drift[i];
        result.max_drift_time[i] = t;
      }
    }
  };
  Eigen::VectorXd x =
      trajectory.EvaluateOnSegment(0, trajectory.start_time()).x;
  record(0, trajectory.start_time(), x);
  const int samples = options.samples_per_segment;
  for (int s = 0; s < trajectory.segment_count(); ++s) {
    const double t0 = trajectory.knot_times()[s];
    const double t1 = trajectory.knot_times()[s + 1];
    std::vector<double> times;
    for (int k = 0; k <= samples; ++k) {
      times.push_back(k == samples ? t1 : t0 + (t1 - t0) * k / samples);
    }
    const IntegrationResult r = Integrate(
        SegmentOde(*mb, trajectory, s, options), x, times, options.cvode);
    result.steps += r.steps;
    for (size_t k = 1; k < r.states.size(); ++k) {
      record(s, r.times[k], r.states[k]);
    }
    if (!r.ok()) {
      result.status = r.status;
      result.message = r.message;
      break;
    }
    x = r.states.back();
  }
  result.divergence = FirstCrossing(result.times, result.drift, thresholds);
  return result;
}

}  // namespace workbench::integrators
