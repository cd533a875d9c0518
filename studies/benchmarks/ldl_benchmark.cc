// Cost of the sparse LDLᵀs on a task's KKT matrix: median process CPU time
// (ms) over REPETITIONS of SparseLdl's (workbench/nlp/sparse_ldl.h)
// Analyze, Scale + Factorize and one Solve with its iterative refinement,
// and of PivotingLdl's (workbench/nlp/pivoting_ldl.h) Scale + Factorize and
// Solve at the pivot thresholds Ipopt's MA27 interface sets once it asks
// for better solutions (1e-6, then 3.2e-5 and 1e-4).
//
//   ldl_benchmark [TASK] [KNOTS] [REPETITIONS]
//
// The matrix is an interior-point augmented system of the transcription on
// the task's first guess, in Ipopt's layout (primal rows, then one dual row
// per constraint):
//
//   K = [ W + D   Jᵀ ]   W: Hessian of the Lagrangian at multipliers 1,
//       [ J      −δI ]   J: constraint Jacobian,
//
// with D = diag(|W_ii| + 1) (a stand-in for Ipopt's Σ + δ_w I, which
// makes the primal pivots positive in the first order) and δ = 1e-8. The
// right-hand side is K·1, so the solve's error against 1 is printed too.
// Timings depend on the pattern and the refinement steps, not on Ipopt's
// path, so two builds compare on one matrix.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "studies/benchmarks/benchmark_common.h"
#include "workbench/nlp/pivoting_ldl.h"
#include "workbench/nlp/sparse_ldl.h"
#include "workbench/nlp/sparse_nlp.h"

using workbench::benchmarks::MedianMilliseconds;

int main(int argc, char** argv) {
  const workbench::benchmarks::BenchmarkArguments arguments =
      workbench::benchmarks::ParseBenchmarkArguments(argc, argv, 21);
  const std::string& task_name = arguments.task_name;
  const workbench::TranscriptionOptions& options = arguments.options;
  const int repetitions = arguments.repetitions;
  const workbench::SparseNlp& nlp = arguments.transcription->nlp();
  const Eigen::VectorXd& x = arguments.guess;
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(m);
  std::vector<double> jacobian(nlp.jacobian_rows().size());
  std::vector<double> hessian(nlp.hessian_rows().size());
  nlp.JacobianValues(x.data(), jacobian.data());
  nlp.HessianValues(x.data(), 1.0, y.data(), hessian.data());

  // The triplets of K (either triangle; duplicates add up).
  std::vector<int> rows, cols;
  std::vector<double> values;
  std::vector<double> diagonal(n, 0.0);
  for (size_t e = 0; e < hessian.size(); ++e) {
    rows.push_back(nlp.hessian_rows()[e]);
    cols.push_back(nlp.hessian_cols()[e]);
    values.push_back(hessian[e]);
    if (rows.back() == cols.back()) diagonal[rows.back()] += hessian[e];
  }
  for (int i = 0; i < n; ++i) {
    rows.push_back(i);
    cols.push_back(i);
    values.push_back(std::abs(diagonal[i]) + 1.0);
  }
  for (size_t e = 0; e < jacobian.size(); ++e) {
    rows.push_back(n + nlp.jacobian_rows()[e]);
    cols.push_back(nlp.jacobian_cols()[e]);
    values.push_back(jacobian[e]);
  }
  for (int c = 0; c < m; ++c) {
    rows.push_back(n + c);
    cols.push_back(n + c);
    values.push_back(-1e-8);
  }
  const int dimension = n + m, entries = static_cast<int>(values.size());
  std::vector<double> rhs(dimension, 0.0);  // K·1
  for (int e = 0; e < entries; ++e) {
    rhs[rows[e]] += values[e];
    if (rows[e] != cols[e]) rhs[cols[e]] += values[e];
  }

  workbench::SparseLdl ldl;
  const double analyze_ms = MedianMilliseconds(repetitions, [&] {
    ldl.Analyze(dimension, n, entries, rows.data(), cols.data());
  });
  workbench::SparseLdl::FactorInfo info;
  const double factorize_ms = MedianMilliseconds(
      repetitions, [&] { info = ldl.Factorize(values.data()); });
  std::vector<double> solution;
  double residual = 0.0;
  const double solve_ms = MedianMilliseconds(repetitions, [&] {
    solution = rhs;
    residual = ldl.Solve(solution.data());
  });
  auto max_error = [&] {
    double error = 0.0;
    for (double v : solution) error = std::max(error, std::abs(v - 1.0));
    return error;
  };
  const double error = max_error();
  std::printf(
      "task %s, %d knots: K %d x %d (%d primal), %d entries, L %ld "
      "entries, %d negative pivots, %d perturbed\n",
      task_name.c_str(), options.knots, dimension, dimension, n, entries,
      ldl.factor_entries(), info.negative_pivots, info.perturbed_pivots);
  std::printf(
      "analyze %.3f ms, factorize %.3f ms, solve %.3f ms (median CPU time "
      "over %d); solve: relative residual %.1e, max |x - 1| %.1e\n",
      analyze_ms, factorize_ms, solve_ms, repetitions, residual, error);

  workbench::PivotingLdl pivoting;
  pivoting.Analyze(dimension, entries, rows.data(), cols.data());
  for (double threshold : {1e-6, 3.1623e-5, 1e-4}) {
    pivoting.set_pivot_threshold(threshold);
    workbench::PivotingLdl::FactorInfo pivoting_info;
    const double pivoting_factorize_ms = MedianMilliseconds(repetitions, [&] {
      pivoting_info = pivoting.Factorize(values.data());
    });
    const double pivoting_solve_ms = MedianMilliseconds(repetitions, [&] {
      solution = rhs;
      pivoting.Solve(solution.data());
    });
    std::printf(
        "pivoting LDL, u = %g: factorize %.3f ms, solve %.3f ms (median CPU "
        "time over %d); %d negative pivots, %d delayed, %d 2x2; solve: max "
        "|x - 1| %.1e\n",
        threshold, pivoting_factorize_ms, pivoting_solve_ms, repetitions,
        pivoting_info.negative_pivots, pivoting_info.delayed_pivots,
        pivoting_info.two_by_two, max_error());
  }
  return 0;
}
