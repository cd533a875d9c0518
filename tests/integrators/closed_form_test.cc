// Passive multibody motions with closed-form solutions, integrated with
// CVODE through the multibody ODE: pendulum periods and ballistic flight.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <boost/math/special_functions/ellint_1.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/cvode_options.h"
#include "tests/support/test_models.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/integrators/multibody_ode.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {
namespace {

using workbench::testing::Body;
using workbench::testing::Coordinate;
using workbench::testing::TightCvodeOptions;

constexpr double kGravity = 9.81;  // m/s^2

// One body on a revolute pivot at the world origin, CoM at distance
// `length` below the pivot at theta = 0.
std::shared_ptr<const MultibodyModel> PivotedBody(double mass, double inertia,
                                                  double length) {
  ModelSpec spec;
  spec.name = "pivoted_body";
  spec.source = "<test>";
  spec.gravity = kGravity;
  BodySpec body =
      Body("body", "world", JointType::kRevolute, Eigen::Vector2d::Zero(), mass,
           inertia, Eigen::Vector2d(0.0, -length));
  body.joint.coordinates = {Coordinate("theta")};
  spec.bodies.push_back(body);
  return std::make_shared<const MultibodyModel>(spec);
}

// Period of a pendulum released from rest at theta0 (rad), measured from
// the zero crossings of theta over about three periods. Each crossing is
// located on the cubic Hermite interpolant of (theta, theta_dot) between
// two output samples (interpolation error O(h^4), far below 1e-9 s here).
double MeasuredPeriod(const std::shared_ptr<const MultibodyModel>& model,
                      double theta0, double expected_period,
                      CvodeOptions::Method method) {
  const double h = 0.005;  // s, output spacing
  const std::vector<double> times =
      UniformOutputTimes(0.0, 3.2 * expected_period, 1.0 / h);
  const IntegrationResult result =
      Integrate(MakeMultibodyOde(model), Eigen::Vector2d(theta0, 0.0), times,
                TightCvodeOptions(method));
  EXPECT_TRUE(result.ok()) << result.message;
  std::vector<double> crossings;
  for (size_t k = 0; k + 1 < result.times.size(); ++k) {
    const double t0 = result.times[k];
    const double dt = result.times[k + 1] - t0;
    const double p0 = result.states[k][0], m0 = result.states[k][1] * dt;
    const double p1 = result.states[k + 1][0],
                 m1 = result.states[k + 1][1] * dt;
    if ((p0 < 0.0) == (p1 < 0.0)) continue;
    // Hermite basis on s in [0, 1]; bisection on the sign change.
    auto theta = [&](double s) {
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
             (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    };
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((theta(mid) < 0.0) == (p0 < 0.0)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    crossings.push_back(t0 + 0.5 * (lo + hi) * dt);
  }
  EXPECT_GE(crossings.size(), 6u);
  if (crossings.size() < 2) return std::nan("");
  // Consecutive crossings are half a period apart.
  return 2.0 * (crossings.back() - crossings.front()) /
         static_cast<double>(crossings.size() - 1);
}

std::string Scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", value);
  return text;
}

class PeriodTest : public ::testing::TestWithParam<CvodeOptions::Method> {};

// Point mass on a massless rod, large amplitude. Reference: the exact period
// T = 4 sqrt(L/g) K(k), k = sin(theta0/2), with K the complete elliptic
// integral of the first kind (Landau and Lifshitz, "Mechanics", 3rd ed.,
// section 11, problem 1), K from boost::math::ellint_1.
TEST_P(PeriodTest, PointMassPendulumLargeAmplitude) {
  const double length = 0.8;  // m
  const double theta0 = 2.5;  // rad, about 143 degrees
  const double exact = 4.0 * std::sqrt(length / kGravity) *
                       boost::math::ellint_1(std::sin(theta0 / 2.0));
  const double period =
      MeasuredPeriod(PivotedBody(1.3, 0.0, length), theta0, exact, GetParam());
  const double error = std::abs(period - exact) / exact;
  RecordProperty("relative_period_error", Scientific(error));
  EXPECT_LE(error, 1e-7) << "period " << period << " s, exact " << exact;
  // Far from the small-angle period: the amplitude matters here.
  EXPECT_GT(exact, 1.5 * 2.0 * M_PI * std::sqrt(length / kGravity));
}

// Uniform rod (m, L) on a pivot at one end, small amplitude. Reference: the
// physical pendulum T0 = 2 pi sqrt(I_pivot / (m g l_c)) with
// I_pivot = m L^2 / 3, l_c = L / 2, and its amplitude series
// T = T0 (1 + theta0^2 / 16 + 11 theta0^4 / 3072 + ...) (Landau and
// Lifshitz, ibid.).
TEST_P(PeriodTest, CompoundPendulumSmallAmplitude) {
  const double mass = 1.0, rod = 1.0;  // kg, m
  const double theta0 = 0.05;          // rad
  const double i_pivot = mass * rod * rod / 3.0;
  const double t0 =
      2.0 * M_PI * std::sqrt(i_pivot / (mass * kGravity * rod / 2.0));
  const double period =
      MeasuredPeriod(PivotedBody(mass, mass * rod * rod / 12.0, rod / 2.0),
                     theta0, t0, GetParam());
  const double correction = theta0 * theta0 / 16.0;
  // Within the amplitude correction of the small-angle period...
  EXPECT_LE(std::abs(period / t0 - 1.0), 1.05 * correction);
  // ...and the correction itself is right to the next order.
  const double error = std::abs(period / (t0 * (1.0 + correction)) - 1.0);
  RecordProperty("relative_error_vs_corrected_small_angle", Scientific(error));
  EXPECT_LE(error, 2.0 * 11.0 / 3072.0 * std::pow(theta0, 4) + 1e-8);
  // With the theta0^4 term the series is exact to O(theta0^6) ~ 4e-12.
  const double series =
      t0 * (1.0 + correction + 11.0 / 3072.0 * std::pow(theta0, 4));
  RecordProperty("relative_error_vs_series_to_theta0^4",
                 Scientific(std::abs(period / series - 1.0)));
  EXPECT_LE(std::abs(period / series - 1.0), 1e-8);
}

// The same rod at large amplitude is a point pendulum of equivalent length
// I_pivot / (m l_c) = 2 L / 3 (Landau and Lifshitz, ibid.).
TEST_P(PeriodTest, CompoundPendulumLargeAmplitude) {
  const double theta0 = 2.0;  // rad
  const double equivalent = 2.0 / 3.0;
  const double exact = 4.0 * std::sqrt(equivalent / kGravity) *
                       boost::math::ellint_1(std::sin(theta0 / 2.0));
  const double period = MeasuredPeriod(PivotedBody(1.0, 1.0 / 12.0, 0.5),
                                       theta0, exact, GetParam());
  RecordProperty("relative_period_error",
                 Scientific(std::abs(period - exact) / exact));
  EXPECT_LE(std::abs(period - exact) / exact, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(
    Methods, PeriodTest,
    ::testing::Values(CvodeOptions::kBdf, CvodeOptions::kAdams),
    [](const ::testing::TestParamInfo<CvodeOptions::Method>& param_info) {
      return std::string(param_info.param == CvodeOptions::kBdf ? "Bdf"
                                                                : "Adams");
    });

// A single floating body in free flight. Reference: Newton's laws for the
// centre of mass under uniform gravity, x(t) = x0 + vx t,
// y(t) = y0 + vy t - g t^2 / 2, and theta(t) = theta0 + omega t (no torque).
std::shared_ptr<const MultibodyModel> FloatingBody(const Eigen::Vector2d& com) {
  ModelSpec spec;
  spec.name = "floating_body";
  spec.source = "<test>";
  spec.gravity = kGravity;
  spec.bodies.push_back(Body("body", "world", JointType::kFloating,
                             Eigen::Vector2d::Zero(), 2.0, 0.3, com));
  return std::make_shared<const MultibodyModel>(spec);
}

TEST(FreeFlightTest, CentreOfMassIsBallistic) {
  const Eigen::Vector3d q0(0.1, 1.0, 0.2);   // m, m, rad
  const Eigen::Vector3d qd0(0.7, 3.0, 1.5);  // m/s, m/s, rad/s
  const std::vector<double> times = UniformOutputTimes(0.0, 2.0, 20.0);
  // CoM at the frame origin, then off it (the coordinates then describe the
  // frame origin, which is not ballistic, and the CoM is).
  for (const Eigen::Vector2d& com :
       {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.25, -0.1)}) {
    for (const auto method : {CvodeOptions::kBdf, CvodeOptions::kAdams}) {
      const auto model = FloatingBody(com);
      const IntegrationResult result =
          Integrate(MakeMultibodyOde(model), MultibodyState(q0, qd0), times,
                    TightCvodeOptions(method));
      ASSERT_TRUE(result.ok()) << result.message;
      // Initial CoM position and velocity: p = o + R(theta) c,
      // v = o_dot + omega z x (R(theta) c).
      const Eigen::Vector2d r = Eigen::Rotation2Dd(q0[2]) * com;
      const Eigen::Vector2d p0 = q0.head<2>() + r;
      const Eigen::Vector2d v0 =
          qd0.head<2>() + qd0[2] * Eigen::Vector2d(-r.y(), r.x());
      double worst = 0.0;
      for (size_t k = 0; k < times.size(); ++k) {
        const double t = times[k];
        const Eigen::VectorXd q = result.states[k].head(3);
        const Eigen::Vector2d p = CenterOfMass<double>(*model, q);
        const Eigen::Vector2d exact(p0.x() + v0.x() * t,
                                    p0.y() + v0.y() * t - kGravity * t * t / 2);
        worst = std::max(worst, (p - exact).cwiseAbs().maxCoeff());
        worst = std::max(worst, std::abs(q[2] - (q0[2] + qd0[2] * t)));
        worst = std::max(worst, std::abs(result.states[k][5] - qd0[2]));
      }
      RecordProperty(std::string("max_error_") +
                         (com.isZero() ? "com_at_origin" : "com_offset") +
                         (method == CvodeOptions::kBdf ? "_bdf" : "_adams"),
                     Scientific(worst));
      EXPECT_LE(worst, 1e-8);
      // The body really fell: y dropped by metres over 2 s.
      EXPECT_LT(result.states.back()[1], q0[1] - 10.0);
    }
  }
}

}  // namespace
}  // namespace workbench::integrators
