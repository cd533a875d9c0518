// The passive multibody ODE and its automatic-differentiation Jacobian.
// Reference for every Jacobian: central finite differences of the double
// right-hand side (tests/support/finite_difference.h), which shares no code
// with the Jet evaluation; and, for a generic functor, the hand-derived
// Jacobian.

#include "workbench/integrators/multibody_ode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "tests/support/test_models.h"
#include "workbench/model/double_integrator.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {
namespace {

using workbench::testing::Body;
using workbench::testing::CentralDifferenceJacobian;
using workbench::testing::FloatingChainSpec;
using workbench::testing::FloatingPrismaticChainSpec;
using workbench::testing::RandomConfiguration;
using workbench::testing::RandomVector;
using workbench::testing::RelativeDifference;
using workbench::testing::RodPendulumSpec;

constexpr double kFdTolerance = 1e-6;  // relative, max norm
constexpr int kStatesPerModel = 10;

std::shared_ptr<const MultibodyModel> Build(ModelSpec spec) {
  spec.source = "<test:" + spec.name + ">";
  return std::make_shared<const MultibodyModel>(spec);
}

std::shared_ptr<const MultibodyModel> DoublePendulum() {
  ModelSpec spec;
  spec.name = "double_pendulum";
  spec.bodies.push_back(Body("upper", "world", JointType::kRevolute,
                             Eigen::Vector2d::Zero(), 1.0, 0.08,
                             Eigen::Vector2d(0.02, -0.5)));
  spec.bodies.push_back(Body("lower", "upper", JointType::kRevolute,
                             Eigen::Vector2d(0.0, -1.0), 0.7, 0.05,
                             Eigen::Vector2d(0.0, -0.4)));
  return Build(spec);
}

std::vector<std::shared_ptr<const MultibodyModel>> TestModels() {
  std::vector<std::shared_ptr<const MultibodyModel>> models = {
      Build(RodPendulumSpec()), DoublePendulum(), Build(FloatingChainSpec()),
      Build(FloatingPrismaticChainSpec())};
  // The shipped models, where their files exist.
  for (const std::string& name : ShippedModelNames()) {
    models.push_back(LoadModel(name));
  }
  return models;
}

TEST(MultibodyOdeTest, RightHandSideIsTheForwardDynamics) {
  std::mt19937 rng(7);
  for (const auto& model : TestModels()) {
    const OdeSystem system = MakeMultibodyOde(model);
    const int n = model->dof();
    ASSERT_EQ(system.size, 2 * n) << model->name();
    const Eigen::VectorXd q = RandomConfiguration(*model, &rng);
    const Eigen::VectorXd qd = RandomVector(n, 2.0, &rng);
    Eigen::VectorXd xdot(2 * n);
    system.rhs(0.0, MultibodyState(q, qd), &xdot);
    EXPECT_EQ(xdot.head(n), qd) << model->name();
    // Independent check through the Newton-Euler residual: the returned
    // accelerations satisfy M qdd + C qd + g = 0 (u = 0, lambda = 0).
    const Eigen::VectorXd residual = InverseDynamicsResidual<double>(
        *model, q, qd, xdot.tail(n),
        Eigen::VectorXd::Zero(model->actuated_count()), Eigen::VectorXd());
    const double scale =
        1.0 + GravityForces<double>(*model, q).cwiseAbs().maxCoeff();
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-10 * scale) << model->name();
  }
}

