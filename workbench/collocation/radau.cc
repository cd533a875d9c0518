// Legendre-Gauss-Radau orthogonal collocation of degree d per segment
// (Radau IIA nodes; Patel, Shield, Kazi, Johnson, Biegler, "Contact-implicit
// trajectory optimization using orthogonal collocation", IEEE RA-L 2019;
// Garg et al., Automatica 2010). The state is the degree-d polynomial through
// tau_0 = 0 and the d Radau points 0 < c_1 < ... < c_d = 1, the roots of
// P_d(2 tau - 1) - P_{d-1}(2 tau - 1) (P_n Legendre). At each c_j:
//   sum_i l_i'(c_j) x_i - h f(x_j, u_j, lambda_j) = 0,
// l_i the Lagrange basis on {tau_0, c_1..c_d}. Degree 1 is backward Euler.
// State order at the knots: 2d - 1.

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "workbench/collocation/collocation_scheme.h"

namespace workbench {
namespace {

// P_n(x) and P_n'(x) by the three-term recurrence.
void Legendre(int n, double x, double* p, double* dp) {
  double p0 = 1.0, p1 = x, d0 = 0.0, d1 = 1.0;
  if (n == 0) {
    *p = 1.0;
    *dp = 0.0;
    return;
  }
  for (int k = 1; k < n; ++k) {
    const double p2 = ((2 * k + 1) * x * p1 - k * p0) / (k + 1);
    const double d2 =
        d0 + (2 * k + 1) * p1;  // P'_{k+1} = P'_{k-1} + (2k+1) P_k
    p0 = p1;
    p1 = p2;
    d0 = d1;
    d1 = d2;
  }
  *p = p1;
  *dp = d1;
}

// Radau IIA nodes on (0, 1], last node 1.
std::vector<double> RadauNodes(int d) {
  std::vector<double> nodes(d);
  for (int j = 0; j < d; ++j) {
    // Start from the Chebyshev-Gauss-Radau approximation and polish with
    // Newton on R(x) = P_d(x) - P_{d-1}(x), x in (-1, 1].
    double x = std::cos(2.0 * M_PI * (d - 1 - j) / (2.0 * d - 1.0));
    if (j == d - 1) x = 1.0;
    for (int it = 0; it < 100 && j != d - 1; ++it) {
      double pd, dpd, pm, dpm;
      Legendre(d, x, &pd, &dpd);
      Legendre(d - 1, x, &pm, &dpm);
      const double step = (pd - pm) / (dpd - dpm);
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    nodes[j] = 0.5 * (x + 1.0);
  }
  for (int j = 1; j < d; ++j) {
    if (!(nodes[j] > nodes[j - 1])) {
      throw std::logic_error("Radau nodes did not separate");
    }
  }
  return nodes;
}

class RadauScheme final : public CollocationScheme {
 public:
  std::string name() const override { return "radau"; }
  int order(int degree) const override { return 2 * degree - 1; }
  int min_degree() const override { return 1; }
  int max_degree() const override { return 9; }

  std::vector<CollocationPoint> Points(int degree) const override {
    std::vector<CollocationPoint> points = {{0.0, true, false}};
    for (double c : RadauNodes(degree)) points.push_back({c, true, true});
    return points;
  }

  std::vector<DefectEquation> Defects(int degree) const override {
    const std::vector<double> taus = Taus(degree);
    std::vector<DefectEquation> defects;
    for (int j = 1; j <= degree; ++j) {
      PointCombination c;
      c.value = LagrangeBasisDerivative(taus, taus[j]);
      c.derivative.assign(degree + 1, 0.0);
      c.derivative[j] = -1.0;
      defects.push_back(
          {DefectRows::kState, c, MultiplierScale::kPointWeight, j});
    }
    return defects;
  }

  StateInterpolation InterpolateState(double tau, int degree) const override {
    const std::vector<double> taus = Taus(degree);
    const PointCombination x{LagrangeBasis(taus, tau), {}, {}};
    const PointCombination rate{LagrangeBasisDerivative(taus, tau), {}, {}};
    return {x, x, rate, rate};
  }

  // u and lambda by the degree d - 1 Lagrange polynomial through the d
  // collocation points (Garg et al., "A unified framework for the numerical
  // solution of optimal control problems using pseudospectral methods",
  // Automatica 46, 2010: the controls live on the collocation points only);
  // tau_0, not collocated in this segment, carries no weight.
  std::vector<double> InterpolateControl(double tau,
                                         int degree) const override {
    const std::vector<double> basis = LagrangeBasis(RadauNodes(degree), tau);
    std::vector<double> weights = {0.0};
    weights.insert(weights.end(), basis.begin(), basis.end());
    return weights;
  }

  // Radau quadrature on the collocation points (exact for degree 2d - 2);
  // tau_0 carries no weight.
  std::vector<double> QuadratureWeights(int degree) const override {
    const std::vector<double> c = RadauNodes(degree);
    Eigen::MatrixXd vandermonde(degree, degree);
    Eigen::VectorXd moments(degree);
    for (int k = 0; k < degree; ++k) {
      for (int j = 0; j < degree; ++j) vandermonde(k, j) = std::pow(c[j], k);
      moments[k] = 1.0 / (k + 1);
    }
    const Eigen::VectorXd b = vandermonde.fullPivLu().solve(moments);
    std::vector<double> weights = {0.0};
    for (int j = 0; j < degree; ++j) weights.push_back(b[j]);
    return weights;
  }

 private:
  static std::vector<double> Taus(int degree) {
    std::vector<double> taus = {0.0};
    for (double c : RadauNodes(degree)) taus.push_back(c);
    return taus;
  }
};

}  // namespace

std::shared_ptr<const CollocationScheme> MakeRadauScheme() {
  return std::make_shared<const RadauScheme>();
}

}  // namespace workbench
