#ifndef INTEGRATORS_QUADRATURE_H_
#define INTEGRATORS_QUADRATURE_H_

// Quadrature for error integrals.
//
// GaussLegendreRule: the n-point Gauss-Legendre rule on [0, 1], exact for
// polynomials of degree 2n - 1. Nodes and weights by the Golub-Welsch
// algorithm (Golub and Welsch, "Calculation of Gauss quadrature rules",
// Math. Comp. 23, 1969): the nodes on [-1, 1] are the eigenvalues of the
// symmetric tridiagonal Jacobi matrix of the Legendre recurrence, with
// off-diagonal beta_k = k / sqrt(4 k^2 - 1), k = 1..n-1, and the weights are
// 2 v_0^2 with v the normalized eigenvectors.
//
// IntegrateAbsolute: integral_a^b |g_i(t)| dt for each component of a vector
// function g that is smooth on [a, b] (the collocation residual of
// collocation_error.h). |g_i| has a kink wherever g_i changes sign, which
// would cap a plain Gauss rule at second order, so the integral is split
// there:
//   1. g is sampled at `samples` midpoints of [a, b]; each sign change of a
//      component between neighbouring samples is located by the Illinois
//      variant of regula falsi (Dowell and Jarratt, BIT 11, 1971) and becomes
//      a breakpoint, shared by all components;
//   2. each piece between breakpoints is integrated with the n-point rule,
//      and again as two halves; |halves - whole| is the error estimate of the
//      whole, and the halves' value is kept (conservative: for a smooth
//      integrand the halves are far more accurate than the estimate says);
//   3. while some component's summed estimate exceeds max(rtol * integral_i,
//      atol_i), the piece with the largest estimate relative to that bound is
//      bisected (this also resolves sign changes the scan missed).
// A lobe of g_i narrower than (b - a) / samples that the scan misses is
// resolved by step 3 only when the step-doubling estimate sees it; the
// result says whether every component met its bound.

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace workbench::integrators {

// Nodes (ascending, in (0, 1)) and weights (summing to 1) of a rule on
// [0, 1]; the integral over [a, b] is (b - a) sum_j w_j g(a + (b - a) t_j).
struct QuadratureRule {
  std::vector<double> nodes;
  std::vector<double> weights;
};

// The n-point Gauss-Legendre rule, 1 <= n <= 64 (throws
// std::invalid_argument otherwise).
QuadratureRule GaussLegendreRule(int points);

struct AbsoluteIntegralOptions {
  int points = 8;      // Gauss-Legendre points per piece, 1..64
  int samples = 64;    // sign-change scan, >= 1
  double rtol = 1e-9;  // relative bound on each component's estimate (-)
  double atol = 0.0;   // absolute bound, in the units of the integral
  Eigen::VectorXd component_atol;  // per component; replaces atol if sized
  int max_pieces = 4096;           // bisections stop here (converged = false)
};

struct AbsoluteIntegralResult {
  Eigen::VectorXd integral;        // integral_a^b |g_i| dt
  Eigen::VectorXd error_estimate;  // summed |halves - whole| per component
  // Largest |g_i| over every point where g was evaluated, and where.
  Eigen::VectorXd max_abs;
  Eigen::VectorXd argmax;
  int evaluations = 0;
  int pieces = 0;
  bool converged = false;  // every estimate within its bound (and finite)
};

using VectorFunction = std::function<Eigen::VectorXd(double t)>;

// Integral of |g_i| over [a, b] (a < b, finite) for each component; `size`
// is the size of g(t). Non-finite values of g give non-finite integrals and
// converged = false.
AbsoluteIntegralResult IntegrateAbsolute(
    const VectorFunction& g, int size, double a, double b,
    const AbsoluteIntegralOptions& options = {});

}  // namespace workbench::integrators

#endif  // INTEGRATORS_QUADRATURE_H_
