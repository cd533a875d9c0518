// The compliant floor (integrators/compliant_ground.h). References: the
// static penetration m g / k and the Coulomb sliding deceleration mu g
// (closed forms), eq. (2) of the header evaluated by hand for the friction
// law, central finite differences of the double right-hand side for the
// Jacobian (no code shared with the Jet evaluation), and the mechanical
// energy T + V + elastic energy, which damping and friction can only lower.

#include "workbench/integrators/compliant_ground.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "tests/support/test_models.h"
#include "workbench/integrators/multibody_ode.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {
namespace {

using workbench::testing::Body;
using workbench::testing::CentralDifferenceJacobian;
using workbench::testing::RandomVector;
using workbench::testing::RelativeDifference;

constexpr double kGravity = 9.81;  // m/s^2

std::string Scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", value);
  return text;
}

// A floating block of `mass` kg with contact points in its body frame (m).
std::shared_ptr<const MultibodyModel> Block(
    double mass, const std::vector<Eigen::Vector2d>& points, double mu) {
  ModelSpec spec;
  spec.name = "block";
  spec.source = "<test:block>";
  spec.gravity = kGravity;
  spec.friction = mu;
  spec.bodies.push_back(Body("block", "world", JointType::kFloating,
                             Eigen::Vector2d::Zero(), mass, 0.1 * mass,
                             Eigen::Vector2d::Zero()));
  for (size_t i = 0; i < points.size(); ++i) {
    ContactPointSpec contact;
    // Appended, not "p" + std::to_string(i): GCC 12 -O3 reports a false
    // -Wrestrict overlap in operator+(const char*, string&&).
    contact.name = "p";
    contact.name += std::to_string(i);
    contact.body = "block";
    contact.position = points[i];
    spec.contacts.push_back(contact);
  }
  return std::make_shared<const MultibodyModel>(spec);
}

CvodeOptions StiffOptions() {
  CvodeOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-11;
  options.max_step = 1e-3;
  return options;
}

TEST(CompliantGroundTest, DroppedBlockRestsAtTheStaticPenetration) {
  const double mass = 10.0;  // kg
  const auto model = Block(mass, {Eigen::Vector2d::Zero()}, 1.0);
  CompliantGroundOptions ground;
  ground.stiffness = 1e4;               // N/m
  ground.damping = 200.0;               // N s/m: damping ratio 0.32
  ground.penetration_smoothing = 1e-5;  // m: bias w^2 / delta = 1e-8 m
  ground.force_smoothing = 1e-2;        // N: bias w_f^2 / (k m g) = 1e-10 m
  const OdeSystem system = MakeCompliantGroundOde(model, ground);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  x0[1] = 0.1;  // m, dropped from 10 cm
  const IntegrationResult result =
      Integrate(system, x0, {0.0, 4.0}, StiffOptions());
  ASSERT_TRUE(result.ok()) << result.message;
  const double expected = mass * kGravity / ground.stiffness;  // m
  const double penetration = -result.states.back()[1];
  // P_d(delta) = m g / k puts delta above m g / k by w^2 / delta = 1.0e-8 m.
  EXPECT_NEAR(penetration, expected, 2e-8) << "closed form m g / k";
  EXPECT_NEAR(result.states.back()[4], 0.0, 1e-6) << "at rest, m/s";
  RecordProperty("static_penetration_error_m",
                 Scientific(penetration - expected));
}

