// The assembled NLP of real transcriptions (every block type: explicit and
// implicit dynamics with per-contact terms, scheme defects, normal and
// friction pairs, effort, control rate, free horizon) against central finite
// differences at random points: the constraint Jacobian, the objective
// gradient, and the Hessian of the Lagrangian; and the blocks with closed-form
// derivatives against their AD road at the same points.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tests/support/nlp_derivative_check.h"
#include "tests/support/random_state.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_file.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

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

class TranscriptionDerivativesTest : public ::testing::TestWithParam<Case> {};

// The transcription of a case and a random point near a plausible state:
// configurations inside the limits, moderate velocities, accelerations and
// forces.
struct CaseProblem {
  std::unique_ptr<const Transcription> transcription;
  Eigen::VectorXd x, y;
};

CaseProblem MakeProblem(const Case& c) {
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
  CaseProblem problem;
  problem.transcription = std::make_unique<const Transcription>(model, options);
  const Transcription& transcription = *problem.transcription;
  const SparseNlp& nlp = transcription.nlp();
  std::mt19937 rng(11);
  problem.x = testing::RandomVector(nlp.num_variables(), 0.5, &rng);
  for (const Transcription::PointLayout& p : transcription.points()) {
    if (p.x >= 0) {
      problem.x.segment(p.x, multibody->dof()) =
          testing::RandomConfiguration(*multibody, &rng);
    }
  }
  if (c.free_time) problem.x[transcription.duration_variable()] = 0.6;
  problem.y = testing::RandomVector(nlp.num_constraints(), 1.0, &rng);
  return problem;
}

TEST_P(TranscriptionDerivativesTest, MatchFiniteDifferences) {
  const CaseProblem problem = MakeProblem(GetParam());
  const SparseNlp& nlp = problem.transcription->nlp();
  const Eigen::VectorXd& x = problem.x;
  const Eigen::VectorXd& y = problem.y;
  const double sigma = 0.8;

  const testing::NlpDerivativeErrors errors =
      testing::CheckNlpDerivatives(nlp, x, sigma, y);
  EXPECT_LE(errors.jacobian, 1e-6);
  EXPECT_LE(errors.gradient, 1e-6);
  EXPECT_LE(errors.hessian, 1e-6);
  const double jac_error = errors.jacobian, hes_error = errors.hessian;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3e", jac_error);
  RecordProperty("jacobian_fd_rel", buffer);
  std::snprintf(buffer, sizeof(buffer), "%.3e", hes_error);
  RecordProperty("hessian_fd_rel", buffer);
}

// Blocks with closed-form derivatives against the AD road
// (BlockJacobian, BlockWeightedHessian) at the same point: the same values
// to rounding, on every pair with a declared nonlinear input.
TEST_P(TranscriptionDerivativesTest, ClosedFormsMatchAutomaticDerivatives) {
  const CaseProblem problem = MakeProblem(GetParam());
  const SparseNlp& nlp = problem.transcription->nlp();
  int checked = 0;
  for (const SparseNlp::Block& block : nlp.constraints()) {
    const NlpFunction& f = *block.function;
    if (!f.HasAnalyticDerivatives()) continue;
    ++checked;
    const int n = f.input_size(), m = f.output_size();
    Eigen::VectorXd z(n), w(m);
    for (int i = 0; i < n; ++i) z[i] = problem.x[block.variables[i]];
    for (int r = 0; r < m; ++r) {
      w[r] =
          problem.y[block.rows.empty() ? block.first_row + r : block.rows[r]];
    }
    Eigen::VectorXd c(m);
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(m, n);
    f.AnalyticJacobian(z.data(), c.data(), jacobian.data());
    Eigen::VectorXd value;
    const Eigen::MatrixXd ad_jacobian = BlockJacobian(f, z, &value);
    EXPECT_LE(testing::RelativeDifference(c, value), 1e-13) << f.name();
    EXPECT_LE(testing::RelativeDifference(jacobian, ad_jacobian), 1e-13)
        << f.name();
    Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(n, n);
    f.AnalyticHessian(z.data(), w.data(), hessian.data());
    const Eigen::MatrixXd ad_hessian = BlockWeightedHessian(f, z, w);
    // Pairs of two linear inputs are not computed by AD.
    std::vector<bool> nonlinear(n, f.NonlinearInputs().empty());
    for (int i : f.NonlinearInputs()) nonlinear[i] = true;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (!nonlinear[i] && !nonlinear[j]) hessian(i, j) = 0.0;
      }
    }
    EXPECT_LE(testing::RelativeDifference(hessian, ad_hessian), 1e-13)
        << f.name();
  }
  EXPECT_GT(checked, 0);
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
