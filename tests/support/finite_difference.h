#ifndef WORKBENCH_TESTS_SUPPORT_FINITE_DIFFERENCE_H_
#define WORKBENCH_TESTS_SUPPORT_FINITE_DIFFERENCE_H_

#include <Eigen/Core>
#include <functional>

#include "workbench/autodiff/scalar_types.h"

namespace workbench::testing {

// Central finite-difference Jacobian of f at x with step h per entry
// (truncation error O(h^2), round-off O(eps / h)).
inline Eigen::MatrixXd CentralDifferenceJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
    const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jac(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd plus = x, minus = x;
    plus[j] += h;
    minus[j] -= h;
    jac.col(j) = (f(plus) - f(minus)) / (2.0 * h);
  }
  return jac;
}

// Jacobian of f at x by forward-mode automatic differentiation with
// ceres::Jet<double, kJetChunk>, kJetChunk seeded columns per pass.
template <typename Function>
Eigen::MatrixXd JetJacobian(const Function& f, const Eigen::VectorXd& x) {
  Eigen::MatrixXd jac;
  for (int start = 0; start < x.size(); start += kJetChunk) {
    VectorX<Jet1> xj(x.size());
    for (int i = 0; i < x.size(); ++i) {
      xj[i] = Jet1(x[i]);
      if (i >= start && i < start + kJetChunk) xj[i].v[i - start] = 1.0;
    }
    const VectorX<Jet1> y = f(xj);
    if (jac.size() == 0) jac.resize(y.size(), x.size());
    for (int r = 0; r < y.size(); ++r) {
      for (int k = 0; k < kJetChunk && start + k < x.size(); ++k) {
        jac(r, start + k) = y[r].v[k];
      }
    }
  }
  return jac;
}

// Relative max-norm difference |a - b|_max / max(1, |b|_max).
inline double RelativeDifference(const Eigen::MatrixXd& a,
                                 const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_FINITE_DIFFERENCE_H_
