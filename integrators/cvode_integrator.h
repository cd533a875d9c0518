#ifndef INTEGRATORS_CVODE_INTEGRATOR_H_
#define INTEGRATORS_CVODE_INTEGRATOR_H_

// Initial-value problems xdot = f(t, x) solved with CVODE (SUNDIALS 6.4):
// variable-order, variable-step BDF (orders 1-5) or Adams-Moulton (orders
// 1-12) in Nordsieck form, with a dense direct linear solver for the Newton
// iteration. Reference: Hindmarsh et al., "SUNDIALS: Suite of nonlinear and
// differential/algebraic equation solvers", ACM TOMS 31(3), 2005, and the
// CVODE User Guide v6.4, section 2 (the local error test is
// ||e_n||_WRMS <= 1 with weights w_i = 1 / (rtol |x_i| + atol)).
//
// Every call builds its own SUNContext and SUNDIALS objects and frees them
// before returning, so Integrate may run on several threads at once.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "workbench/common/name_table.h"

namespace workbench::integrators {

// xdot = f(t, x), x of dimension `size`.
struct OdeSystem {
  int size = 0;
  // Writes f(t, x) into *xdot (already sized `size`). A non-finite entry or
  // a thrown exception stops the integration with kRhsFailure.
  std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot)>
      rhs;
  // Optional dense Jacobian df/dx (size x size) written into *jac (already
  // sized). Without it CVODE uses difference quotients.
  std::function<void(double t, const Eigen::VectorXd& x, Eigen::MatrixXd* jac)>
      jacobian;
};

struct CvodeOptions {
  enum Method : int {
    kBdf,    // backward differentiation formulas, for stiff problems
    kAdams,  // Adams-Moulton, for non-stiff problems
  };
  enum Iteration : int {
    kNewton,      // Newton with a dense direct linear solver
    kFixedPoint,  // functional iteration (no Jacobian; non-stiff only)
  };
  Method method = kBdf;
  Iteration iteration = kNewton;
  double rtol = 1e-8;         // relative tolerance (-)
  double atol = 1e-10;        // absolute tolerance, in the units of each x_i
  double max_step = 0.0;      // s; 0 = no bound
  double initial_step = 0.0;  // s; 0 = CVODE's estimate
  long max_steps = 100000;    // over the whole integration

  // True when the options are usable; otherwise says why in *why (which
  // may be null): the option name and what was expected.
  bool IsValid(std::string* why) const;
};

struct IntegrationResult {
  enum Status {
    kSuccess,
    kInvalidInput,         // bad options, sizes or output times
    kTooMuchWork,          // CV_TOO_MUCH_WORK: max_steps reached
    kTooMuchAccuracy,      // CV_TOO_MUCH_ACC: tolerances below round-off
    kConvergenceFailure,   // CV_CONV_FAILURE: Newton/fixed point failed
    kErrorTestFailure,     // CV_ERR_FAILURE: local error test failed
    kLinearSolverFailure,  // CV_LSETUP_FAIL / CV_LSOLVE_FAIL
    kRhsFailure,           // f or its Jacobian threw or was not finite
    kOther,
  };
  Status status = kOther;
  // Empty on success; otherwise CVODE's flag name (e.g. "CV_TOO_MUCH_WORK"),
  // the time reached and CVODE's own explanation, on one line.
  std::string message;
  // Output times reached and the states there: times[k] is the k-th output
  // time and states[k] = x(times[k]). On failure, the outputs before it.
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
  double reached_time = 0.0;  // s, the last time CVODE reached
  long steps = 0;
  long rhs_evaluations = 0;  // all calls of f, difference quotients included
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;

  bool ok() const { return status == kSuccess; }
};

// Name of a status, e.g. "success", "too much work".
const char* StatusName(IntegrationResult::Status status);

// The integration methods by their command-line names (bdf, adams).
const NameTable<CvodeOptions::Method>& MethodNames();

// Integrates from x(output_times[0]) = x0 and returns the states at every
// output time (strictly increasing, finite; the first is t0). Failures are
// reported in the status, never thrown.
IntegrationResult Integrate(const OdeSystem& system, const Eigen::VectorXd& x0,
                            const std::vector<double>& output_times,
                            const CvodeOptions& options);

// Output times t0, t0 + 1/rate, ..., ending exactly at t0 + duration
// (s, Hz). The last interval is shorter when duration * rate is not an
// integer (to within 1e-9 of a sample).
std::vector<double> UniformOutputTimes(double t0, double duration, double rate);

}  // namespace workbench::integrators

#endif  // INTEGRATORS_CVODE_INTEGRATOR_H_