TEST(MultibodyOdeTest, AutodiffJacobianMatchesCentralDifferences) {
  std::mt19937 rng(11);
  int models_checked = 0;
  for (const auto& model : TestModels()) {
    const OdeSystem system = MakeMultibodyOde(model);
    const int n = model->dof();
    auto f = [&system](const Eigen::VectorXd& x) {
      Eigen::VectorXd xdot(x.size());
      system.rhs(0.0, x, &xdot);
      return xdot;
    };
    double worst = 0.0;
    for (int sample = 0; sample < kStatesPerModel; ++sample) {
      const Eigen::VectorXd x = MultibodyState(
          RandomConfiguration(*model, &rng), RandomVector(n, 2.0, &rng));
      Eigen::MatrixXd jac(2 * n, 2 * n);
      system.jacobian(0.0, x, &jac);
      const Eigen::MatrixXd fd = CentralDifferenceJacobian(f, x, 1e-6);
      const double difference = RelativeDifference(jac, fd);
      worst = std::max(worst, difference);
      EXPECT_LT(difference, kFdTolerance)
          << model->name() << " sample " << sample;
      // d(qd)/dq = 0 and d(qd)/dqd = I exactly.
      EXPECT_EQ(jac.topLeftCorner(n, n), Eigen::MatrixXd::Zero(n, n));
      EXPECT_EQ(jac.topRightCorner(n, n), Eigen::MatrixXd::Identity(n, n));
      // The acceleration block is not trivially zero.
      EXPECT_GT(jac.bottomRows(n).cwiseAbs().maxCoeff(), 1e-3);
    }
    char text[32];
    std::snprintf(text, sizeof(text), "%.3e", worst);
    RecordProperty("fd_relative_difference_" + model->name(), text);
    ++models_checked;
  }
  EXPECT_GE(models_checked, 4);
}

// The chunked Jet passes cover sizes below, at and above kJetChunk: a
// functor with a hand-derived Jacobian, f_i = sin(x_{i+1}) x_i^2 + t x_0.
struct CoupledFunctor {
  template <typename T>
  void operator()(double t, const VectorX<T>& x, VectorX<T>* xdot) const {
    using std::sin;
    const int n = static_cast<int>(x.size());
    for (int i = 0; i < n; ++i) {
      (*xdot)[i] = sin(x[(i + 1) % n]) * x[i] * x[i] + T(t) * x[0];
    }
  }
};

TEST(MultibodyOdeTest, GenericFunctorJacobianIsExact) {
  for (const int n : {1, 3, kJetChunk, kJetChunk + 1, 2 * kJetChunk + 3}) {
    const OdeSystem system = MakeAutodiffOde(n, CoupledFunctor{});
    ASSERT_EQ(system.size, n);
    std::mt19937 rng(n);
    const Eigen::VectorXd x = RandomVector(n, 1.5, &rng);
    const double t = 0.7;
    Eigen::MatrixXd jac(n, n);
    system.jacobian(t, x, &jac);
    // Hand-derived: df_i/dx_i = 2 x_i sin(x_{i+1}), df_i/dx_{i+1} =
    // x_i^2 cos(x_{i+1}), df_i/dx_0 += t.
    Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      const int next = (i + 1) % n;
      exact(i, i) += 2.0 * x[i] * std::sin(x[next]);
      exact(i, next) += x[i] * x[i] * std::cos(x[next]);
      exact(i, 0) += t;
    }
    EXPECT_LT((jac - exact).cwiseAbs().maxCoeff(), 1e-14) << "n = " << n;
    Eigen::VectorXd xdot(n);
    system.rhs(t, x, &xdot);
    EXPECT_NEAR(xdot[0], std::sin(x[1 % n]) * x[0] * x[0] + t * x[0], 1e-15);
  }
}

// A generic ODE with an AD Jacobian integrates to the closed form: the
// logistic equation x' = r x (1 - x), x(t) = 1 / (1 + (1/x0 - 1) e^{-r t}).
TEST(MultibodyOdeTest, GenericFunctorIntegrates) {
  const double r = 3.0;  // 1/s
  const OdeSystem system =
      MakeAutodiffOde(1, [r](double, const auto& x, auto* xdot) {
        using Scalar = typename std::decay_t<decltype(x)>::Scalar;
        (*xdot)[0] = Scalar(r) * x[0] * (Scalar(1.0) - x[0]);
      });
  const double x0 = 0.01;
  const std::vector<double> times = {0.0, 0.5, 1.0, 2.0, 4.0};
  CvodeOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  const IntegrationResult result =
      Integrate(system, Eigen::VectorXd::Constant(1, x0), times, options);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_GT(result.jacobian_evaluations, 0);
  for (size_t k = 0; k < times.size(); ++k) {
    const double exact =
        1.0 / (1.0 + (1.0 / x0 - 1.0) * std::exp(-r * times[k]));
    EXPECT_NEAR(result.states[k][0], exact, 1e-8) << "t = " << times[k];
  }
}

