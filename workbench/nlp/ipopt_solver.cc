#include "workbench/nlp/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <memory>
#include <string>

#include "workbench/common/input_error.h"
#include "workbench/nlp/ipopt_ldl_bridge.h"

namespace workbench {
namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

// CPU time of the calling thread, s.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Adds the wall time (s) of its scope to `total`, and its CPU time (s) to
// `cpu_total` when given.
class Clock {
 public:
  explicit Clock(double* total, double* cpu_total = nullptr)
      : total_(total),
        cpu_total_(cpu_total),
        start_(std::chrono::steady_clock::now()),
        cpu_start_(cpu_total != nullptr ? ThreadCpuSeconds() : 0.0) {}
  ~Clock() {
    *total_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    if (cpu_total_ != nullptr) *cpu_total_ += ThreadCpuSeconds() - cpu_start_;
  }

 private:
  double* total_;
  double* cpu_total_;
  std::chrono::steady_clock::time_point start_;
  double cpu_start_;
};

class NlpAdapter : public Ipopt::TNLP {
 public:
  NlpAdapter(const SparseNlp& nlp, const IpoptSettings& settings,
             IpoptResult* result)
      : nlp_(nlp), settings_(settings), result_(result) {
    if (settings.exact_hessian && settings.carry_hessian_shift) {
      IndexDiagonal();
    }
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac_g = static_cast<Index>(nlp_.jacobian_rows().size());
    nnz_h_lag = static_cast<Index>(nlp_.hessian_rows().size() +
                                   appended_diagonal_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = ToIpopt(nlp_.variable_lower()[i]);
      x_u[i] = ToIpopt(nlp_.variable_upper()[i]);
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = ToIpopt(nlp_.constraint_lower()[j]);
      g_u[j] = ToIpopt(nlp_.constraint_upper()[j]);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z,
                          Number* z_L, Number* z_U, Index m, bool init_lambda,
                          Number* lambda) override {
    if (init_x) {
      const Eigen::VectorXd& x0 =
          settings_.x0.size() == n ? settings_.x0 : nlp_.initial();
      for (Index i = 0; i < n; ++i) x[i] = x0[i];
    }
    if (init_z) {
      if (settings_.z_lower0.size() != n || settings_.z_upper0.size() != n) {
        return false;
      }
      for (Index i = 0; i < n; ++i) {
        z_L[i] = settings_.z_lower0[i];
        z_U[i] = settings_.z_upper0[i];
      }
    }
    if (init_lambda) {
      if (settings_.multipliers0.size() != m) return false;
      for (Index j = 0; j < m; ++j) lambda[j] = settings_.multipliers0[j];
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    Clock clock(&result_->function_time);
    obj_value = nlp_.Objective(x);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad_f) override {
    Clock clock(&result_->function_time);
    nlp_.ObjectiveGradient(x, grad_f);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    Clock clock(&result_->function_time);
    nlp_.Constraints(x, g);
    for (Index j = 0; j < m; ++j) {
      if (!std::isfinite(g[j])) return false;
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele_jac,
                  Index* iRow, Index* jCol, Number* values) override {
    Clock clock(&result_->function_time, &result_->jacobian_cpu_time);
    if (values == nullptr) {
      for (Index k = 0; k < nele_jac; ++k) {
        iRow[k] = nlp_.jacobian_rows()[k];
        jCol[k] = nlp_.jacobian_cols()[k];
      }
      return true;
    }
    ++result_->jacobian_evaluations;
    nlp_.JacobianValues(x, values);
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index,
              const Number* lambda, bool, Index nele_hess, Index* iRow,
              Index* jCol, Number* values) override {
    Clock clock(&result_->function_time, &result_->hessian_cpu_time);
    const Index own = static_cast<Index>(nlp_.hessian_rows().size());
    if (values == nullptr) {
      for (Index k = 0; k < own; ++k) {
        iRow[k] = nlp_.hessian_rows()[k];
        jCol[k] = nlp_.hessian_cols()[k];
      }
      for (Index k = own; k < nele_hess; ++k) {
        iRow[k] = jCol[k] = appended_diagonal_[k - own];
      }
      return true;
    }
    ++result_->hessian_evaluations;
    nlp_.HessianValues(x, obj_factor, lambda, values);
    std::fill(values + own, values + nele_hess, 0.0);
    if (shift_ > 0.0) {
      for (Index k : diagonal_value_) values[k] += shift_;
    }
    return true;
  }

  // Ipopt reports, per iteration, the Hessian regularization delta_w its
  // inertia correction added to W + shift (Waechter & Biegler 2006,
  // Algorithm IC). Carrying it to the next iteration makes the first
  // factorization of that iteration the one with the correct inertia,
  // instead of Ipopt's first trial at delta_w = 0; each iteration that
  // needs nothing more decreases the shift as Ipopt's own kappa_w^-.
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number,
                             Number, Number, Number, Number regularization_size,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (regularization_size > 0.0) ++result_->inertia_corrections;
    if (diagonal_value_.empty()) return true;
    // The next iteration starts where Ipopt's second trial would:
    // kappa_w^- times the whole regularization of this one.
    shift_ = std::min((shift_ + regularization_size) * kShiftDecrease,
                      kShiftCeiling);
    if (shift_ < kShiftFloor) shift_ = 0.0;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x,
                         const Number* z_L, const Number* z_U, Index m,
                         const Number* /*g*/, const Number* lambda,
                         Number /*obj_value*/, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_->x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_->z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    result_->z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    result_->multipliers = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    if (ip_data != nullptr) {
      Ipopt::TimingStatistics& timing =
          const_cast<Ipopt::IpoptData*>(ip_data)->TimingStats();
      // The augmented-system solves as a whole: Ipopt 3.11's MUMPS
      // interface factorizes inside them, so its LinearSystemFactorization
      // timer stays at zero.
      result_->linear_solver_time =
          timing.StdAugSystemSolverMultiSolve().TotalWallclockTime();
      result_->linear_solver_cpu_time =
          timing.StdAugSystemSolverMultiSolve().TotalCpuTime();
      result_->cpu_time = timing.OverallAlgorithm().TotalCpuTime();
    }
  }

 private:
  // kappa_w^- of Ipopt's inertia correction (perturb_dec_fact's default).
  static constexpr double kShiftDecrease = 1.0 / 3.0;
  // Below this the shift is dropped: Ipopt's own minimum perturbation.
  static constexpr double kShiftFloor = 1e-20;
  // Ipopt's max_hessian_perturbation default.
  static constexpr double kShiftCeiling = 1e20;

  // Where each variable's diagonal Hessian entry is among the values Ipopt
  // receives: an entry of the NLP's own structure, or one appended.
  void IndexDiagonal() {
    const int n = nlp_.num_variables();
    std::vector<Index> position(n, -1);
    const std::vector<int>& rows = nlp_.hessian_rows();
    const std::vector<int>& cols = nlp_.hessian_cols();
    for (size_t k = 0; k < rows.size(); ++k) {
      if (rows[k] == cols[k]) position[rows[k]] = static_cast<Index>(k);
    }
    Index next = static_cast<Index>(rows.size());
    for (int i = 0; i < n; ++i) {
      if (position[i] < 0) {
        appended_diagonal_.push_back(i);
        position[i] = next++;
      }
    }
    diagonal_value_ = std::move(position);
  }

  static Number ToIpopt(double bound) {
    // Ipopt treats |bound| >= 1e19 as infinite (nlp_lower/upper_bound_inf).
    if (bound == kInfinityBound) return 2e19;
    if (bound == -kInfinityBound) return -2e19;
    return bound;
  }
  static constexpr double kInfinityBound =
      std::numeric_limits<double>::infinity();

  const SparseNlp& nlp_;
  const IpoptSettings& settings_;
  IpoptResult* result_;
  std::vector<Index> appended_diagonal_;  // variables without a diagonal
  std::vector<Index> diagonal_value_;     // value index of (i, i)
  double shift_ = 0.0;                    // added to every diagonal
};

void SetOption(Ipopt::IpoptApplication* app, const std::string& name,
               const std::string& value) {
  Ipopt::OptionsList& options = *app->Options();
  char* end = nullptr;
  const long as_int = std::strtol(value.c_str(), &end, 10);
  if (end != value.c_str() && *end == '\0' &&
      options.SetIntegerValue(name, static_cast<Ipopt::Index>(as_int))) {
    return;
  }
  const double as_double = std::strtod(value.c_str(), &end);
  if (end != value.c_str() && *end == '\0' &&
      options.SetNumericValue(name, as_double)) {
    return;
  }
  if (options.SetStringValue(name, value)) return;
  ThrowInputError(
      "", 0, "ipopt." + name,
      "expected an Ipopt option name and a valid value, got '" + value + "'");
}

}  // namespace

bool IsLinearSolverName(const std::string& name) {
  return name == "ldl" || name == "ldl_mumps" || name == "pivoting_ldl" ||
         name == "mumps";
}

bool IpoptSettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(tolerance > 0.0)) return fail("tolerance must be > 0");
  if (!(acceptable_tolerance > 0.0)) {
    return fail("acceptable_tolerance must be > 0");
  }
  if (!(max_wall_time >= 0.0)) return fail("max_wall_time must be >= 0 s");
  if (print_level < 0 || print_level > 12) {
    return fail("print_level must be in 0..12");
  }
  if (!IsLinearSolverName(linear_solver)) {
    return fail("linear_solver " + std::string(kLinearSolverNames) + ", got '" +
                linear_solver + "'");
  }
  return true;
}

