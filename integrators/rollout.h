#ifndef INTEGRATORS_ROLLOUT_H_
#define INTEGRATORS_ROLLOUT_H_

// Open-loop rollout of a plan on a compliant ground: would the plan execute?
// (thesis §4.7: the plan's states, controls and forces are only consistent
// with the dynamics at the collocation points.) The plan's controls u(t)
// (the scheme's interpolant) drive the multibody model from the plan's
// initial state; the contact forces are no longer prescribed but produced
// by the stiff spring-damper floor with regularized Coulomb friction of
// compliant_ground.h (eqs. (1)-(2) there):
//
//   xdot = (qd, M^-1 (B u(t) + J^T lambda_ground(q, qd) - C qd - g) + a_push)
//
// a_push the task's pushes (PerturbationAcceleration, collocation_error.h;
// left out of the Newton matrix, which CVODE tolerates). CVODE BDF with the
// dense AD Jacobian of compliant_ground.h, restarted at every knot where
// u(t) has a kink. The drift |x_sim - x_plan| per state row is sampled at
// samples_per_segment + 1 times per segment; the plan "diverges" at the
// first sample where a position in m drifts by more than
// position_threshold or an angle by more than angle_threshold.
//
// Every contact point of the model touches the compliant floor, including
// those a task disables for the optimization.

#include <Eigen/Core>
#include <numbers>
#include <string>
#include <vector>

#include "workbench/integrators/compliant_ground.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/integrators/replay.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/transcription/trajectory.h"
#include "workbench/transcription/transcription_options.h"

namespace workbench::integrators {

// CVODE BDF, rtol 1e-8, atol 1e-9 (m, rad, m/s, rad/s): the drifts of
// interest are millimetres and milliradians.
CvodeOptions RolloutCvodeDefaults();

struct RolloutOptions {
  CompliantGroundOptions ground;  // defaults documented in compliant_ground.h
  CvodeOptions cvode = RolloutCvodeDefaults();
  int samples_per_segment = 10;                       // >= 1
  double position_threshold = 0.01;                   // m
  double angle_threshold = std::numbers::pi / 180.0;  // rad (1 degree)
  std::vector<Perturbation> perturbations;            // the task's pushes
};

struct RolloutResult : DriftSamples {
  ThresholdCrossing divergence;  // first crossing of the thresholds
};

// Throws std::invalid_argument when the model is not a multibody tree, the
// trajectory does not fit it or the options are invalid; integration
// failures are statuses.
RolloutResult RolloutOnCompliantGround(const DynamicsModel& model,
                                       const CollocationTrajectory& trajectory,
                                       const RolloutOptions& options = {});

}  // namespace workbench::integrators

#endif  // INTEGRATORS_ROLLOUT_H_
