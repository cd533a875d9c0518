// The closed-form derivatives of the implicit dynamics terms
// (InverseDynamicsTerm with a push, ContactForceTerm with one and two force
// sources, with and without slip) against central finite differences of
// their AD-road evaluation, on the walker and the monoped.

#include "workbench/transcription/dynamics_terms.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "tests/support/analytic_derivative_check.h"
#include "tests/support/random_state.h"
#include "workbench/model/chain_dynamics.h"
#include "workbench/model/chain_kinematics.h"
#include "workbench/model/model_file.h"

namespace workbench {
namespace {

using transcription_internal::ContactForceTerm;
using transcription_internal::InverseDynamicsTerm;

class DynamicsTermsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DynamicsTermsTest, InverseDynamicsTermMatchesFiniteDifferences) {
  const auto model = LoadModel(GetParam());
  const int n = model->dof();
  InverseDynamicsTerm term{model.get(), {}, {}, ChainDynamicsSupported(*model)};
  ASSERT_TRUE(term.analytic);
  for (int k = 0; k < n; ++k) {
    if (!model->coordinate_translates_root(k)) term.coordinates.push_back(k);
  }
  const int last = static_cast<int>(model->bodies().size()) - 1;
  term.pushes.push_back(
      {last, Eigen::Vector2d(0.03, -0.1), Eigen::Vector2d(-30.0, 12.0)});
  const int r = static_cast<int>(term.coordinates.size());
  std::mt19937 rng(7);
  const Eigen::VectorXd q = testing::RandomConfiguration(*model, &rng);
  Eigen::VectorXd z = testing::RandomVector(2 * r + n, 2.0, &rng);
  for (int k = 0; k < r; ++k) z[k] = q[term.coordinates[k]];
  const Eigen::VectorXd w = testing::RandomVector(n, 1.0, &rng);
  const testing::AnalyticDerivativeErrors e =
      testing::CheckAnalyticDerivatives(term, 2 * r + n, n, z, w);
  EXPECT_LE(e.value, 1e-12);
  EXPECT_LE(e.jacobian, 1e-7);
  EXPECT_LE(e.hessian, 1e-6);
}

TEST_P(DynamicsTermsTest, ContactForceTermMatchesFiniteDifferences) {
  const auto model = LoadModel(GetParam());
  std::mt19937 rng(9);
  for (int c = 0; c < model->contact_count(); ++c) {
    const int body = model->contacts()[c].body;
    const std::vector<int>& chain = model->chain_coordinates(body);
    for (bool slip : {true, false}) {
      for (const std::vector<double>& weights :
           {std::vector<double>{1.0}, std::vector<double>{0.3, 0.7}}) {
        ContactForceTerm term{model.get(),
                              c,
                              slip,
                              50.0,
                              weights,
                              {},
                              ChainKinematicsSupported(*model, body)};
        ASSERT_TRUE(term.analytic);
        for (int k : chain) {
          if (!model->coordinate_translates_root(k)) {
            term.coordinates.push_back(k);
          }
        }
        const int r = static_cast<int>(term.coordinates.size());
        const int inputs =
            r + static_cast<int>(weights.size()) * (slip ? 3 : 2);
        const int m = static_cast<int>(chain.size());
        const Eigen::VectorXd q = testing::RandomConfiguration(*model, &rng);
        Eigen::VectorXd z = testing::RandomVector(inputs, 1.0, &rng);
        for (int k = 0; k < r; ++k) z[k] = q[term.coordinates[k]];
        const Eigen::VectorXd w = testing::RandomVector(m, 1.0, &rng);
        const testing::AnalyticDerivativeErrors e =
            testing::CheckAnalyticDerivatives(term, inputs, m, z, w);
        EXPECT_LE(e.value, 1e-12) << "contact " << c << " slip " << slip;
        EXPECT_LE(e.jacobian, 1e-7) << "contact " << c << " slip " << slip;
        EXPECT_LE(e.hessian, 1e-7) << "contact " << c << " slip " << slip;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, DynamicsTermsTest,
                         ::testing::Values("walker", "monoped"));

}  // namespace
}  // namespace workbench
