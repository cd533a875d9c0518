#include "workbench/integrators/replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "workbench/integrators/collocation_error.h"
#include "workbench/integrators/multibody_ode.h"

namespace workbench::integrators {

CvodeOptions ReplayCvodeDefaults() {
  return {.method = CvodeOptions::kBdf, .rtol = 1e-10, .atol = 1e-10};
}

Eigen::VectorXd DivergenceThresholds(const DynamicsModel& model, double meters,
                                     double radians) {
  const int nx = model.state_size();
  const int nq = model.position_size();
  const std::vector<std::string> units = model.StateUnits();
  Eigen::VectorXd thresholds =
      Eigen::VectorXd::Constant(nx, std::numeric_limits<double>::infinity());
  const int positions = nq > 0 ? nq : nx;
  for (int i = 0; i < positions; ++i) {
    if (units[i] == "m") thresholds[i] = meters;
    if (units[i] == "rad") thresholds[i] = radians;
  }
  return thresholds;
}

ThresholdCrossing FirstCrossing(const std::vector<double>& times,
                                const std::vector<Eigen::VectorXd>& drift,
                                const Eigen::VectorXd& thresholds) {
  ThresholdCrossing crossing;
  for (size_t k = 0; k < times.size() && k < drift.size(); ++k) {
    double worst = 1.0;
    for (int i = 0; i < thresholds.size(); ++i) {
      const double ratio = drift[k][i] / thresholds[i];
      // A non-finite drift (the simulation blew up) counts as crossed.
      if (ratio > worst || std::isnan(drift[k][i])) {
        worst = std::isnan(drift[k][i]) ? kInfinity : ratio;
        crossing.component = i;
      }
    }
    if (crossing.crossed()) {
      crossing.time = times[k];
      return crossing;
    }
  }
  return crossing;
}

namespace {

void CheckFits(const DynamicsModel& model,
               const CollocationTrajectory& trajectory,
               const ReplayOptions& options) {
  const TrajectoryPoint& p = trajectory.points().front();
  if (p.x.size() != model.state_size() || p.u.size() != model.control_size() ||
      p.lambda.size() != 2 * model.contact_count()) {
    throw std::invalid_argument("replay: the trajectory does not fit model '" +
                                model.name() + "'");
  }
  if (options.samples_per_segment < 1) {
    throw std::invalid_argument("replay: samples_per_segment must be >= 1");
  }
  if (options.start_knot < 0 ||
      options.start_knot >= trajectory.segment_count()) {
    throw std::invalid_argument("replay: start_knot out of range");
  }
}

// xdot = f(x, u(t), lambda(t)) on one segment, u and lambda from the
// segment's interpolant.
OdeSystem SegmentOde(const DynamicsModel& model,
                     const CollocationTrajectory& trajectory, int segment,
                     const std::vector<Perturbation>& perturbations) {
  const DynamicsModel* m = &model;
  const CollocationTrajectory* traj = &trajectory;
  const std::vector<Perturbation>* pushes = &perturbations;
  return MakeAutodiffOde(
      model.state_size(),
      [m, traj, pushes, segment](double t, const Eigen::VectorXd& x,
                                 Eigen::VectorXd* xdot) {
        const TrajectorySample s = traj->EvaluateOnSegment(segment, t);
        PlanStateDerivative<double>(*m, *pushes, t, x, s.u, s.lambda, xdot);
      },
      [m, traj, pushes, segment](double t, const VectorX<OdeJet>& x,
                                 VectorX<OdeJet>* xdot) {
        const TrajectorySample s = traj->EvaluateOnSegment(segment, t);
        const VectorX<OdeJet> u = s.u.cast<OdeJet>();
        const VectorX<OdeJet> lambda = s.lambda.cast<OdeJet>();
        PlanStateDerivative<OdeJet>(*m, *pushes, t, x, u, lambda, xdot);
      });
}

std::vector<double> SegmentTimes(const CollocationTrajectory& trajectory,
                                 int segment, int samples) {
  const double t0 = trajectory.knot_times()[segment];
  const double t1 = trajectory.knot_times()[segment + 1];
  std::vector<double> times;
  for (int k = 0; k <= samples; ++k) {
    times.push_back(k == samples ? t1 : t0 + (t1 - t0) * k / samples);
  }
  return times;
}

Eigen::VectorXd PlannedState(const CollocationTrajectory& trajectory,
                             int segment, double t) {
  return trajectory.EvaluateOnSegment(segment, t).x;
}

}  // namespace

void SampleSegmentBySegment(
    const CollocationTrajectory& trajectory, int start_knot,
    int samples_per_segment, const CvodeOptions& cvode,
    const std::function<OdeSystem(int segment)>& segment_ode,
    DriftSamples* samples,
    const std::function<void(int segment, size_t first)>& after_segment,
    const Eigen::VectorXd& start_offset) {
  const double t_start = trajectory.knot_times()[start_knot];
  Eigen::VectorXd x = PlannedState(trajectory, start_knot, t_start);
  if (start_offset.size() == x.size()) x += start_offset;
  const int nx = static_cast<int>(x.size());
  samples->status = IntegrationResult::kSuccess;
  samples->max_drift = Eigen::VectorXd::Zero(nx);
  samples->max_drift_time = Eigen::VectorXd::Zero(nx);
  auto record = [&](int segment, double t, const Eigen::VectorXd& sim) {
    const Eigen::VectorXd plan = PlannedState(trajectory, segment, t);
    const Eigen::VectorXd drift = (sim - plan).cwiseAbs();
    samples->times.push_back(t);
    samples->simulated.push_back(sim);
    samples->planned.push_back(plan);
    samples->drift.push_back(drift);
    for (int i = 0; i < nx; ++i) {
      if (!(drift[i] <= samples->max_drift[i])) {  // NaN propagates
        samples->max_drift[i] = drift[i];
        samples->max_drift_time[i] = t;
      }
    }
  };
  record(start_knot, t_start, x);
  for (int s = start_knot; s < trajectory.segment_count(); ++s) {
    const size_t first = samples->drift.size() - 1;  // the segment's start
    const IntegrationResult r =
        Integrate(segment_ode(s), x,
                  SegmentTimes(trajectory, s, samples_per_segment), cvode);
    samples->steps += r.steps;
    for (size_t k = 1; k < r.states.size(); ++k) {
      record(s, r.times[k], r.states[k]);
    }
    if (after_segment) after_segment(s, first);
    if (!r.ok()) {
      samples->status = r.status;
      samples->message = r.message;
      return;
    }
    x = r.states.back();
  }
}

ReplayResult ReplayPrescribedForces(const DynamicsModel& model,
                                    const CollocationTrajectory& trajectory,
                                    const ReplayOptions& options) {
  CheckFits(model, trajectory, options);
  const int nx = model.state_size();
  ReplayResult result;
  result.segment_max_drift = Eigen::MatrixXd::Constant(
      trajectory.segment_count(), nx, std::numeric_limits<double>::quiet_NaN());
  SampleSegmentBySegment(
      trajectory, options.start_knot, options.samples_per_segment,
      options.cvode,
      [&](int s) {
        return SegmentOde(model, trajectory, s, options.perturbations);
      },
      &result,
      [&](int s, size_t first) {
        for (int i = 0; i < nx; ++i) {
          double worst = 0.0;
          for (size_t k = first; k < result.drift.size(); ++k) {
            if (!(result.drift[k][i] <= worst)) worst = result.drift[k][i];
          }
          result.segment_max_drift(s, i) = worst;
        }
      },
      options.start_offset);
  return result;
}

ReplayGrowth MeasureReplayGrowth(const DynamicsModel& model,
                                 const CollocationTrajectory& trajectory,
                                 const ReplayResult& reference,
                                 const ReplayOptions& options, double delta,
                                 double saturation) {
  if (!(delta > 0.0) || !(saturation > delta)) {
    throw std::invalid_argument(
        "replay growth: expected 0 < delta < saturation");
  }
  ReplayGrowth growth;
  growth.delta = delta;
  growth.saturation = saturation;
  ReplayOptions offset = options;
  offset.start_offset = Eigen::VectorXd::Constant(model.state_size(), delta);
  const ReplayResult perturbed =
      ReplayPrescribedForces(model, trajectory, offset);
  const size_t samples =
      std::min(perturbed.simulated.size(), reference.simulated.size());
  const int nq = model.position_size();
  const double t0 = reference.times.empty() ? 0.0 : reference.times.front();
  for (size_t k = 1; k < samples; ++k) {
    for (int i = 0; i < nq; ++i) {
      const double now =
          std::abs(perturbed.simulated[k][i] - reference.simulated[k][i]);
      if (!(now >= saturation)) continue;
      const double before = std::max(std::abs(perturbed.simulated[k - 1][i] -
                                              reference.simulated[k - 1][i]),
                                     std::numeric_limits<double>::min());
      // ln(separation) linear between the two samples.
      const double w = before >= saturation ? 0.0
                                            : std::log(saturation / before) /
                                                  std::log(now / before);
      const double t = reference.times[k - 1] +
                       w * (reference.times[k] - reference.times[k - 1]);
      if (!growth.reached() || t < growth.time) {
        growth.time = t;
        growth.component = i;
      }
    }
    if (growth.reached()) break;
  }
  if (growth.reached() && growth.time > t0) {
    growth.rate = std::log(saturation / delta) / (growth.time - t0);
  }
  return growth;
}

std::vector<SegmentDefect> ReplaySegments(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    const ReplayOptions& options) {
  CheckFits(model, trajectory, options);
  const int nx = model.state_size();
  std::vector<SegmentDefect> defects;
  for (int s = 0; s < trajectory.segment_count(); ++s) {
    const std::vector<double> times =
        SegmentTimes(trajectory, s, options.samples_per_segment);
    const IntegrationResult r = Integrate(
        SegmentOde(model, trajectory, s, options.perturbations),
        PlannedState(trajectory, s, times.front()), times, options.cvode);
    SegmentDefect d;
    d.segment = s;
    d.t_start = times.front();
    d.t_end = times.back();
    d.status = r.status;
    d.message = r.message;
    d.max_drift = Eigen::VectorXd::Zero(nx);
    d.end_drift =
        Eigen::VectorXd::Constant(nx, std::numeric_limits<double>::quiet_NaN());
    for (size_t k = 0; k < r.states.size(); ++k) {
      const Eigen::VectorXd drift =
          (r.states[k] - PlannedState(trajectory, s, r.times[k])).cwiseAbs();
      d.max_drift = d.max_drift.cwiseMax(drift);
      if (r.ok() && k + 1 == r.states.size()) d.end_drift = drift;
    }
    if (!r.ok()) d.max_drift.setConstant(std::nan(""));
    defects.push_back(std::move(d));
  }
  return defects;
}

}  // namespace workbench::integrators
