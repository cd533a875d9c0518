#ifndef WORKBENCH_NLP_IPOPT_SOLVER_H_
#define WORKBENCH_NLP_IPOPT_SOLVER_H_

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "workbench/nlp/sparse_nlp.h"

namespace workbench {

// The names IpoptSettings::linear_solver takes, for messages.
inline constexpr const char* kLinearSolverNames =
    "ldl, ldl_mumps, pivoting_ldl or mumps";
bool IsLinearSolverName(const std::string& name);

struct IpoptSettings {
  // Exact Hessian of the Lagrangian; false selects Ipopt's limited-memory
  // quasi-Newton approximation (the thesis's setting).
  bool exact_hessian = true;
  int max_iterations = 3000;
  double tolerance = 1e-8;             // Ipopt "tol"
  double acceptable_tolerance = 1e-6;  // Ipopt "acceptable_tol"
  double max_wall_time = 0.0;          // s; 0 = no limit
  int print_level = 0;                 // Ipopt's 0..12
  // Carries the Hessian regularization Ipopt's inertia correction needed
  // at one iteration into the Hessian of the next (ipopt_solver.cc): about
  // 1.4 factorizations per iteration instead of 2 on the walker, but more
  // iterations (docs/results.md), so off by default. Exact Hessians only.
  bool carry_hessian_shift = false;
  // The augmented-system solver (docs/results.md): "ldl" (SparseLdl,
  // sparse_ldl.h, through Ipopt's MA27 interface, handing a system to
  // PivotingLdl, pivoting_ldl.h, when Ipopt asks for better solutions;
  // ipopt_ldl_bridge.h), "ldl_mumps" (the same, handing it to MUMPS),
  // "pivoting_ldl" (PivotingLdl throughout) or "mumps" (Debian's
  // sequential MUMPS, threshold pivoting).
  std::string linear_solver = "ldl";
  // The inertia forecast of "ldl", "ldl_mumps" and "pivoting_ldl"
  // (ipopt_ldl_bridge.h): Ipopt's unshifted attempt is answered "wrong
  // inertia" without a factorization after an iteration whose unshifted
  // system is known to have had it. Fewer factorizations per iteration,
  // but a wrong forecast shifts a step that needed no shift, and the
  // walker's homotopies then take other paths (docs/results.md), so off
  // by default.
  bool inertia_forecast = false;
  // Any other Ipopt option by name; the value is tried as an integer, a
  // number, then a string, as Ipopt's option type requires.
  std::vector<std::pair<std::string, std::string>> options;
  // Warm start: primal point and, when given, bound and constraint
  // multipliers (sizes n, n, n, m).
  Eigen::VectorXd x0;
  Eigen::VectorXd z_lower0, z_upper0, multipliers0;

  bool IsValid(std::string* why) const;
};

struct IpoptResult {
  std::string status;      // Ipopt's status name, e.g. "Solve_Succeeded"
  int status_code = 0;     // Ipopt's ApplicationReturnStatus value
  bool converged = false;  // optimal or solved to acceptable level
  int iterations = 0;
  double objective = 0.0;
  double constraint_violation = 0.0;  // max |violation| of c and bounds
  double dual_infeasibility = 0.0;
  Eigen::VectorXd x, z_lower, z_upper, multipliers;
  // Wall-clock seconds: whole solve, in our callbacks (value + derivative
  // evaluation), and in the linear solver (Ipopt's augmented-system
  // solves: analysis, factorizations and back-solves).
  double wall_time = 0.0;
  double function_time = 0.0;
  double linear_solver_time = 0.0;
  // Process CPU seconds of the solve (Ipopt's whole algorithm), of the
  // augmented-system solves, and of our Hessian and Jacobian callbacks:
  // the per-iteration split the benchmarks report.
  double cpu_time = 0.0;
  double linear_solver_cpu_time = 0.0;
  double hessian_cpu_time = 0.0;
  double jacobian_cpu_time = 0.0;
  int hessian_evaluations = 0;
  int jacobian_evaluations = 0;
  // Iterations whose step needed Ipopt's own Hessian regularization
  // (inertia correction; a number in the lg(rg) column of Ipopt's log):
  // each costs at least one extra factorization.
  int inertia_corrections = 0;
  // The MA27-interface counts (linear_solver "ldl", "ldl_mumps",
  // "pivoting_ldl"): factorizations, those that stopped at a wrong inertia,
  // unshifted attempts the inertia forecast answered without one, and
  // linear systems handed from SparseLdl to a factorization with
  // pivoting (ipopt_ldl_bridge.h).
  int ldl_factorizations = 0;
  int ldl_early_stops = 0;
  int ldl_forecasts = 0;  // unshifted attempts answered by the forecast
  int ldl_handovers = 0;
};

// Solves the NLP with Ipopt. Never throws for solver failures:
// they are reported in the status. Throws InputError for an option Ipopt
// rejects.
IpoptResult SolveWithIpopt(const SparseNlp& nlp, const IpoptSettings& settings);

}  // namespace workbench

#endif  // WORKBENCH_NLP_IPOPT_SOLVER_H_
