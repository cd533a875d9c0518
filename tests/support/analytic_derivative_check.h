#ifndef WORKBENCH_TESTS_SUPPORT_ANALYTIC_DERIVATIVE_CHECK_H_
#define WORKBENCH_TESTS_SUPPORT_ANALYTIC_DERIVATIVE_CHECK_H_

// The closed-form derivatives of a block functor (NlpFunction's
// AnalyticJacobian / AnalyticHessian) against central finite differences:
// the value against the functor's own double evaluation, the Jacobian
// against differences of that evaluation, and the Hessian of w^T c against
// differences of the closed-form gradient J^T w.

#include <Eigen/Core>

#include "tests/support/finite_difference.h"

namespace workbench::testing {

struct AnalyticDerivativeErrors {
  double value = 0.0;
  double jacobian = 0.0;
  double hessian = 0.0;
};

template <typename Functor>
AnalyticDerivativeErrors CheckAnalyticDerivatives(const Functor& f, int n,
                                                  int m,
                                                  const Eigen::VectorXd& z,
                                                  const Eigen::VectorXd& w) {
  auto value = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd c(m);
    f(x.data(), c.data());
    return c;
  };
  auto jacobian = [&](const Eigen::VectorXd& x, Eigen::VectorXd* c) {
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(m, n);
    c->resize(m);
    f.AnalyticJacobian(x.data(), c->data(), jac.data());
    return jac;
  };
  auto gradient = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd c;
    return Eigen::VectorXd(jacobian(x, &c).transpose() * w);
  };
  AnalyticDerivativeErrors errors;
  Eigen::VectorXd c;
  const Eigen::MatrixXd jac = jacobian(z, &c);
  errors.value = RelativeDifference(c, value(z));
  errors.jacobian =
      RelativeDifference(jac, CentralDifferenceJacobian(value, z));
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(n, n);
  f.AnalyticHessian(z.data(), w.data(), hessian.data());
  errors.hessian =
      RelativeDifference(hessian, CentralDifferenceJacobian(gradient, z));
  return errors;
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_ANALYTIC_DERIVATIVE_CHECK_H_
