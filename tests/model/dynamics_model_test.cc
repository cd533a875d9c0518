// The DynamicsModel interface: the multibody adapter and the functor model
// evaluate the same state equation with every scalar type.

#include "workbench/model/dynamics_model.h"

#include <gtest/gtest.h>

#include <random>
#include <type_traits>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "workbench/model/double_integrator.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/nlp/nlp_function.h"
#include "workbench/nlp/sparse_nlp.h"

namespace workbench {
namespace {

TEST(MultibodyDynamicsTest, StateDerivativeIsVelocityAndForwardDynamics) {
  const auto multibody = LoadModel("walker");
  const MultibodyDynamics dynamics(multibody);
  ASSERT_EQ(dynamics.state_size(), 18);
  ASSERT_EQ(dynamics.control_size(), 6);
  ASSERT_EQ(dynamics.position_size(), 9);
  ASSERT_EQ(dynamics.contact_count(), 11);
  EXPECT_EQ(dynamics.StateNames()[0], "q.x");
  EXPECT_EQ(dynamics.StateUnits()[2], "rad");
  EXPECT_EQ(dynamics.StateUnits()[9], "m/s");
  EXPECT_EQ(dynamics.ControlUnits()[0], "N m");
  std::mt19937 rng(7);
  const Eigen::VectorXd q = testing::RandomConfiguration(*multibody, &rng);
  const Eigen::VectorXd qd = testing::RandomVector(9, 1.0, &rng);
  const Eigen::VectorXd u = testing::RandomVector(6, 10.0, &rng);
  const Eigen::VectorXd lambda = testing::RandomVector(22, 100.0, &rng);
  Eigen::VectorXd x(18);
  x << q, qd;
  Eigen::VectorXd xdot;
  dynamics.StateDerivative(x, u, lambda, &xdot);
  EXPECT_EQ(xdot.head(9), qd);
  EXPECT_LE(
      (xdot.tail(9) - ForwardDynamics<double>(*multibody, q, qd, u, lambda))
          .cwiseAbs()
          .maxCoeff(),
      1e-12);
  // The Jet1 instantiation agrees in value with the double one.
  VectorX<Jet1> xj = x.cast<Jet1>(), uj = u.cast<Jet1>(),
                lj = lambda.cast<Jet1>();
  VectorX<Jet1> xdot_jet;
  dynamics.StateDerivative(xj, uj, lj, &xdot_jet);
  for (int i = 0; i < 18; ++i) EXPECT_NEAR(xdot_jet[i].a, xdot[i], 1e-12);
  // Bounds come from the model file: |u_knee| <= 50 N m (Table 4.1).
  EXPECT_DOUBLE_EQ(dynamics.ControlUpper()[1], 50.0);
  EXPECT_DOUBLE_EQ(dynamics.ControlLower()[1], -50.0);
}

// The double integrator written as a functor: pdot = v, vdot = u, exactly,
// and its derivatives through Jet1 and TapedJet2 are the constant
// Jacobian [[0 1 0], [0 0 1]] with zero second derivatives.
TEST(FunctorModelTest, DoubleIntegratorEvaluatesWithEveryScalar) {
  const auto model = MakeDoubleIntegrator();
  ASSERT_EQ(model->state_size(), 2);
  ASSERT_EQ(model->control_size(), 1);
  ASSERT_EQ(model->position_size(), 1);
  ASSERT_EQ(model->contact_count(), 0);
  EXPECT_EQ(model->StateUnits()[1], "m/s");
  EXPECT_TRUE(std::isinf(model->StateUpper()[0]));
  const Eigen::Vector2d x(0.3, -1.2);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 4.5);
  Eigen::VectorXd xdot;
  model->StateDerivative(x, u, Eigen::VectorXd(0), &xdot);
  EXPECT_DOUBLE_EQ(xdot[0], -1.2);
  EXPECT_DOUBLE_EQ(xdot[1], 4.5);

  Eigen::VectorXd z(3);
  z << x, u;
  const Eigen::MatrixXd jac = testing::JetJacobian(
      [&](const VectorX<Jet1>& zj) {
        VectorX<Jet1> out;
        model->StateDerivative(zj.head(2), zj.tail(1), VectorX<Jet1>(0), &out);
        return out;
      },
      z);
  Eigen::MatrixXd expected(2, 3);
  expected << 0, 1, 0, 0, 0, 1;
  EXPECT_EQ(jac, expected);

  // Forward over reverse (the library's BlockWeightedHessian): the
  // weighted rows' Hessian is zero.
  const auto block =
      MakeNlpFunction("double_integrator", 3, 2, [&](const auto* zp, auto* c) {
        using T = std::remove_const_t<std::remove_pointer_t<decltype(zp)>>;
        const Eigen::Map<const VectorX<T>> zt(zp, 3);
        VectorX<T> out;
        model->StateDerivative(zt.head(2), zt.tail(1), VectorX<T>(0), &out);
        for (int r = 0; r < 2; ++r) c[r] = out[r];
      });
  EXPECT_EQ(BlockWeightedHessian(*block, z, Eigen::Vector2d(1.0, -2.0)),
            Eigen::MatrixXd::Zero(3, 3));
}

}  // namespace
}  // namespace workbench
