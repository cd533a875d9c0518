// Closed-form chain kinematics (chain_kinematics.h, eqs. K.1-K.3) and
// inverse dynamics (chain_dynamics.h, eqs. D.1-D.4) of every shipped model
// against the templated multibody algorithms (positions, Jacobians, RNEA,
// the mass matrix) and against central finite differences of themselves.

#include "workbench/model/chain_dynamics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "workbench/model/chain_kinematics.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

using testing::CentralDifferenceJacobian;
using testing::RelativeDifference;

class ChainDynamicsTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = LoadModel(GetParam());
    rng_.seed(5);
    q_ = testing::RandomConfiguration(*model_, &rng_);
    qd_ = testing::RandomVector(model_->dof(), 2.0, &rng_);
    qdd_ = testing::RandomVector(model_->dof(), 3.0, &rng_);
  }
  const MultibodyModel& model() const { return *model_; }
  std::shared_ptr<const MultibodyModel> model_;
  std::mt19937 rng_;
  Eigen::VectorXd q_, qd_, qdd_;
};

// RelativeDifference of two points or vectors of the plane.
double Relative2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// A point on each contact's body at q (chain values gathered from x).
ChainPoint PointAt(const MultibodyModel& model, int contact,
                   const Eigen::VectorXd& x) {
  const MultibodyModel::ContactPoint& point = model.contacts()[contact];
  const std::vector<int>& chain = model.chain_coordinates(point.body);
  return ChainPoint(model, point.body, point.position,
                    [&](int k) { return x[chain[k]]; });
}

TEST_P(ChainDynamicsTest, ChainPointMatchesPointKinematicsAndDifferences) {
  for (int c = 0; c < model().contact_count(); ++c) {
    const MultibodyModel::ContactPoint& point = model().contacts()[c];
    const std::vector<int>& chain = model().chain_coordinates(point.body);
    ASSERT_TRUE(ChainKinematicsSupported(model(), point.body));
    const ChainPoint p = PointAt(model(), c, q_);
    ASSERT_EQ(p.size(), static_cast<int>(chain.size()));
    // Reference: the model's PointPosition / PointJacobian.
    EXPECT_LE(
        Relative2(p.position(), PointPosition<double>(model(), q_, point.body,
                                                      point.position)),
        1e-12);
    const Eigen::MatrixXd jac =
        PointJacobian<double>(model(), q_, point.body, point.position);
    const int m = p.size();
    for (int k = 0; k < m; ++k) {
      EXPECT_LE(Relative2(p.First(k), jac.col(chain[k])), 1e-12);
    }
    // Second and third derivatives (K.3) against differences of the first
    // and second, along each chain coordinate.
    for (int i = 0; i < m; ++i) {
      auto first = [&](const Eigen::VectorXd& x) {
        return Eigen::VectorXd(PointAt(model(), c, x).First(i));
      };
      const Eigen::MatrixXd d2 = CentralDifferenceJacobian(first, q_);
      for (int j = 0; j < m; ++j) {
        EXPECT_LE(Relative2(p.Derivative({i, j}), d2.col(chain[j])), 1e-7);
        auto second = [&](const Eigen::VectorXd& x) {
          return Eigen::VectorXd(PointAt(model(), c, x).Derivative({i, j}));
        };
        const Eigen::MatrixXd d3 = CentralDifferenceJacobian(second, q_);
        for (int l = 0; l < m; ++l) {
          EXPECT_LE(Relative2(p.Derivative({i, j, l}), d3.col(chain[l])), 1e-7);
        }
      }
    }
  }
}

TEST_P(ChainDynamicsTest, JacobianMatchesRneaMassMatrixAndDifferences) {
  ASSERT_TRUE(ChainDynamicsSupported(model()));
  InverseDynamicsJacobian d;
  ComputeInverseDynamicsJacobian(model(), q_, qd_, qdd_, &d);
  // Reference: RNEA (tau) and the composite mass matrix (dtau/dqdd).
  EXPECT_LE(RelativeDifference(d.tau,
                               InverseDynamics<double>(model(), q_, qd_, qdd_)),
            1e-12);
  EXPECT_LE(RelativeDifference(d.d_qdd, MassMatrix<double>(model(), q_)),
            1e-12);
  auto tau_q = [&](const Eigen::VectorXd& x) {
    return InverseDynamics<double>(model(), x, qd_, qdd_);
  };
  auto tau_qd = [&](const Eigen::VectorXd& x) {
    return InverseDynamics<double>(model(), q_, x, qdd_);
  };
  EXPECT_LE(RelativeDifference(d.d_q, CentralDifferenceJacobian(tau_q, q_)),
            1e-7);
  EXPECT_LE(RelativeDifference(d.d_qd, CentralDifferenceJacobian(tau_qd, qd_)),
            1e-7);
}

TEST_P(ChainDynamicsTest, HessianMatchesDifferencesOfTheGradient) {
  const int n = model().dof();
  const Eigen::VectorXd w = testing::RandomVector(n, 1.0, &rng_);
  // Gradient of w^T tau over [q, qd, qdd] from the closed-form Jacobian.
  auto gradient = [&](const Eigen::VectorXd& x) {
    InverseDynamicsJacobian d;
    ComputeInverseDynamicsJacobian(model(), x.head(n), x.segment(n, n),
                                   x.tail(n), &d);
    Eigen::VectorXd g(3 * n);
    g << d.d_q.transpose() * w, d.d_qd.transpose() * w, d.d_qdd.transpose() * w;
    return g;
  };
  Eigen::VectorXd x(3 * n);
  x << q_, qd_, qdd_;
  const Eigen::MatrixXd fd = CentralDifferenceJacobian(gradient, x);
  InverseDynamicsHessian h;
  ComputeInverseDynamicsHessian(model(), q_, qd_, qdd_, w, &h);
  Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  exact.block(0, 0, n, n) = h.qq;
  exact.block(0, n, n, n) = h.q_qd;
  exact.block(n, 0, n, n) = h.q_qd.transpose();
  exact.block(n, n, n, n) = h.qd_qd;
  exact.block(0, 2 * n, n, n) = h.q_qdd;
  exact.block(2 * n, 0, n, n) = h.q_qdd.transpose();
  EXPECT_LE(RelativeDifference(exact, fd), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, ChainDynamicsTest,
                         ::testing::Values("walker", "walker_pin_feet",
                                           "pendulum", "monoped"));

}  // namespace
}  // namespace workbench
