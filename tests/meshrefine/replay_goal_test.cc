// The replay goal's per-segment eta bounds (R1-R2 of
// meshrefine/replay_goal.h) on the pendulum (state [theta; omega], rad and
// rad/s) and the walker. The references are R1-R2 evaluated by hand in each
// test's comment.

#include "workbench/meshrefine/replay_goal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "workbench/task/task.h"

namespace workbench::meshrefine {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;  // rad
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Knots 0, 0.1, 0.2, 0.4, 0.5 s, goal 0.3 s, sigma = 10 1/s: the segments
// starting before 0.3 s are the first three (n_r = 3); their ends lie
// 0.2 s, 0.1 s and -0.1 s (clamped to 0) before the goal, so
// b_k,theta = 1 deg e^(-10 {0.2, 0.1, 0}) / 3 (R1) and b_k,omega =
// b_k,theta max(10, 1 / 0.3) = 10 b_k,theta (R2); the last segment starts
// at 0.4 s and is unbounded.
TEST(ReplayGoalTest, BoundsDecayWithTheGrowthBeforeTheGoal) {
  const auto pendulum = LoadTask("pendulum_swing_up").model;
  const Eigen::MatrixXd b =
      ReplayGoalBounds(*pendulum, {0.0, 0.1, 0.2, 0.4, 0.5}, 0.3, 10.0);
  ASSERT_EQ(b.rows(), 4);
  ASSERT_EQ(b.cols(), 2);
  const double expected_theta[] = {kDegree * std::exp(-2.0) / 3,
                                   kDegree * std::exp(-1.0) / 3, kDegree / 3};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b(k, 0), expected_theta[k], 1e-15) << "segment " << k;
    EXPECT_NEAR(b(k, 1), 10.0 * expected_theta[k], 1e-14) << "segment " << k;
  }
  EXPECT_EQ(b(3, 0), kInfinity);
  EXPECT_EQ(b(3, 1), kInfinity);
}

// No measured growth (NaN) counts as sigma = 0: every segment before the
// goal gets D / n_r, and a velocity row D / T_r / n_r (R2 at sigma = 0).
// Goal 0.25 s on knots 0, 0.1, 0.2, 0.3 s: n_r = 3.
TEST(ReplayGoalTest, NoGrowthSharesTheThresholdEqually) {
  const auto pendulum = LoadTask("pendulum_swing_up").model;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double rate : {nan, -5.0, 0.0}) {
    const Eigen::MatrixXd b =
        ReplayGoalBounds(*pendulum, {0.0, 0.1, 0.2, 0.3}, 0.25, rate);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b(k, 0), kDegree / 3, 1e-16) << "rate " << rate;
      EXPECT_NEAR(b(k, 1), kDegree / 0.25 / 3, 1e-15) << "rate " << rate;
    }
  }
}

// The walker's rows in m get 1 cm, those in rad 1 degree, and each
// velocity row its position row's threshold times sigma (R2 with sigma =
// 20 1/s > 1 / T_r = 2 1/s). One segment ends at the goal: e^0 = 1.
TEST(ReplayGoalTest, WalkerRowsTakeTheirUnitsThresholds) {
  const auto walker = LoadTask("gait").model;
  const Eigen::MatrixXd b = ReplayGoalBounds(*walker, {0.0, 0.5}, 0.5, 20.0);
  const std::vector<std::string> units = walker->StateUnits();
  const int nq = walker->position_size();
  ASSERT_EQ(b.cols(), 2 * nq);
  for (int i = 0; i < nq; ++i) {
    const double d = units[i] == "m" ? 0.01 : kDegree;
    EXPECT_DOUBLE_EQ(b(0, i), d) << units[i];
    EXPECT_DOUBLE_EQ(b(0, nq + i), 20.0 * d) << units[nq + i];
  }
}

TEST(ReplayGoalTest, RejectsAMeshWithoutSegmentsAndANonPositiveHorizon) {
  const auto pendulum = LoadTask("pendulum_swing_up").model;
  EXPECT_THROW(ReplayGoalBounds(*pendulum, {0.0}, 0.1, 1.0),
               std::invalid_argument);
  EXPECT_THROW(ReplayGoalBounds(*pendulum, {0.0, 1.0}, 0.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(ReplayGoalBounds(*pendulum, {0.0, 1.0}, kInfinity, 1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace workbench::meshrefine