TEST(CompliantGroundTest, FrictionOpposesSlipAndSaturatesAtMuTimesNormal) {
  const double mu = 0.7;
  const auto model = Block(5.0, {Eigen::Vector2d::Zero()}, mu);
  CompliantGroundOptions ground;
  const double delta = 3e-3;       // m
  const double delta_rate = 0.02;  // m/s, compressing
  const double w = ground.penetration_smoothing;
  const double spring =
      ground.stiffness * delta * delta * delta / (delta * delta + w * w);
  const double damper =
      ground.damping * delta * delta / (delta * delta + w * w) * delta_rate;
  const double f = spring + damper;
  const double wf = ground.force_smoothing;
  const double normal = f * f * f / (f * f + wf * wf);  // eq. (1), N
  for (double slip : {-3.0, -0.05, -1e-3, 0.0, 1e-3, 0.05, 3.0}) {
    Eigen::VectorXd q(3), qd(3);
    q << 0.4, -delta, 0.0;
    qd << slip, -delta_rate, 0.0;
    const Eigen::VectorXd lambda =
        CompliantContactForces<double>(*model, q, qd, ground);
    ASSERT_EQ(lambda.size(), 2);
    EXPECT_NEAR(lambda[0], normal, 1e-9 * normal) << "slip " << slip;
    const double vs = ground.friction_smoothing;
    const double expected =
        -mu * normal * slip / std::sqrt(slip * slip + vs * vs);
    EXPECT_NEAR(lambda[1], expected, 1e-9 * normal) << "slip " << slip;
    EXPECT_LE(lambda[1] * slip, 0.0) << "friction opposes slip " << slip;
    EXPECT_LE(std::abs(lambda[1]), mu * lambda[0]) << "slip " << slip;
    if (std::abs(slip) >= 100 * vs) {
      EXPECT_GT(std::abs(lambda[1]), 0.9999 * mu * lambda[0]) << slip;
    }
  }
  // Above the floor: no force at all.
  Eigen::VectorXd q(3), qd(3);
  q << 0.0, 1e-6, 0.0;
  qd << 1.0, -1.0, 0.0;
  EXPECT_EQ(CompliantContactForces<double>(*model, q, qd, ground),
            Eigen::VectorXd::Zero(2));
}

TEST(CompliantGroundTest, SlidingBlockDeceleratesAtMuG) {
  const double mu = 0.5, mass = 8.0, v0 = 2.0;  // -, kg, m/s
  const auto model = Block(
      mass, {Eigen::Vector2d(-0.2, -0.1), Eigen::Vector2d(0.2, -0.1)}, mu);
  CompliantGroundOptions ground;
  ground.friction_smoothing = 1e-3;  // m/s
  const OdeSystem system = MakeCompliantGroundOde(model, ground);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  // Resting on both corners: each carries m g / 2.
  x0[1] = 0.1 - mass * kGravity / (2 * ground.stiffness);
  x0[3] = v0;
  const double t = 0.25;  // s, before it stops at v0 / (mu g) = 0.41 s
  const IntegrationResult result =
      Integrate(system, x0, {0.0, t}, StiffOptions());
  ASSERT_TRUE(result.ok()) << result.message;
  const double v_expected = v0 - mu * kGravity * t;
  const double x_expected = v0 * t - 0.5 * mu * kGravity * t * t;
  // From the static penetration the normal forces sum to about m g (the
  // friction moment only shifts load between the corners, a small pitch
  // transient); the regularization v_s leaves
  // mu g (1 - v / sqrt(v^2 + v_s^2)) < 1e-6 m/s^2.
  EXPECT_NEAR(result.states.back()[3], v_expected, 1e-5) << "closed form";
  EXPECT_NEAR(result.states.back()[0], x_expected, 5e-5) << "closed form";
  RecordProperty("velocity_error_m_per_s",
                 Scientific(result.states.back()[3] - v_expected));
  RecordProperty("position_error_m",
                 Scientific(result.states.back()[0] - x_expected));
}

