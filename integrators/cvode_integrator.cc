#include "workbench/integrators/cvode_integrator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include "workbench/common/number_format.h"

namespace workbench::integrators {
namespace {

// RAII owners of the SUNDIALS objects. Integrate declares them so that they
// are destroyed in reverse order: the CVODE memory first, the context last.
struct ContextDeleter {
  void operator()(std::remove_pointer_t<SUNContext>* ctx) const {
    SUNContext c = ctx;
    SUNContext_Free(&c);
  }
};
struct VectorDeleter {
  void operator()(std::remove_pointer_t<N_Vector>* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(std::remove_pointer_t<SUNMatrix>* m) const {
    SUNMatDestroy(m);
  }
};
struct LinearSolverDeleter {
  void operator()(std::remove_pointer_t<SUNLinearSolver>* s) const {
    SUNLinSolFree(s);
  }
};
struct NonlinearSolverDeleter {
  void operator()(std::remove_pointer_t<SUNNonlinearSolver>* s) const {
    SUNNonlinSolFree(s);
  }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using ContextPtr =
    std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr =
    std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr =
    std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>,
                                        LinearSolverDeleter>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>,
                    NonlinearSolverDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

std::string FormatNumber(double value) { return FormatSignificant(value, 9); }

// CVODE's name of a return flag, e.g. "CV_TOO_MUCH_WORK" (CVODE allocates
// the string with malloc).
std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  if (name == nullptr) return "CV flag " + std::to_string(flag);
  std::string result(name);
  std::free(name);
  return result;
}

// State shared with the C callbacks through CVODE's user-data pointer.
struct CallbackData {
  const OdeSystem* system = nullptr;
  Eigen::VectorXd x;
  Eigen::VectorXd xdot;
  Eigen::MatrixXd jac;
  long rhs_calls = 0;
  bool rhs_failed = false;  // f threw or returned a non-finite value
  std::string rhs_error;    // why
  std::string cvode_error;  // CVODE's last error message
};

int EvaluateRhs(sunrealtype t, N_Vector y, N_Vector ydot, CallbackData* data) {
  const Eigen::Index n = data->system->size;
  ++data->rhs_calls;
  data->x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), n);
  // Entries f leaves unwritten stay NaN and are caught below.
  data->xdot.setConstant(std::numeric_limits<double>::quiet_NaN());
  try {
    data->system->rhs(t, data->x, &data->xdot);
  } catch (const std::exception& e) {
    data->rhs_failed = true;
    data->rhs_error = "the right-hand side threw at t = " + FormatNumber(t) +
                      " s: " + e.what();
    return -1;
  } catch (...) {
    data->rhs_failed = true;
    data->rhs_error =
        "the right-hand side threw at t = " + FormatNumber(t) + " s";
    return -1;
  }
  if (data->xdot.size() != n) {
    data->rhs_failed = true;
    data->rhs_error = "the right-hand side resized xdot to " +
                      std::to_string(data->xdot.size()) + ", expected " +
                      std::to_string(n);
    data->xdot.resize(n);
    return -1;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(data->xdot[i])) {
      data->rhs_failed = true;
      data->rhs_error = "the right-hand side returned " +
                        FormatNumber(data->xdot[i]) + " in component " +
                        std::to_string(i) + " at t = " + FormatNumber(t) + " s";
      // Unrecoverable: CVODE stops with CV_RHSFUNC_FAIL.
      return -1;
    }
  }
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), n) = data->xdot;
  return 0;
}

int EvaluateJacobian(sunrealtype t, N_Vector y, SUNMatrix jac,
                     CallbackData* data) {
  const Eigen::Index n = data->system->size;
  data->x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), n);
  data->jac.setConstant(std::numeric_limits<double>::quiet_NaN());
  try {
    data->system->jacobian(t, data->x, &data->jac);
  } catch (const std::exception& e) {
    data->rhs_failed = true;
    data->rhs_error =
        "the Jacobian threw at t = " + FormatNumber(t) + " s: " + e.what();
    return -1;
  } catch (...) {
    data->rhs_failed = true;
    data->rhs_error = "the Jacobian threw at t = " + FormatNumber(t) + " s";
    return -1;
  }
  if (data->jac.rows() != n || data->jac.cols() != n ||
      !data->jac.allFinite()) {
    data->rhs_failed = true;
    data->rhs_error = "the Jacobian returned a non-finite or mis-sized " +
                      std::string("matrix at t = ") + FormatNumber(t) + " s";
    data->jac.resize(n, n);
    return -1;
  }
  // SUNDIALS dense matrices are column-major with leading dimension n.
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(jac), n, n) = data->jac;
  return 0;
}

