#ifndef INTEGRATORS_COLLOCATION_ERROR_H_
#define INTEGRATORS_COLLOCATION_ERROR_H_

// The error in the dynamics of a collocation trajectory between its points
// (thesis §4.5, eqs. 4.5.7-4.5.8; Betts, "Practical Methods for Optimal
// Control and Estimation Using Nonlinear Programming", 2nd ed., SIAM 2010,
// §4.7.1):
//
//   eps(t)  = f(x(t), u(t), lambda(t)) - xdot(t)                  (4.5.7)
//   eta_k,i = integral_{t_k}^{t_k+1} |eps_i(t)| dt                (4.5.8)
//
// where x, xdot, u and lambda are the scheme's own interpolants
// (CollocationTrajectory::EvaluateOnSegment; trapezoid: eqs. 4.5.3-4.5.6) and
// f the model's state equation (eq. 3.3.5), plus the accelerations of the
// task's external pushes where it has any (PlanStateDerivative below). eps
// vanishes at every collocated point (to the solver's tolerance) and is a
// smooth function of t inside a segment.
//
// Units, per state row i: for a mechanical model x = (q, v), the position
// rows' eps_i = v_i(t) - qdot_i(t) is in m/s or rad/s and their eta in m or
// rad; the velocity rows' eps_i (the acceleration equation) is in m/s^2 or
// rad/s^2 and their eta in m/s or rad/s. Second-order schemes
// (trapezoidal_2nd, hermite_simpson_2nd) build qdot = v into the interpolant,
// so their position rows vanish to round-off and the velocity rows carry the
// whole error. A first-order model's row i has eps in [x_i]/s, eta in [x_i].
//
// Relative form for mesh refinement (Betts §4.7.1; PSOPT normalizes the same
// way):  relative_eta_k,i = eta_k,i / (1 + w_i),
//   w_i = max over every knot and collocation point of max(|x_i|, |xdot_i|),
// the numbers taken in SI units (the sum mixes units by that convention; the
// result is used as a dimensionless ratio only). Never averaged across rows.
//
// Quadrature (integrators/quadrature.h, IntegrateAbsolute): |eps_i| has a
// kink wherever eps_i changes sign, so each segment is split at the sign
// changes found on a scan of `scan_samples` points, and each piece is
// integrated with `quadrature_points`-point Gauss-Legendre and step doubling,
// bisecting until every row's estimate is below max(rtol eta_i, atol_i) with
// atol_i = atol_scale h (1 + w_i) (the round-off level of eps_i times h). The
// default rtol of 1e-9 keeps the quadrature error nine orders below eta itself;
// SegmentError::eta_error reports the estimate.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/transcription/trajectory.h"
#include "workbench/transcription/transcription_options.h"

namespace workbench::integrators {

struct SegmentError {
  int segment = 0;
  double t_start = 0.0, t_end = 0.0;  // s
  Eigen::VectorXd eta;                // per state row, in the row's state unit
  Eigen::VectorXd relative_eta;       // eta_i / (1 + w_i), dimensionless
  Eigen::VectorXd eta_error;          // quadrature error estimate of eta_i
  // max |eps_i| over the points where eps was evaluated (units of eps_i)
  // and the time of that maximum (s).
  Eigen::VectorXd max_residual;
  Eigen::VectorXd max_residual_time;
  bool quadrature_converged = false;
};

struct CollocationErrorOptions {
  int quadrature_points = 8;  // Gauss-Legendre points per piece, 1..64
  int scan_samples = 64;      // sign-change scan per segment
  double quadrature_rtol = 1e-9;
  double quadrature_atol_scale = 1e-14;  // atol_i = scale h (1 + w_i)
  int max_pieces = 1024;                 // per segment
  // The task's external pushes (TranscriptionOptions::perturbations),
  // applied to eps as the transcription does.
  std::vector<Perturbation> perturbations;
};

// eps(t) on the segment containing t (CollocationTrajectory::FindSegment:
// a shared knot belongs to the segment it starts). At a knot collocated
// only as the end of the previous segment (backward Euler, Radau) use
// CollocationResidualOnSegment with that segment.
Eigen::VectorXd CollocationResidual(const DynamicsModel& model,
                                    const CollocationTrajectory& trajectory,
                                    double t);
Eigen::VectorXd CollocationResidual(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    double t, const std::vector<Perturbation>& perturbations);
Eigen::VectorXd CollocationResidualOnSegment(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    int segment, double t, const std::vector<Perturbation>& perturbations = {});

// eta, relative eta and the quadrature's estimate for every segment.
// Throws std::invalid_argument when the trajectory does not fit the model.
std::vector<SegmentError> ComputeCollocationErrors(
    const DynamicsModel& model, const CollocationTrajectory& trajectory,
    const CollocationErrorOptions& options = {});

// w_i of the relative form: max over the trajectory's points of
// max(|x_i|, |xdot_i|).
Eigen::VectorXd RelativeErrorScale(const CollocationTrajectory& trajectory);

// Units of eps_i ("m/s", "rad/s^2", ...) and of eta_i (the state units).
std::vector<std::string> ResidualUnits(const DynamicsModel& model);
std::vector<std::string> EtaUnits(const DynamicsModel& model);
// "m" -> "m/s", "m/s" -> "m/s^2", "rad/s" -> "rad/s^2", other U -> "U/s".
std::string PerSecond(const std::string& unit);

// The state equation the plan was solved for: model.StateDerivative(x, u,
// lambda) plus, for a multibody model, PerturbationAcceleration on the
// velocity rows. Instantiated for double and Jet1.
template <typename T>
void PlanStateDerivative(const DynamicsModel& model,
                         const std::vector<Perturbation>& perturbations,
                         double t, const VectorX<T>& x, const VectorX<T>& u,
                         const VectorX<T>& lambda, VectorX<T>* xdot);

// qdd of the pushes p active at t (start <= t <= end, as the transcription
// imposes them at its points): M(q)^-1 sum_p J_p(q)^T F_p, J_p the 2 x n
// Jacobian of the push's body point and F_p its world force (N); zero when
// none is active. Throws std::invalid_argument for an unknown body.
// Instantiated for double and Jet1.
template <typename T>
VectorX<T> PerturbationAcceleration(
    const MultibodyModel& model, const std::vector<Perturbation>& perturbations,
    double t, const VectorX<T>& q);

}  // namespace workbench::integrators

#endif  // INTEGRATORS_COLLOCATION_ERROR_H_
