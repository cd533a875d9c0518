// Prescribed-force replay (integrators/replay.h), the pushes of the plan's
// state equation and the divergence thresholds.
//
// References:
//  * Exact analytic trajectories put into Hermite-Simpson points, whose
//    interpolant reproduces them (cubic x, quadratic u): the block move
//    p = 3t^2 - 2t^3 m under u = 6 - 12t m/s^2, and a free-flying body
//    x = x0 + vx t, y = y0 + vy t - g t^2 / 2, theta = theta0 + w t. The
//    replay's drift is then CVODE's own error: at the tolerance level, and
//    falling when the tolerance does.
//  * The trapezoid's interpolant of the exact block move (derived below):
//    restarted at every knot, the replay (the exact solution) departs from
//    the plan's q by 12 h^3 (tau^2/4 - tau^3/6), h^3 at the segment's end.
//  * Rollouts on the compliant floor of a 10 kg block with one contact
//    point: a plan hovering at 0.5 m without force falls freely, crossing
//    1 cm at sqrt(2 (0.01 m) / g); a plan resting on the floor with
//    lambda = m g settles at the static penetration m g / k (plus the
//    smoothing's shift, computed from the header's formulas).
//  * A push of F N at the tip of the 1 kg, 1 m pendulum hanging at rest:
//    thetadd = F L / (m L^2 / 3) = 3 F rad/s^2 while it acts.
//  * The same pendulum held upright at rest (an unstable equilibrium of the
//    passive dynamics): linearized, phi'' = a^2 phi with a^2 = 3 g / (2 L),
//    so an offset delta on angle and rate grows as
//    delta (cosh(a t) + sinh(a t) / a).

#include "workbench/integrators/replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "tests/support/exact_trajectory.h"
#include "tests/support/finite_difference.h"
#include "tests/support/test_models.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/collocation_error.h"
#include "workbench/integrators/rollout.h"
#include "workbench/model/double_integrator.h"
#include "workbench/model/model_file.h"