// A functor model through the DynamicsModel interface. Reference: under a
// constant acceleration u, p(t) = p0 + v0 t + u t^2 / 2, v(t) = v0 + u t.
TEST(MultibodyOdeTest, DynamicsModelOdeIntegratesADoubleIntegrator) {
  const double u = 2.0;  // m/s^2
  const OdeSystem system =
      MakeDynamicsOde(MakeDoubleIntegrator(), Eigen::VectorXd::Constant(1, u));
  ASSERT_EQ(system.size, 2);
  Eigen::MatrixXd jac(2, 2);
  system.jacobian(0.0, Eigen::Vector2d(0.3, -0.2), &jac);
  EXPECT_EQ(jac, (Eigen::Matrix2d() << 0.0, 1.0, 0.0, 0.0).finished());
  const Eigen::Vector2d x0(0.5, -1.0);
  const std::vector<double> times = {0.0, 0.5, 1.0, 3.0};
  CvodeOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  const IntegrationResult result = Integrate(system, x0, times, options);
  ASSERT_TRUE(result.ok()) << result.message;
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    EXPECT_NEAR(result.states[k][0], x0[0] + x0[1] * t + u * t * t / 2, 1e-9);
    EXPECT_NEAR(result.states[k][1], x0[1] + u * t, 1e-9);
  }
  EXPECT_THROW(MakeDynamicsOde(MakeDoubleIntegrator(), Eigen::VectorXd()),
               std::invalid_argument);
}

// A multibody model through the DynamicsModel interface, with controls:
// the accelerations satisfy the Newton-Euler residual with that u, and with
// u = 0 the system equals MakeMultibodyOde.
TEST(MultibodyOdeTest, DynamicsModelOdeOfAMultibodyModel) {
  std::mt19937 rng(5);
  for (const std::string& name : ShippedModelNames()) {
    const auto model = LoadModel(name);
    const int n = model->dof();
    const auto dynamics = std::make_shared<const MultibodyDynamics>(model);
    const Eigen::VectorXd u = RandomVector(model->actuated_count(), 5.0, &rng);
    const OdeSystem actuated = MakeDynamicsOde(dynamics, u);
    const OdeSystem passive =
        MakeDynamicsOde(dynamics, Eigen::VectorXd::Zero(u.size()));
    const OdeSystem reference = MakeMultibodyOde(model);
    const Eigen::VectorXd q = RandomConfiguration(*model, &rng);
    const Eigen::VectorXd qd = RandomVector(n, 1.0, &rng);
    const Eigen::VectorXd x = MultibodyState(q, qd);
    Eigen::VectorXd xdot(2 * n);
    actuated.rhs(0.0, x, &xdot);
    const Eigen::VectorXd residual = InverseDynamicsResidual<double>(
        *model, q, qd, xdot.tail(n), u, Eigen::VectorXd());
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9) << name;
    Eigen::VectorXd xdot_passive(2 * n), xdot_reference(2 * n);
    passive.rhs(0.0, x, &xdot_passive);
    reference.rhs(0.0, x, &xdot_reference);
    EXPECT_EQ(xdot_passive, xdot_reference) << name;
    Eigen::MatrixXd jac_passive(2 * n, 2 * n), jac_reference(2 * n, 2 * n);
    passive.jacobian(0.0, x, &jac_passive);
    reference.jacobian(0.0, x, &jac_reference);
    EXPECT_EQ(jac_passive, jac_reference) << name;
  }
}

TEST(MultibodyOdeTest, StateEnergyIsKineticPlusPotential) {
  const auto model = DoublePendulum();
  const Eigen::VectorXd q = Eigen::Vector2d(0.3, -0.4);
  const Eigen::VectorXd qd = Eigen::Vector2d(1.0, 2.0);
  const Energy energy = StateEnergy(*model, MultibodyState(q, qd));
  EXPECT_DOUBLE_EQ(energy.kinetic, KineticEnergy<double>(*model, q, qd));
  EXPECT_DOUBLE_EQ(energy.potential, PotentialEnergy<double>(*model, q));
  EXPECT_GT(energy.kinetic, 0.0);
  EXPECT_DOUBLE_EQ(energy.total(), energy.kinetic + energy.potential);
  EXPECT_THROW(StateEnergy(*model, q), std::invalid_argument);
  EXPECT_THROW(MakeMultibodyOde(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace workbench::integrators
