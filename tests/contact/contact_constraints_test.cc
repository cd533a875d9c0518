// The closed-form derivatives of the complementarity blocks (NormalPair,
// FrictionPairs: feature_chain_rule.h over chain_kinematics.h) against
// central finite differences of their AD-road evaluation, for every contact
// point of the walker, every output form, with and without slip.

#include "workbench/contact/contact_constraints.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/analytic_derivative_check.h"
#include "tests/support/random_state.h"
#include "workbench/model/model_file.h"

namespace workbench {
namespace {

constexpr PairOutput kOutputs[] = {PairOutput::kFactors, PairOutput::kProducts,
                                   PairOutput::kProductSum,
                                   PairOutput::kFactorsAndProducts};

// A random block input: the chain configuration (and rates) of a random
// state, then positive multipliers and slacks.
template <typename Pair>
Eigen::VectorXd RandomInput(const MultibodyModel& model, const Pair& pair,
                            int rate_blocks, std::mt19937* rng) {
  const Eigen::VectorXd q = testing::RandomConfiguration(model, rng);
  const Eigen::VectorXd v = testing::RandomVector(model.dof(), 2.0, rng);
  const int m = static_cast<int>(pair.chain().size());
  Eigen::VectorXd z = testing::RandomVector(pair.input_size(), 1.0, rng);
  for (int k = 0; k < m; ++k) {
    z[k] = q[pair.chain()[k]];
    if (rate_blocks > 1) z[m + k] = v[pair.chain()[k]];
  }
  z.tail(pair.input_size() - rate_blocks * m) =
      z.tail(pair.input_size() - rate_blocks * m).cwiseAbs();
  return z;
}

TEST(ContactConstraintsTest, PairDerivativesMatchFiniteDifferences) {
  const auto model = LoadModel("walker");
  std::mt19937 rng(3);
  for (int c = 0; c < model->contact_count(); ++c) {
    for (PairOutput output : kOutputs) {
      const NormalPair normal(model.get(), c, output);
      ASSERT_TRUE(normal.HasAnalyticDerivatives());
      const Eigen::VectorXd zn = RandomInput(*model, normal, 1, &rng);
      const Eigen::VectorXd wn =
          testing::RandomVector(normal.output_size(), 1.0, &rng);
      const testing::AnalyticDerivativeErrors en =
          testing::CheckAnalyticDerivatives(normal, normal.input_size(),
                                            normal.output_size(), zn, wn);
      EXPECT_LE(en.value, 1e-12) << "normal " << c;
      EXPECT_LE(en.jacobian, 1e-7) << "normal " << c;
      EXPECT_LE(en.hessian, 1e-7) << "normal " << c;
      for (bool slip : {true, false}) {
        const FrictionPairs friction(model.get(), c, slip, output);
        if (friction.output_size() == 0) continue;
        const Eigen::VectorXd zf = RandomInput(*model, friction, 2, &rng);
        const Eigen::VectorXd wf =
            testing::RandomVector(friction.output_size(), 1.0, &rng);
        const testing::AnalyticDerivativeErrors ef =
            testing::CheckAnalyticDerivatives(friction, friction.input_size(),
                                              friction.output_size(), zf, wf);
        EXPECT_LE(ef.value, 1e-12) << "friction " << c << " slip " << slip;
        EXPECT_LE(ef.jacobian, 1e-7) << "friction " << c << " slip " << slip;
        EXPECT_LE(ef.hessian, 1e-7) << "friction " << c << " slip " << slip;
      }
    }
  }
}

}  // namespace
}  // namespace workbench