TEST(CompliantGroundTest, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  const auto walker = LoadModel("walker");
  const auto block = Block(
      3.0, {Eigen::Vector2d(-0.2, -0.1), Eigen::Vector2d(0.2, -0.1)}, 0.8);
  double worst = 0.0;
  for (const auto& model : {walker, block}) {
    const int n = model->dof();
    // A constant torque: the Jacobian treats the control law as constant.
    const Eigen::VectorXd u = RandomVector(model->actuated_count(), 20.0, &rng);
    const OdeSystem system = MakeCompliantGroundOde(
        model, CompliantGroundOptions(),
        [u](double, const Eigen::VectorXd&) { return u; });
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd q = model->poses().empty() ? Eigen::VectorXd::Zero(n)
                                                 : model->poses()[0].q;
      if (model == block) q[1] = 0.1;
      // Lower the body so that some points penetrate by millimetres.
      q[1] -= 2e-3 + 3e-3 * trial / 4.0;
      q.tail(n - 2) += RandomVector(n - 2, 0.02, &rng);
      const Eigen::VectorXd qd = RandomVector(n, 0.3, &rng);
      const Eigen::VectorXd x = MultibodyState(q, qd);
      const Eigen::VectorXd lambda = CompliantContactForces<double>(
          *model, q, qd, CompliantGroundOptions());
      ASSERT_GT(lambda.head(model->contact_count()).maxCoeff(), 10.0)
          << model->name() << ": some point must press on the floor";
      Eigen::MatrixXd jac(2 * n, 2 * n);
      system.jacobian(0.0, x, &jac);
      const Eigen::MatrixXd fd = CentralDifferenceJacobian(
          [&system, n](const Eigen::VectorXd& xx) {
            Eigen::VectorXd f(2 * n);
            system.rhs(0.0, xx, &f);
            return f;
          },
          x, 1e-7);
      const double difference = RelativeDifference(jac, fd);
      EXPECT_LT(difference, 1e-6) << model->name() << " trial " << trial;
      worst = std::max(worst, difference);
    }
  }
  RecordProperty("worst_relative_difference", Scientific(worst));
}

// T + V + the elastic energy int_0^delta k P_d(s) ds
//   = k (delta^2 / 2 - w^2 / 2 ln(1 + delta^2 / w^2)) of each point (J).
double MechanicalEnergy(const MultibodyModel& model,
                        const CompliantGroundOptions& ground,
                        const Eigen::VectorXd& x) {
  const int n = model.dof();
  const Eigen::VectorXd q = x.head(n);
  const Energy energy = StateEnergy(model, x);
  const Eigen::VectorXd gap = Gap<double>(model, q);
  const double w2 = ground.penetration_smoothing * ground.penetration_smoothing;
  double elastic = 0.0;
  for (int i = 0; i < gap.size(); ++i) {
    const double d = -gap[i];
    if (d > 0.0) {
      elastic +=
          ground.stiffness * (0.5 * d * d - 0.5 * w2 * std::log1p(d * d / w2));
    }
  }
  return energy.total() + elastic;
}

TEST(CompliantGroundTest, EnergyDecreasesWithDamping) {
  const auto model = Block(
      10.0, {Eigen::Vector2d(-0.3, -0.1), Eigen::Vector2d(0.3, -0.1)}, 0.6);
  Eigen::VectorXd x0(6);
  x0 << 0.0, 0.3, 0.2, 0.5, 0.0, 1.0;  // m, m, rad, m/s, m/s, rad/s
  double lost_low = 0.0, lost_high = 0.0;
  for (double damping : {100.0, 1000.0}) {
    CompliantGroundOptions ground;
    ground.stiffness = 3e4;
    ground.damping = damping;
    const OdeSystem system = MakeCompliantGroundOde(model, ground);
    const std::vector<double> times = UniformOutputTimes(0.0, 1.5, 200.0);
    const IntegrationResult result =
        Integrate(system, x0, times, StiffOptions());
    ASSERT_TRUE(result.ok()) << result.message;
    double previous = MechanicalEnergy(*model, ground, x0);
    const double initial = previous;
    for (size_t k = 1; k < result.states.size(); ++k) {
      const double energy = MechanicalEnergy(*model, ground, result.states[k]);
      // The force smoothing P_f may return up to w_f^2 / f of force to the
      // spring; 1e-3 J per 5 ms bounds what that can add.
      EXPECT_LE(energy, previous + 1e-3)
          << "damping " << damping << " t " << result.times[k];
      previous = energy;
    }
    (damping < 500.0 ? lost_low : lost_high) = initial - previous;
  }
  EXPECT_GT(lost_low, 1.0) << "J";
  EXPECT_GT(lost_high, lost_low) << "J: more damping dissipates more";
}

}  // namespace
}  // namespace workbench::integrators
