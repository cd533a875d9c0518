#ifndef WORKBENCH_TESTS_SUPPORT_NLP_DERIVATIVE_CHECK_H_
#define WORKBENCH_TESTS_SUPPORT_NLP_DERIVATIVE_CHECK_H_

// The exact derivatives of an assembled SparseNlp against central finite
// differences at one point: the constraint Jacobian against differences of
// the constraints, the objective gradient against differences of the
// objective, and the Hessian of the Lagrangian sigma f + y^T c against
// differences of its exact gradient.

#include <Eigen/Core>
#include <vector>

#include "tests/support/finite_difference.h"
#include "workbench/nlp/sparse_nlp.h"

namespace workbench::testing {

// Dense matrix of (row, col, value) triplets; `symmetric` mirrors the
// off-diagonal entries of a lower triangle.
inline Eigen::MatrixXd DenseFromTriplets(const std::vector<int>& rows,
                                         const std::vector<int>& cols,
                                         const std::vector<double>& values,
                                         int m, int n, bool symmetric) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, n);
  for (size_t k = 0; k < values.size(); ++k) {
    d(rows[k], cols[k]) += values[k];
    if (symmetric && rows[k] != cols[k]) d(cols[k], rows[k]) += values[k];
  }
  return d;
}

// Relative max-norm errors (RelativeDifference) of the three derivatives.
struct NlpDerivativeErrors {
  double jacobian = 0.0;
  double gradient = 0.0;
  double hessian = 0.0;
};

inline NlpDerivativeErrors CheckNlpDerivatives(const SparseNlp& nlp,
                                               const Eigen::VectorXd& x,
                                               double sigma,
                                               const Eigen::VectorXd& y) {
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  auto jacobian = [&](const Eigen::VectorXd& v) {
    std::vector<double> values(nlp.jacobian_rows().size());
    nlp.JacobianValues(v.data(), values.data());
    return DenseFromTriplets(nlp.jacobian_rows(), nlp.jacobian_cols(), values,
                             m, n, false);
  };
  auto constraints = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(m);
    nlp.Constraints(v.data(), g.data());
    return g;
  };
  auto gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(n);
    nlp.ObjectiveGradient(v.data(), g.data());
    return g;
  };
  auto objective = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd::Constant(1, nlp.Objective(v.data()));
  };
  auto lagrangian_gradient = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(sigma * gradient(v) + jacobian(v).transpose() * y);
  };
  NlpDerivativeErrors errors;
  errors.jacobian = RelativeDifference(
      jacobian(x), CentralDifferenceJacobian(constraints, x));
  errors.gradient = RelativeDifference(gradient(x).transpose(),
                                       CentralDifferenceJacobian(objective, x));
  std::vector<double> hes(nlp.hessian_rows().size());
  nlp.HessianValues(x.data(), sigma, y.data(), hes.data());
  errors.hessian = RelativeDifference(
      DenseFromTriplets(nlp.hessian_rows(), nlp.hessian_cols(), hes, n, n,
                        true),
      CentralDifferenceJacobian(lagrangian_gradient, x, 1e-5));
  return errors;
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_NLP_DERIVATIVE_CHECK_H_