// The C callbacks: nothing may propagate out of them, not even an exception
// thrown while reporting another failure (bad_alloc).
int RhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    return EvaluateRhs(t, y, ydot, data);
  } catch (...) {
    data->rhs_failed = true;
    return -1;
  }
}

int JacobianCallback(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac,
                     void* user_data, N_Vector /*tmp1*/, N_Vector /*tmp2*/,
                     N_Vector /*tmp3*/) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    return EvaluateJacobian(t, y, jac, data);
  } catch (...) {
    data->rhs_failed = true;
    return -1;
  }
}

void ErrorHandler(int error_code, const char* module, const char* function,
                  char* message, void* user_data) {
  if (error_code >= 0) return;  // warnings (CV_WARNING) are not kept
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    data->cvode_error = std::string(module) + "::" + function + ": " + message;
  } catch (...) {
    data->cvode_error.clear();
  }
}

IntegrationResult::Status StatusFromFlag(int flag) {
  switch (flag) {
    case CV_SUCCESS:
    case CV_TSTOP_RETURN:
      return IntegrationResult::kSuccess;
    case CV_TOO_MUCH_WORK:
      return IntegrationResult::kTooMuchWork;
    case CV_TOO_MUCH_ACC:
      return IntegrationResult::kTooMuchAccuracy;
    case CV_ERR_FAILURE:
      return IntegrationResult::kErrorTestFailure;
    case CV_CONV_FAILURE:
    case CV_NLS_FAIL:
    case CV_NLS_SETUP_FAIL:
      return IntegrationResult::kConvergenceFailure;
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL:
      return IntegrationResult::kLinearSolverFailure;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return IntegrationResult::kRhsFailure;
    case CV_ILL_INPUT:
    case CV_TOO_CLOSE:
      return IntegrationResult::kInvalidInput;
    default:
      return IntegrationResult::kOther;
  }
}

// Checks the system, the initial state and the output times.
bool CheckProblem(const OdeSystem& system, const Eigen::VectorXd& x0,
                  const std::vector<double>& output_times, std::string* why) {
  if (system.size <= 0) {
    *why = "system.size: expected a positive state dimension, got " +
           std::to_string(system.size);
    return false;
  }
  if (!system.rhs) {
    *why = "system.rhs: expected a right-hand side function";
    return false;
  }
  if (x0.size() != system.size) {
    *why = "x0: expected " + std::to_string(system.size) + " entries, got " +
           std::to_string(x0.size());
    return false;
  }
  if (!x0.allFinite()) {
    *why = "x0: expected finite entries";
    return false;
  }
  if (output_times.empty()) {
    *why = "output_times: expected at least the initial time";
    return false;
  }
  for (size_t k = 0; k < output_times.size(); ++k) {
    if (!std::isfinite(output_times[k])) {
      *why = "output_times[" + std::to_string(k) + "]: expected a finite time";
      return false;
    }
    if (k > 0 && !(output_times[k] > output_times[k - 1])) {
      *why = "output_times[" + std::to_string(k) +
             "]: expected strictly increasing times, got " +
             FormatNumber(output_times[k]) + " after " +
             FormatNumber(output_times[k - 1]);
      return false;
    }
  }
  return true;
}

// Turns the failure flag of a CVODE set-up call into a result.
bool SetupOk(int flag, const char* what, const CallbackData& data,
             IntegrationResult* result) {
  if (flag >= 0) return true;
  result->status = StatusFromFlag(flag) == IntegrationResult::kInvalidInput
                       ? IntegrationResult::kInvalidInput
                       : IntegrationResult::kOther;
  result->message = FlagName(flag) + " in " + what;
  if (!data.cvode_error.empty()) result->message += ": " + data.cvode_error;
  return false;
}

}  // namespace

bool CvodeOptions::IsValid(std::string* why) const {
  std::string reason;
  if (method != kBdf && method != kAdams) {
    reason = "method: expected bdf or adams";
  } else if (iteration != kNewton && iteration != kFixedPoint) {
    reason = "iteration: expected newton or fixed point";
  } else if (!(std::isfinite(rtol) && rtol > 0.0 && rtol < 1.0)) {
    reason = "rtol: expected a relative tolerance in (0, 1), got " +
             FormatNumber(rtol);
  } else if (!(std::isfinite(atol) && atol > 0.0)) {
    reason = "atol: expected a positive finite absolute tolerance, got " +
             FormatNumber(atol);
  } else if (!(std::isfinite(max_step) && max_step >= 0.0)) {
    reason = "max_step: expected a step bound >= 0 s (0 = none), got " +
             FormatNumber(max_step);
  } else if (!(std::isfinite(initial_step) && initial_step >= 0.0)) {
    reason = "initial_step: expected a step >= 0 s (0 = estimated), got " +
             FormatNumber(initial_step);
  } else if (max_steps <= 0) {
    reason = "max_steps: expected a positive step count, got " +
             std::to_string(max_steps);
  }
  if (why != nullptr) *why = reason;
  return reason.empty();
}

