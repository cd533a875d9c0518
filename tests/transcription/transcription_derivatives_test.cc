// The assembled NLP of real transcriptions (every block type: explicit and
// implicit dynamics with per-contact terms, scheme defects, normal and
// friction pairs, effort, control rate, free horizon) against central finite
// differences at random points: the constraint Jacobian, the objective
// gradient, and the Hessian of the Lagrangian.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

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
