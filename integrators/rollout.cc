#include "workbench/integrators/rollout.h"

#include <memory>
#include <stdexcept>

#include "workbench/integrators/collocation_error.h"

namespace workbench::integrators {

CvodeOptions RolloutCvodeDefaults() {
  return {.method = CvodeOptions::kBdf, .rtol = 1e-8, .atol = 1e-9};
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
  RolloutResult result;
  SampleSegmentBySegment(
      trajectory, 0, options.samples_per_segment, options.cvode,
      [&](int s) { return SegmentOde(*mb, trajectory, s, options); }, &result);
  const Eigen::VectorXd thresholds = DivergenceThresholds(
      model, options.position_threshold, options.angle_threshold);
  result.divergence = FirstCrossing(result.times, result.drift, thresholds);
  return result;
}

}  // namespace workbench::integrators