const char* StatusName(IntegrationResult::Status status) {
  using R = IntegrationResult;
  static const NameTable<R::Status> names(
      {{R::kSuccess, "success"},
       {R::kInvalidInput, "invalid input"},
       {R::kTooMuchWork, "too much work"},
       {R::kTooMuchAccuracy, "too much accuracy requested"},
       {R::kConvergenceFailure, "nonlinear convergence failure"},
       {R::kErrorTestFailure, "error test failure"},
       {R::kLinearSolverFailure, "linear solver failure"},
       {R::kRhsFailure, "right-hand side failure"},
       {R::kOther, "other failure"}});
  return names.Name(status);
}

const NameTable<CvodeOptions::Method>& MethodNames() {
  static const NameTable<CvodeOptions::Method> names(
      {{CvodeOptions::kBdf, "bdf"}, {CvodeOptions::kAdams, "adams"}});
  return names;
}

namespace {

// The CVODE settings of `options`, the right-hand side and the error
// handler on `mem`; false (with `result` saying why) when one is refused.
bool ConfigureCvode(void* mem, double t0, N_Vector y, double stop_time,
                    const CvodeOptions& options, CallbackData* data,
                    IntegrationResult* result) {
  return SetupOk(CVodeSetErrHandlerFn(mem, ErrorHandler, data),
                 "CVodeSetErrHandlerFn", *data, result) &&
         SetupOk(CVodeInit(mem, RhsCallback, t0, y), "CVodeInit", *data,
                 result) &&
         SetupOk(CVodeSetUserData(mem, data), "CVodeSetUserData", *data,
                 result) &&
         SetupOk(CVodeSStolerances(mem, options.rtol, options.atol),
                 "CVodeSStolerances", *data, result) &&
         SetupOk(CVodeSetMaxNumSteps(mem, options.max_steps),
                 "CVodeSetMaxNumSteps", *data, result) &&
         SetupOk(CVodeSetMaxStep(mem, options.max_step), "CVodeSetMaxStep",
                 *data, result) &&
         SetupOk(CVodeSetInitStep(mem, options.initial_step),
                 "CVodeSetInitStep", *data, result) &&
         // Never step past the last output time, where f may be undefined.
         SetupOk(CVodeSetStopTime(mem, stop_time), "CVodeSetStopTime", *data,
                 result);
}

// The Newton iteration's dense linear solver (with the system's Jacobian
// when it has one) or the fixed-point iteration, owned by the pointers.
bool AttachSolver(void* mem, const OdeSystem& system, N_Vector y,
                  SUNContext context, const CvodeOptions& options,
                  CallbackData* data, MatrixPtr* matrix,
                  LinearSolverPtr* linear_solver,
                  NonlinearSolverPtr* nonlinear_solver,
                  IntegrationResult* result) {
  const int n = system.size;
  if (options.iteration == CvodeOptions::kNewton) {
    matrix->reset(SUNDenseMatrix(n, n, context));
    if (*matrix != nullptr) {
      linear_solver->reset(SUNLinSol_Dense(y, matrix->get(), context));
    }
    if (*linear_solver == nullptr) {
      result->status = IntegrationResult::kOther;
      result->message = "SUNDenseMatrix or SUNLinSol_Dense failed";
      return false;
    }
    if (!SetupOk(CVodeSetLinearSolver(mem, linear_solver->get(), matrix->get()),
                 "CVodeSetLinearSolver", *data, result) ||
        (system.jacobian && !SetupOk(CVodeSetJacFn(mem, JacobianCallback),
                                     "CVodeSetJacFn", *data, result))) {
      return false;
    }
  } else {
    nonlinear_solver->reset(SUNNonlinSol_FixedPoint(y, 0, context));
    if (*nonlinear_solver == nullptr) {
      result->status = IntegrationResult::kOther;
      result->message = "SUNNonlinSol_FixedPoint failed";
      return false;
    }
    if (!SetupOk(CVodeSetNonlinearSolver(mem, nonlinear_solver->get()),
                 "CVodeSetNonlinearSolver", *data, result)) {
      return false;
    }
  }
  return true;
}

// Steps, error-test and convergence failures, Jacobian and f evaluations.
void RecordStatistics(void* mem, const CvodeOptions& options,
                      const CallbackData& data, IntegrationResult* result) {
  long value = 0;
  if (CVodeGetNumSteps(mem, &value) == CV_SUCCESS) result->steps = value;
  if (CVodeGetNumErrTestFails(mem, &value) == CV_SUCCESS) {
    result->error_test_failures = value;
  }
  if (CVodeGetNumNonlinSolvConvFails(mem, &value) == CV_SUCCESS) {
    result->convergence_failures = value;
  }
  if (options.iteration == CvodeOptions::kNewton &&
      CVodeGetNumJacEvals(mem, &value) == CV_SUCCESS) {
    result->jacobian_evaluations = value;
  }
  result->rhs_evaluations = data.rhs_calls;
}

// The status and a one-line message of a failed CVode call.
void RecordFailure(int flag, const CallbackData& data,
                   IntegrationResult* result) {
  // A failing f or Jacobian may surface as another flag (a difference-
  // quotient Jacobian failing reports CV_LSETUP_FAIL); report the cause.
  result->status =
      data.rhs_failed ? IntegrationResult::kRhsFailure : StatusFromFlag(flag);
  result->message =
      FlagName(flag) + " at t = " + FormatNumber(result->reached_time) + " s";
  if (data.rhs_failed) result->message += ": " + data.rhs_error;
  if (!data.cvode_error.empty()) result->message += "; " + data.cvode_error;
  for (char& c : result->message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
}

}  // namespace

IntegrationResult Integrate(const OdeSystem& system, const Eigen::VectorXd& x0,
                            const std::vector<double>& output_times,
                            const CvodeOptions& options) {
  IntegrationResult result;
  std::string why;
  if (!options.IsValid(&why) || !CheckProblem(system, x0, output_times, &why)) {
    result.status = IntegrationResult::kInvalidInput;
    result.message = why;
    return result;
  }
  const int n = system.size;
  const double t0 = output_times.front();
  result.reached_time = t0;
  result.times.push_back(t0);
  result.states.push_back(x0);
  if (output_times.size() == 1) {
    result.status = IntegrationResult::kSuccess;
    return result;
  }

  CallbackData data;
  data.system = &system;
  data.x.resize(n);
  data.xdot.resize(n);
  data.jac.resize(n, n);

  SUNContext raw_context = nullptr;
  if (SUNContext_Create(nullptr, &raw_context) != 0 || raw_context == nullptr) {
    result.status = IntegrationResult::kOther;
    result.message = "SUNContext_Create failed";
    return result;
  }
  const ContextPtr context(raw_context);
  const VectorPtr y(N_VNew_Serial(n, context.get()));
  if (y == nullptr) {
    result.status = IntegrationResult::kOther;
    result.message = "N_VNew_Serial failed";
    return result;
  }
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y.get()), n) = x0;

  // Declared before the CVODE memory, so freed after it (the order of the
  // CVODE User Guide: CVodeFree, then solvers, matrix, vectors, context).
  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  NonlinearSolverPtr nonlinear_solver;
  const int lmm = options.method == CvodeOptions::kBdf ? CV_BDF : CV_ADAMS;
  const CvodePtr cvode(CVodeCreate(lmm, context.get()));
  if (cvode == nullptr) {
    result.status = IntegrationResult::kOther;
    result.message = "CVodeCreate failed";
    return result;
  }
  void* mem = cvode.get();
  if (!ConfigureCvode(mem, t0, y.get(), output_times.back(), options, &data,
                      &result)) {
    result.rhs_evaluations = data.rhs_calls;
    return result;
  }
  if (!AttachSolver(mem, system, y.get(), context.get(), options, &data,
                    &matrix, &linear_solver, &nonlinear_solver, &result)) {
    return result;
  }

  result.times.reserve(output_times.size());
  result.states.reserve(output_times.size());
  int flag = CV_SUCCESS;
  for (size_t k = 1; k < output_times.size(); ++k) {
    sunrealtype t_reached = result.reached_time;
    flag = CVode(mem, output_times[k], y.get(), &t_reached, CV_NORMAL);
    result.reached_time = t_reached;
    if (flag < 0) break;
    result.times.push_back(output_times[k]);
    result.states.push_back(Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y.get()), n)));
  }

  RecordStatistics(mem, options, data, &result);

  if (flag >= 0) {
    result.status = IntegrationResult::kSuccess;
    return result;
  }
  RecordFailure(flag, data, &result);
  return result;
}

std::vector<double> UniformOutputTimes(double t0, double duration,
                                       double rate) {
  if (!(std::isfinite(t0) && std::isfinite(duration) && duration > 0.0 &&
        std::isfinite(rate) && rate > 0.0)) {
    throw std::invalid_argument(
        "UniformOutputTimes: expected a finite t0, duration > 0 s and "
        "rate > 0 Hz");
  }
  const double intervals = duration * rate;
  const long full = static_cast<long>(std::ceil(intervals - 1e-9));
  std::vector<double> times;
  times.reserve(full + 1);
  for (long k = 0; k < full; ++k) {
    times.push_back(t0 + static_cast<double>(k) / rate);
  }
  times.push_back(t0 + duration);
  return times;
}

}  // namespace workbench::integrators