namespace workbench::integrators {
namespace {

using testing::ExactBlockMove;
using testing::ExactTrajectory;

// Scientific notation for recorded values.
std::string Sci(double value) { return FormatScientific(value, 3); }

ReplayOptions WithTolerance(double tolerance) {
  ReplayOptions options;
  options.cvode.rtol = tolerance;
  options.cvode.atol = tolerance;
  return options;
}

TEST(ReplayTest, ExactBlockMoveDriftsAtTheToleranceLevel) {
  const auto model = MakeDoubleIntegrator();
  const CollocationTrajectory traj = ExactBlockMove("hermite_simpson", 10);
  const ReplayResult loose =
      ReplayPrescribedForces(*model, traj, WithTolerance(1e-8));
  const ReplayResult tight =
      ReplayPrescribedForces(*model, traj, WithTolerance(1e-11));
  ASSERT_TRUE(loose.ok()) << loose.message;
  ASSERT_TRUE(tight.ok()) << tight.message;
  // 10 segments x 10 samples + the start.
  EXPECT_EQ(loose.times.size(), 101u);
  EXPECT_DOUBLE_EQ(loose.times.back(), 1.0);
  // Global error of a few hundred local tolerances at most (states ~1).
  EXPECT_LE(loose.max_drift.maxCoeff(), 1e-6);
  EXPECT_LE(tight.max_drift.maxCoeff(), 1e-9);
  // The drift is CVODE's: three decades of tolerance buy at least two.
  EXPECT_LT(tight.max_drift.maxCoeff(), 1e-2 * loose.max_drift.maxCoeff());
  const std::vector<SegmentDefect> defects =
      ReplaySegments(*model, traj, WithTolerance(1e-11));
  ASSERT_EQ(defects.size(), 10u);
  for (const SegmentDefect& d : defects) {
    EXPECT_EQ(d.status, IntegrationResult::kSuccess);
    EXPECT_LE(d.max_drift.maxCoeff(), 1e-10);
  }
  RecordProperty("max_drift_rtol_1e-8", Sci(loose.max_drift.maxCoeff()));
  RecordProperty("max_drift_rtol_1e-11", Sci(tight.max_drift.maxCoeff()));
}

TEST(ReplayTest, FreeFlightOfAMultibodyDriftsAtTheToleranceLevel) {
  ModelSpec spec;
  spec.name = "free_body";
  spec.bodies.push_back(testing::Body("body", "world", JointType::kFloating,
                                      Eigen::Vector2d::Zero(), 2.0, 0.1,
                                      Eigen::Vector2d::Zero()));
  const auto model = std::make_shared<const MultibodyDynamics>(
      std::make_shared<const MultibodyModel>(spec));
  const double g = 9.81;
  const CollocationTrajectory traj = ExactTrajectory(
      "hermite_simpson", 8, 1.0, 3, 0,
      [g](double t) {
        Eigen::VectorXd x(6);
        x << 0.5 * t, 1.0 + 2.0 * t - 0.5 * g * t * t, 0.3 + 4.0 * t, 0.5,
            2.0 - g * t, 4.0;
        return x;
      },
      [g](double) { return Eigen::Vector3d(0.0, -g, 0.0); },
      [](double) { return Eigen::VectorXd(0); });
  // eps vanishes: the interpolant is the exact solution.
  for (const SegmentError& e : ComputeCollocationErrors(*model, traj)) {
    EXPECT_LE(e.eta.maxCoeff(), 1e-14);
  }
  const ReplayResult r =
      ReplayPrescribedForces(*model, traj, WithTolerance(1e-10));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(r.max_drift.maxCoeff(), 1e-8);
}

TEST(ReplayTest, RestartedTrapezoidMatchesClosedForm) {
  // The trapezoid's q interpolant of the exact points is
  //   q_k + h tau v_k + h tau^2/2 (v_k+1 - v_k),
  // and with v_k+1 - v_k = h (a_k + a_k+1)/2, a' = -12, the exact solution
  // minus it is -12 h^3 (tau^2/4 - tau^3/6): |.| grows to h^3 at tau = 1.
  // The v interpolant is exact (a linear). The replay from x(t_k) under the
  // (exact) linear u is the exact solution.
  const auto model = MakeDoubleIntegrator();
  const int segments = 10;
  const double h = 0.1;
  const CollocationTrajectory traj = ExactBlockMove("trapezoidal", segments);
  const std::vector<SegmentDefect> defects =
      ReplaySegments(*model, traj, WithTolerance(1e-12));
  for (const SegmentDefect& d : defects) {
    EXPECT_NEAR(d.max_drift[0], h * h * h, 1e-9);
    EXPECT_NEAR(d.end_drift[0], h * h * h, 1e-9);
    EXPECT_LE(d.max_drift[1], 1e-9);
  }
  // Whole horizon: the knot values are exact, so the replay is the exact
  // solution too, and each segment's largest drift is again h^3 at its end.
  const ReplayResult r =
      ReplayPrescribedForces(*model, traj, WithTolerance(1e-12));
  ASSERT_TRUE(r.ok());
  for (int s = 0; s < segments; ++s) {
    EXPECT_NEAR(r.segment_max_drift(s, 0), h * h * h, 1e-9) << s;
  }
  // Started at knot 5: samples from t = 0.5 s, earlier segments NaN.
  ReplayOptions from_five = WithTolerance(1e-12);
  from_five.start_knot = 5;
  const ReplayResult later = ReplayPrescribedForces(*model, traj, from_five);
  EXPECT_DOUBLE_EQ(later.times.front(), 0.5);
  EXPECT_TRUE(std::isnan(later.segment_max_drift(4, 0)));
  EXPECT_NEAR(later.segment_max_drift(5, 0), h * h * h, 1e-9);
}

TEST(ReplayTest, FailuresAreStatuses) {
  const auto model = MakeDoubleIntegrator();
  const CollocationTrajectory traj = ExactBlockMove("hermite_simpson", 4);
  ReplayOptions options;
  options.cvode.max_steps = 1;
  const ReplayResult r = ReplayPrescribedForces(*model, traj, options);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, IntegrationResult::kTooMuchWork);
  EXPECT_FALSE(r.message.empty());
  EXPECT_FALSE(r.times.empty());
  options.samples_per_segment = 0;
  EXPECT_THROW(ReplayPrescribedForces(*model, traj, options),
               std::invalid_argument);
}

std::shared_ptr<const MultibodyDynamics> ContactBlock(double mass) {
  ModelSpec spec;
  spec.name = "block";
  spec.bodies.push_back(testing::Body("block", "world", JointType::kFloating,
                                      Eigen::Vector2d::Zero(), mass, 0.1 * mass,
                                      Eigen::Vector2d::Zero()));
  ContactPointSpec contact;
  contact.name = "corner";
  contact.body = "block";
  spec.contacts.push_back(contact);
  return std::make_shared<const MultibodyDynamics>(
      std::make_shared<const MultibodyModel>(spec));
}

// A plan holding the block at height y with contact force lambda_n.
CollocationTrajectory HoldingPlan(double y, double lambda_n) {
  return ExactTrajectory(
      "hermite_simpson", 10, 1.0, 3, 1,
      [y](double) {
        Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
        x[1] = y;
        return x;
      },
      [](double) { return Eigen::Vector3d::Zero(); },
      [](double) { return Eigen::VectorXd(0); },
      Eigen::Vector2d(lambda_n, 0.0));
}

TEST(RolloutTest, HoveringPlanFallsFreely) {
  const auto model = ContactBlock(10.0);
  RolloutOptions options;
  options.samples_per_segment = 100;  // 1 ms
  const RolloutResult r =
      RolloutOnCompliantGround(*model, HoldingPlan(0.5, 0.0), options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_TRUE(r.divergence.crossed());
  EXPECT_EQ(r.divergence.component, 1);            // q.y
  const double fall = std::sqrt(2 * 0.01 / 9.81);  // s
  EXPECT_GE(r.divergence.time, fall);
  EXPECT_LE(r.divergence.time, fall + 1e-3 + 1e-12);
  // Free fall until contact at 0.5 m (t = 0.319 s): y drift g t^2 / 2.
  EXPECT_NEAR(r.drift[200][1], 0.5 * 9.81 * 0.2 * 0.2, 1e-6);
}

TEST(RolloutTest, RestingPlanSettlesAtTheStaticPenetration) {
  const double mass = 10.0;
  const auto model = ContactBlock(mass);
  RolloutOptions options;
  const RolloutResult r =
      RolloutOnCompliantGround(*model, HoldingPlan(0.0, mass * 9.81), options);
  ASSERT_TRUE(r.ok()) << r.message;
  // m g / k, shifted by the smoothing of compliant_ground.h: the root of
  // P_f(k P_d(delta)) = m g, P_w(x) = x^3 / (x^2 + w^2), by bisection.
  const CompliantGroundOptions& g = options.ground;
  auto smooth = [](double x, double w) { return x * x * x / (x * x + w * w); };
  double low = 0.0, high = 2 * mass * 9.81 / g.stiffness;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    const double force = smooth(
        g.stiffness * smooth(mid, g.penetration_smoothing), g.force_smoothing);
    (force < mass * 9.81 ? low : high) = mid;
  }
  const double penetration = 0.5 * (low + high);  // m
  EXPECT_FALSE(r.divergence.crossed());
  // Released at the surface: at most 2 m g / k (undamped bound).
  EXPECT_LE(r.max_drift[1], 2 * penetration);
  EXPECT_NEAR(r.drift.back()[1], penetration, 1e-6);
  EXPECT_LE(r.drift.back()[0], 1e-9);  // no slip
  EXPECT_THROW(RolloutOnCompliantGround(*MakeDoubleIntegrator(),
                                        ExactBlockMove("hermite_simpson", 2)),
               std::invalid_argument);
}

TEST(PerturbationTest, PushOnThePendulumTip) {
  const auto model =
      std::make_shared<const MultibodyDynamics>(LoadModel("pendulum"));
  Perturbation push;
  push.body = "rod";
  push.point = Eigen::Vector2d(0.0, -1.0);  // the tip
  push.force = Eigen::Vector2d(2.0, 0.0);   // N, horizontal
  push.start = 0.2;
  push.end = 0.4;
  const Eigen::VectorXd x = Eigen::Vector2d::Zero();  // hanging at rest
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd xdot;
  PlanStateDerivative<double>(*model, {push}, 0.3, x, u, lambda, &xdot);
  EXPECT_NEAR(std::abs(xdot[1]), 3.0 * 2.0, 1e-12);  // 3 F rad/s^2
  PlanStateDerivative<double>(*model, {push}, 0.5, x, u, lambda, &xdot);
  EXPECT_NEAR(xdot[1], 0.0, 1e-15);  // inactive after `end`
  // The Jet road (replay Jacobians) against central differences, at a
  // general state.
  const Eigen::VectorXd x1 = Eigen::Vector2d(0.7, -1.3);
  auto f = [&](const Eigen::VectorXd& state) {
    Eigen::VectorXd out;
    PlanStateDerivative<double>(*model, {push}, 0.3, state, u, lambda, &out);
    return out;
  };
  const Eigen::MatrixXd numeric = testing::CentralDifferenceJacobian(f, x1);
  const Eigen::MatrixXd exact = testing::JetJacobian(
      [&](const VectorX<Jet1>& state) {
        VectorX<Jet1> out;
        PlanStateDerivative<Jet1>(*model, {push}, 0.3, state, u.cast<Jet1>(),
                                  lambda.cast<Jet1>(), &out);
        return out;
      },
      x1);
  EXPECT_LE((numeric - exact).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_THROW(
      {
        Perturbation bad = push;
        bad.body = "no_such_body";
        PlanStateDerivative<double>(*model, {bad}, 0.3, x, u, lambda, &xdot);
      },
      std::invalid_argument);
}

// MeasureReplayGrowth on the upright pendulum: the time at which the
// separation of the two replays reaches 1e-2 rad is the closed form's
// (linearization, solved by bisection; the cubic term of sin changes phi
// by phi^2 / 6 ~ 2e-5 relative there), and the rate follows from it.
TEST(ReplayTest, UprightPendulumGrowsAtItsLinearizedExponent) {
  const auto model =
      std::make_shared<const MultibodyDynamics>(LoadModel("pendulum"));
  const double pi = std::numbers::pi;
  const CollocationTrajectory upright = ExactTrajectory(
      "trapezoidal", 40, 4.0, 1, 1,
      [pi](double) { return Eigen::Vector2d(pi, 0.0); },
      [](double) { return Eigen::VectorXd::Zero(1); },
      [](double) { return Eigen::VectorXd::Zero(1); });
  const ReplayOptions options = WithTolerance(1e-12);
  const ReplayResult reference =
      ReplayPrescribedForces(*model, upright, options);
  ASSERT_TRUE(reference.ok()) << reference.message;
  const double delta = 1e-6, saturation = 1e-2;
  const ReplayGrowth growth = MeasureReplayGrowth(*model, upright, reference,
                                                  options, delta, saturation);
  ASSERT_TRUE(growth.reached());
  EXPECT_EQ(growth.component, 0);                // theta
  const double a = std::sqrt(3.0 * 9.81 / 2.0);  // 1/s
  auto phi = [&](double t) {
    return delta * (std::cosh(a * t) + std::sinh(a * t) / a);
  };
  double lo = 0.0, hi = 4.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (phi(mid) < saturation ? lo : hi) = mid;
  }
  EXPECT_NEAR(growth.time, lo, 1e-3 * lo) << Sci(growth.time);  // s
  EXPECT_NEAR(growth.rate, std::log(saturation / delta) / lo,
              1e-3 * growth.rate);  // 1/s
  // Near a's value once the transient has passed (cosh + sinh / a is
  // (1 + 1/a) e^{a t} / 2 for large t).
  EXPECT_NEAR(growth.rate, a, 0.1 * a);
  EXPECT_THROW(
      MeasureReplayGrowth(*model, upright, reference, options, 1e-2, 1e-2),
      std::invalid_argument);
}

TEST(ThresholdTest, PositionsInMetresAndRadiansOnly) {
  const auto walker =
      std::make_shared<const MultibodyDynamics>(LoadModel("walker"));
  const Eigen::VectorXd t = DivergenceThresholds(*walker);
  const std::vector<std::string> units = walker->StateUnits();
  for (int i = 0; i < t.size(); ++i) {
    if (units[i] == "m") {
      EXPECT_EQ(t[i], 0.01);
    } else if (units[i] == "rad") {
      EXPECT_DOUBLE_EQ(t[i], M_PI / 180.0);
    } else {
      EXPECT_TRUE(std::isinf(t[i])) << units[i];  // velocities
    }
  }
  const Eigen::Vector2d thresholds(0.01, kInfinity);
  const std::vector<double> times = {0.0, 0.1, 0.2};
  const std::vector<Eigen::VectorXd> below = {Eigen::Vector2d(0.0, 5.0),
                                              Eigen::Vector2d(0.009, 50.0),
                                              Eigen::Vector2d(0.01, 500.0)};
  EXPECT_FALSE(FirstCrossing(times, below, thresholds).crossed());
  std::vector<Eigen::VectorXd> above = below;
  above[2][0] = 0.011;
  const ThresholdCrossing c = FirstCrossing(times, above, thresholds);
  EXPECT_TRUE(c.crossed());
  EXPECT_EQ(c.component, 0);
  EXPECT_DOUBLE_EQ(c.time, 0.2);
}

}  // namespace
}  // namespace workbench::integrators
