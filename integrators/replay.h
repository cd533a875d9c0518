#ifndef INTEGRATORS_REPLAY_H_
#define INTEGRATORS_REPLAY_H_

// Prescribed-force replay of a collocation plan: the model's real dynamics
// driven by the plan's own controls and contact forces,
//
//   xdot_sim = f(x_sim, u(t), lambda(t)),   x_sim(t_0) = x(t_0),
//
// with u and lambda the scheme's interpolants (CollocationTrajectory), f the
// state equation of the plan (PlanStateDerivative in collocation_error.h,
// pushes included) and CVODE (cvode_integrator.h; dense Jacobian df/dx by
// automatic differentiation, multibody_ode.h). The drift
// d_i(t) = |x_sim,i(t) - x_i(t)| is the plan's global error against the real
// dynamics: for a smooth problem it falls as h^p, p the scheme's state order
// at the knots, capped by the order of its state interpolant between them.
//
// The per-segment version restarts from the plan at every knot,
// x_sim(t_k) = x(t_k), and integrates one segment: the local defect of the
// real dynamics, d(t) ~ |integral_{t_k}^t eps dt| <= eta_k (eps of eq.
// 4.5.7), measured without eps's quadrature.
//
// u(t) and lambda(t) are smooth inside a segment but only continuous at the
// knots, so CVODE is started afresh at every knot (never asked to step over
// a kink). Drift is sampled at `samples_per_segment` + 1 uniform times per
// segment: maxima are over those samples.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "workbench/integrators/cvode_integrator.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/transcription/trajectory.h"
#include "workbench/transcription/transcription_options.h"

namespace workbench::integrators {

// CVODE BDF with tolerances far below the drifts of interest (1e-6 and
// more): rtol 1e-10, atol 1e-10 in each state's unit.
CvodeOptions ReplayCvodeDefaults();

// A simulation sampled against the plan: the samples reached, times (s),
// simulated and planned states and the drift |sim - plan| per state row (in
// the row's unit), with the largest drift per row and when it was reached.
struct DriftSamples {
  IntegrationResult::Status status = IntegrationResult::kOther;
  std::string message;  // empty on success, else CVODE's message
  std::vector<double> times;
  std::vector<Eigen::VectorXd> simulated, planned, drift;
  Eigen::VectorXd max_drift;       // over the samples, per row
  Eigen::VectorXd max_drift_time;  // s
  long steps = 0;
  bool ok() const { return status == IntegrationResult::kSuccess; }
};

// Integrates the plan's segments one after the other from its state at knot
// `start_knot`, segment s by `segment_ode(s)` with CVODE started afresh at
// every knot, into *samples: the state at the knot, then
// `samples_per_segment` uniform samples per segment. After each segment,
// `after_segment(s, first)` (when given) sees samples from index `first`
// (the segment's start) on. The first failure ends it, its status and
// message in *samples.
void SampleSegmentBySegment(
    const CollocationTrajectory& trajectory, int start_knot,
    int samples_per_segment, const CvodeOptions& cvode,
    const std::function<OdeSystem(int segment)>& segment_ode,
    DriftSamples* samples,
    const std::function<void(int segment, size_t first)>& after_segment = {},
    const Eigen::VectorXd& start_offset = {});

struct ReplayOptions {
  CvodeOptions cvode = ReplayCvodeDefaults();
  int samples_per_segment = 10;             // >= 1
  std::vector<Perturbation> perturbations;  // the task's pushes
  // Whole-horizon replay only: start from the plan at this knot,
  // x_sim(t_k) = x(t_k), 0 <= start_knot < segment count.
  int start_knot = 0;
  // Whole-horizon replay only: added to the start state (each row in its
  // unit); empty for none.
  Eigen::VectorXd start_offset;
};

// First time some coordinate's drift exceeds its threshold.
struct ThresholdCrossing {
  double time = std::numeric_limits<double>::quiet_NaN();  // s; NaN = never
  int component = -1;                                      // state row
  bool crossed() const { return component >= 0; }
};

// Thresholds per state row for "the plan diverged": `meters` on position
// rows in m, `radians` on position rows in rad, infinity elsewhere
// (velocities are not thresholded). Defaults 1 cm and 1 degree.
Eigen::VectorXd DivergenceThresholds(const DynamicsModel& model,
                                     double meters = 0.01,
                                     double radians = std::numbers::pi / 180.0);

// The first sample k with drift[k][i] > thresholds[i] for some i; ties at
// that sample go to the row exceeding its threshold most (relatively).
ThresholdCrossing FirstCrossing(const std::vector<double>& times,
                                const std::vector<Eigen::VectorXd>& drift,
                                const Eigen::VectorXd& thresholds);

struct ReplayResult : DriftSamples {
  // Max drift over the samples of each segment (segments x rows; NaN for
  // segments not reached).
  Eigen::MatrixXd segment_max_drift;
};

// The whole horizon from the plan's initial state (or from knot
// options.start_knot; earlier segments' rows of segment_max_drift are NaN
// and the samples start there). Failures (CVODE
// statuses) end the replay and are reported, never thrown; throws
// std::invalid_argument when the trajectory does not fit the model.
ReplayResult ReplayPrescribedForces(const DynamicsModel& model,
                                    const CollocationTrajectory& trajectory,
                                    const ReplayOptions& options = {});

// How fast the replay's own dynamics amplify an error (the open-loop
// instability that bounds every whole-horizon replay): the replay from
// x(t_0) + delta (delta added to every state row, in its unit) against the
// replay from x(t_0), both under the plan's u(t) and lambda(t). At the
// first time t_s some position row's separation reaches `saturation` (m or
// rad; the log-linear interpolation between samples), the growth rate is
// ln(saturation / delta) / (t_s - t_0) [1/s], a finite-time Lyapunov-like
// exponent: a local defect d then takes about ln(D / d) / rate to grow to
// D. Rate NaN when no row saturates before the reference replay ends.
struct ReplayGrowth {
  double delta = 1e-6;       // initial offset, every state row's unit
  double saturation = 1e-2;  // m or rad
  double time = std::numeric_limits<double>::quiet_NaN();  // t_s [s]
  double rate = std::numeric_limits<double>::quiet_NaN();  // 1/s
  int component = -1;                                      // its state row
  bool reached() const { return component >= 0; }
};

// The replay from x(t_0) + delta against `reference` (the replay of the
// same plan with the same options, from x(t_0)): growth of the separation
// up to `saturation`. Throws std::invalid_argument when delta or
// saturation is not positive, or saturation <= delta.
ReplayGrowth MeasureReplayGrowth(const DynamicsModel& model,
                                 const CollocationTrajectory& trajectory,
                                 const ReplayResult& reference,
                                 const ReplayOptions& options = {},
                                 double delta = 1e-6, double saturation = 1e-2);

struct SegmentDefect {
  int segment = 0;
  double t_start = 0.0, t_end = 0.0;  // s
  Eigen::VectorXd max_drift;          // over the segment's samples, per row
  Eigen::VectorXd end_drift;          // at t_end, per row
  IntegrationResult::Status status = IntegrationResult::kOther;
  std::string message;
};

// One CVODE integration per segment from x(t_k).
std::vector<SegmentDefect> ReplaySegments(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    const ReplayOptions& options = {});

}  // namespace workbench::integrators

#endif  // INTEGRATORS_REPLAY_H_
