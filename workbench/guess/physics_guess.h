#ifndef WORKBENCH_GUESS_PHYSICS_GUESS_H_
#define WORKBENCH_GUESS_PHYSICS_GUESS_H_

// Physics-first initial guesses (thesis §4.6.3 and §6.2.2.1: the falling
// task converged only from a guess that already looked like a fall).
//
// 1. Simulate. From the task's initial state over its horizon T, CVODE
//    (BDF) integrates the model on the compliant floor of
//    integrators/compliant_ground.h, passive or under the PD posture hold
//      u = clamp(kp (q_target - q) - kd qd + u_stop, -u_max, u_max)
//    on the actuated joints (u_max the model's effort limits), with the
//    task's external pushes. u_stop are joint stops made by the actuators
//    (workbench/task/guess_spec.h): the transcription has no other force that
//    holds a joint at its position limit, so a passive fall through the
//    limits could not be followed. Samples are taken at every point of the
//    mesh (the control law is held constant in CVODE's Newton matrix).
//
// 2. Fit. On the transcription's own variables z (states, controls,
//    contact forces and slack gamma, accelerations), Ceres minimizes
//      1/2 |r_sample|^2 + 1/2 |r_defect|^2 + 1/2 |r_contact|^2
//        + 1/2 |r_smooth|^2
//    subject to the NLP's variable bounds (Ceres parameter bounds), with
//      r_sample  = W (z - z_sim) at every point: q, v (weight times
//                  velocity_time), u, and the contact variables of the
//                  compliant forces (lambda_perp, lambda_par+ = max(lambda_par,
//                  0), lambda_par- = max(-lambda_par, 0) in body weights,
//                  gamma = |slip|);
//      r_defect  = defect_weight c(z) over the scheme's defect rows and the
//                  dynamics rows (equalities c = 0 of the NLP);
//      r_contact = contact_weight times the violation of the NLP's contact
//                  rows (gap, friction cone, slip and complementarity
//                  inequalities; zero where satisfied);
//      r_smooth  = smoothness_weight (y_{k+1} - y_k) over consecutive points
//                  for u / 100 N m, forces and gamma.
//    The NLP's own constraint blocks (exact Jacobians by ceres::Jet of the
//    templated model, SparseNlp) are the residuals; one Ceres parameter block
//    per point, one residual block per constraint block, per point sample and
//    per pair of neighbours, solved by Levenberg-Marquardt with sparse normal
//    Cholesky (SuiteSparse) in active-set rounds (variables pressing on a
//    bound are held between rounds; physics_guess.cc). The start is the
//    simulation resampled at the points (Transcription::Pack). The result is
//    a point Ipopt can start from that nearly satisfies the collocation
//    equations, not a raw resampling of the simulation.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "workbench/task/task.h"
#include "workbench/transcription/transcription.h"

namespace workbench {

// What the simulation and the fit did.
struct PhysicsGuessReport {
  // Simulation.
  std::string simulation_status;    // CVODE status name, "success" if ok
  std::string simulation_message;   // CVODE's message when it failed
  double simulated_duration = 0.0;  // s reached (T on success)
  long simulation_steps = 0;
  double simulation_time = 0.0;  // s, wall clock
  // Fit: 1/2 sum of squares of each term (dimensionless, see the header),
  // at the resampled simulation (initial) and at the fitted point (final).
  struct Term {
    std::string name;  // "sample", "defect", "contact", "smoothness"
    int residuals = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
  };
  std::vector<Term> terms;
  int fit_iterations = 0;
  int fit_rounds = 0;  // active-set rounds of bounded Levenberg-Marquardt
  std::string fit_termination;  // Ceres' termination type and message
  double fit_time = 0.0;        // s, wall clock (Ceres only)
  // Largest violations of the NLP rows at the fitted point, in each row's
  // own unit (defects: m or rad, m/s or rad/s; dynamics: m/s^2 or rad/s^2
  // explicit, N or N m implicit; contact rows: m, m/s, body weights and
  // their products), and the 2-norms of the defect and dynamics rows at the
  // initial and the fitted points (same units).
  double max_defect = 0.0;
  double max_dynamics = 0.0;
  double max_contact = 0.0;
  double initial_collocation_norm = 0.0;
  double final_collocation_norm = 0.0;

  // One line per term and the totals, each value with its unit.
  std::string Format() const;
  // The report as a JSON object (keys with units), for summary.json.
  std::string Json() const;
};

struct PhysicsGuess {
  Eigen::VectorXd z;  // the fitted NLP vector of the transcription
  PhysicsGuessReport report;
};

// The simulated motion sampled at `times` (s, increasing, from 0): states,
// PD torques and compliant contact forces in the TrajectorySample layout
// (lambda in N). After a failed integration the last state reached is held
// and report->simulation_status says why. Throws InputError for a model
// without a multibody tree, an unknown posture or invalid options.
std::vector<TrajectorySample> SimulatePhysics(const TaskSpec& task,
                                              const std::vector<double>& times,
                                              PhysicsGuessReport* report);

// Simulates and fits on `transcription` (the task's first solve). Never
// throws for solver failures; throws InputError as SimulatePhysics.
PhysicsGuess FitPhysicsGuess(const TaskSpec& task,
                             const Transcription& transcription);

// The 2-norm of the defect and dynamics rows of `z` (each row in its own
// unit, see PhysicsGuessReport), the measure of how far a guess is from
// satisfying the collocation equations.
double CollocationResidualNorm(const Transcription& transcription,
                               const Eigen::VectorXd& z);

// The transcription of a task's first solve: its first knot count, and for
// a relaxed or penalty homotopy its first (loosest) step.
TranscriptionOptions FirstSolveOptions(const TaskSpec& task);

}  // namespace workbench

#endif  // WORKBENCH_GUESS_PHYSICS_GUESS_H_
