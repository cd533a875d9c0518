// The assembled NLP of real transcriptions (every block type: explicit and
// implicit dynamics with per-contact terms, scheme defects, normal and
// friction pairs, effort, control rate, free horizon) against central finite
// differences at random points: the constraint Jacobian, the objective
// gradient, and the Hessian of the Lagrangian.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_file.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

using testing::CentralDifferenceJacobian;
using testing::RelativeDifference;

struct Case {
  std::string model;
  std::string scheme;
  DynamicsForm form;
  bool slip;
  bool free_time;
};

void PrintTo(const Case& c, std::ostream* out) {
  *out << c.model << " " << c.scheme
       << (c.form == DynamicsForm::kImplicit ? " implicit" : " explicit")
       << (c.slip ? " slip" : " stick") << (c.free_time ? " free-T" : "");
}

Eigen::MatrixXd Dense(const std::vector<int>& rows,
                      const std::vector<int>& cols,
                      const std::vector<double>& values, int m, int n,
                      bool symmetric) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, n);
  for (size_t k = 0; k < values.size(); ++k) {
    d(rows[k], cols[k]) += values[k];
    if (symmetric && rows[k] != cols[k]) d(cols[k], rows[k]) += values[k];
  }
  return d;
}

class TranscriptionDerivativesTest : public ::testing::TestWithParam<Case> {};

TEST_P(TranscriptionDerivativesTest, MatchFiniteDifferences) {
  const Case& c = GetParam();
  auto multibody = LoadModel(c.model);
  auto model = std::make_shared<const MultibodyDynamics>(multibody);
  TranscriptionOptions options;
  options.scheme = c.scheme;
  options.form = c.form;
  options.knots = 3;
  options.degree = 2;
  options.duration = 0.5;
  options.free_final_time = c.free_time;
  options.min_duration = 0.2;
  options.max_duration = 1.0;
  options.contact.slip = c.slip;
  options.objective.control_weight = 0.5;
  options.objective.force_weight = 0.25;
  options.objective.control_rate_weight = 0.1;
  options.perturbations = {Perturbation{
      multibody->bodies()[0].name, {0.01, 0.02}, {-30.0, 5.0}, 0.0, 0.3}};
  const Transcription transcription(model, options);
  const SparseNlp& nlp = transcription.nlp();
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  std::mt19937 rng(11);
  // A random point near a plausible state: configurations inside the
  // limits, moderate velocities, accelerations and forces.
  Eigen::VectorXd x = testing::RandomVector(n, 0.5, &rng);
  for (const Transcription::PointLayout& p : transcription.points()) {
    if (p.x >= 0) {
      x.segment(p.x, multibody->dof()) =
          testing::RandomConfiguration(*multibody, &rng);
    }
  }
  if (c.free_time) x[transcription.duration_variable()] = 0.6;
  const Eigen::VectorXd y = testing::RandomVector(m, 1.0, &rng);
  const double sigma = 0.8;

  auto constraints = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(m);
    nlp.Constraints(v.data(), g.data());
    return g;
  };
  std::vector<double> jac(nlp.jacobian_rows().size());
  nlp.JacobianValues(x.data(), jac.data());
  const Eigen::MatrixXd dense_jac =
      Dense(nlp.jacobian_rows(), nlp.jacobian_cols(), jac, m, n, false);
  const double jac_error =
      RelativeDifference(dense_jac, CentralDifferenceJacobian(constraints, x));
  EXPECT_LE(jac_error, 1e-6);

  auto gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(n);
    nlp.ObjectiveGradient(v.data(), g.data());
    return g;
  };
  auto objective = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd::Constant(1, nlp.Objective(v.data()));
  };
  EXPECT_LE(RelativeDifference(gradient(x).transpose(),
                               CentralDifferenceJacobian(objective, x)),
            1e-6);

  // Hessian of the Lagrangian against differences of its exact gradient.
  auto lagrangian_gradient = [&](const Eigen::VectorXd& v) {
    std::vector<double> values(nlp.jacobian_rows().size());
    nlp.JacobianValues(v.data(), values.data());
    const Eigen::MatrixXd j =
        Dense(nlp.jacobian_rows(), nlp.jacobian_cols(), values, m, n, false);
    return Eigen::VectorXd(sigma * gradient(v) + j.transpose() * y);
  };
  std::vector<double> hes(nlp.hessian_rows().size());
  nlp.HessianValues(x.data(), sigma, y.data(), hes.data());
  const Eigen::MatrixXd dense_hes =
      Dense(nlp.hessian_rows(), nlp.hessian_cols(), hes, n, n, true);
  const double hes_error = RelativeDifference(
      dense_hes, CentralDifferenceJacobian(lagrangian_gradient, x, 1e-5));
  EXPECT_LE(hes_error, 1e-6);
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3e", jac_error);
  RecordProperty("jacobian_fd_rel", buffer);
  std::snprintf(buffer, sizeof(buffer), "%.3e", hes_error);
  RecordProperty("hessian_fd_rel", buffer);
}

INSTANTIATE_TEST_SUITE_P(
    Blocks, TranscriptionDerivativesTest,
    ::testing::Values(
        Case{"walker", "trapezoidal", DynamicsForm::kExplicit, true, false},
        Case{"walker", "trapezoidal", DynamicsForm::kImplicit, true, true},
        Case{"walker_pin_feet", "hermite_simpson_compressed",
             DynamicsForm::kImplicit, false, false},
        Case{"monoped", "hermite_simpson_2nd", DynamicsForm::kExplicit, true,
             true},
        Case{"monoped", "radau", DynamicsForm::kImplicit, false, false}));

}  // namespace
}  // namespace workbench