IpoptResult SolveWithIpopt(const SparseNlp& nlp,
                           const IpoptSettings& settings) {
  std::string why;
  if (!settings.IsValid(&why)) ThrowInputError("", 0, "ipopt", why);
  IpoptResult result;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", settings.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetNumericValue("acceptable_tol",
                                  settings.acceptable_tolerance);
  if (settings.max_wall_time > 0.0) {
    // Ipopt 3.11 limits CPU time; single-threaded solves make it wall time.
    app->Options()->SetNumericValue("max_cpu_time", settings.max_wall_time);
  }
  app->Options()->SetStringValue(
      "hessian_approximation",
      settings.exact_hessian ? "exact" : "limited-memory");
  const bool warm = settings.z_lower0.size() == nlp.num_variables() &&
                    settings.multipliers0.size() == nlp.num_constraints();
  if (warm) app->Options()->SetStringValue("warm_start_init_point", "yes");
  std::unique_ptr<LdlSolveScope> ldl_scope;
  if (settings.linear_solver != "mumps") {
    // SparseLdl and PivotingLdl, through Ipopt's MA27 interface
    // (ipopt_ldl_bridge.h); they scale the matrix themselves.
    RegisterLdlWithIpopt();
    app->Options()->SetStringValue("linear_solver", "ma27");
    app->Options()->SetStringValue("linear_system_scaling", "none");
    const LdlHandover handover =
        settings.linear_solver == "ldl_mumps"      ? LdlHandover::kMumps
        : settings.linear_solver == "pivoting_ldl" ? LdlHandover::kPivotingOnly
                                                   : LdlHandover::kPivoting;
    ldl_scope = std::make_unique<LdlSolveScope>(nlp.num_constraints(), handover,
                                                settings.inertia_forecast);
  } else {
    // MUMPS with the approximate minimum degree ordering: on the walker's
    // collocation KKT systems it factorizes about three times faster than
    // the automatic choice (studies/benchmarks/README.md).
    app->Options()->SetStringValue("linear_solver", "mumps");
    app->Options()->SetIntegerValue("mumps_pivot_order", 0);
  }
  for (const auto& [name, value] : settings.options) {
    SetOption(app.operator->(), name, value);
  }
  const auto start = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status == Ipopt::Solve_Succeeded) {
    Ipopt::SmartPtr<Ipopt::TNLP> adapter =
        new NlpAdapter(nlp, settings, &result);
    status = app->OptimizeTNLP(adapter);
  }
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (ldl_scope != nullptr) {
    result.ldl_factorizations = ldl_scope->factorizations();
    result.ldl_early_stops = ldl_scope->early_stops();
    result.ldl_forecasts = ldl_scope->forecasts();
    result.ldl_handovers = ldl_scope->handovers();
  }
  result.status = StatusName(status);
  result.status_code = static_cast<int>(status);
  result.converged = status == Ipopt::Solve_Succeeded ||
                     status == Ipopt::Solved_To_Acceptable_Level;
  // Objective and violation of the returned point, recomputed here: Ipopt
  // does not report them for every failure status.
  if (result.x.size() == nlp.num_variables()) {
    result.objective = nlp.Objective(result.x.data());
    Eigen::VectorXd g(nlp.num_constraints());
    nlp.Constraints(result.x.data(), g.data());
    double violation = 0.0;
    for (int j = 0; j < g.size(); ++j) {
      violation = std::max({violation, nlp.constraint_lower()[j] - g[j],
                            g[j] - nlp.constraint_upper()[j]});
    }
    for (int i = 0; i < nlp.num_variables(); ++i) {
      violation = std::max({violation, nlp.variable_lower()[i] - result.x[i],
                            result.x[i] - nlp.variable_upper()[i]});
    }
    result.constraint_violation = violation;
  }
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  if (Ipopt::IsValid(stats)) {
    result.iterations = stats->IterationCount();
    Number dual_inf, constr_viol, complementarity, kkt_error;
    stats->Infeasibilities(dual_inf, constr_viol, complementarity, kkt_error);
    result.dual_infeasibility = dual_inf;
  }
  return result;
}

}  // namespace workbench
