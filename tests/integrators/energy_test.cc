// Energy conservation of the passive multibody ODE. Without actuation,
// contact or dissipation the equations of motion (thesis eq. 3.3.1) are
// Lagrangian with a time-independent Lagrangian, so the total energy
// T + V is a first integral (Goldstein, "Classical Mechanics", 3rd ed.,
// section 2.7). The reference is that the energy at t = 0, computed with
// KineticEnergy and PotentialEnergy of multibody_algorithms.h, holds along
// the CVODE solution up to the integration error.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/cvode_options.h"
#include "tests/support/test_models.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/integrators/multibody_ode.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {
namespace {

using workbench::testing::Body;
using workbench::testing::FloatingChainSpec;
using workbench::testing::FloatingPrismaticChainSpec;
using workbench::testing::RodPendulumSpec;
using workbench::testing::TightCvodeOptions;

constexpr double kDuration = 2.0;           // s
constexpr double kMaxRelativeDrift = 1e-6;  // |E(t) - E(0)| / |E(0)|

// A model under test: its spec (gravity set per case) and initial state.
struct Case {
  ModelSpec spec;
  Eigen::VectorXd q0;
  Eigen::VectorXd qd0;
};

Case PendulumCase() {
  Case c;
  c.spec = RodPendulumSpec();
  c.q0 = Eigen::VectorXd::Constant(1, 1.2);   // rad
  c.qd0 = Eigen::VectorXd::Constant(1, 1.5);  // rad/s
  return c;
}

Case DoublePendulumCase() {
  Case c;
  c.spec.name = "double_pendulum";
  c.spec.bodies.push_back(Body("upper", "world", JointType::kRevolute,
                               Eigen::Vector2d::Zero(), 1.0, 0.08,
                               Eigen::Vector2d(0.0, -0.5)));
  c.spec.bodies.push_back(Body("lower", "upper", JointType::kRevolute,
                               Eigen::Vector2d(0.0, -1.0), 1.0, 0.08,
                               Eigen::Vector2d(0.0, -0.5)));
  c.q0 = Eigen::Vector2d(2.0, -1.0);  // rad: a chaotic regime
  c.qd0 = Eigen::Vector2d(0.5, 1.0);  // rad/s
  return c;
}

Case FloatingChainCase() {
  Case c;
  c.spec = FloatingChainSpec();
  c.q0.resize(6);
  c.q0 << 0.1, 2.0, 0.3, 0.5, -0.7, 0.9;  // m, m, rad, rad, rad, rad
  c.qd0.resize(6);
  c.qd0 << 0.5, 1.0, -0.8, 2.0, -1.5, 3.0;  // m/s, m/s, rad/s...
  return c;
}

Case FloatingPrismaticCase() {
  Case c;
  c.spec = FloatingPrismaticChainSpec();
  c.q0.resize(5);
  c.q0 << -0.2, 1.5, 0.4, 0.1, 1.0;  // m, m, rad, m, rad
  c.qd0.resize(5);
  c.qd0 << 1.0, 0.5, 1.2, -0.6, -2.5;  // m/s, m/s, rad/s, m/s, rad/s
  return c;
}

struct Drift {
  double relative = 0.0;  // max_k |E_k - E_0| / |E_0|
  double initial = 0.0;   // J
  double exchange = 0.0;  // J, max_k |T_k - T_0|
  double travel = 0.0;    // max_k of the max-norm of q_k - q_0
  bool ok = false;
  std::string message;
};

Drift MeasureDrift(const ModelSpec& spec, const Eigen::VectorXd& q0,
                   const Eigen::VectorXd& qd0, CvodeOptions options) {
  auto model = std::make_shared<const MultibodyModel>(spec);
  const std::vector<double> times = UniformOutputTimes(0.0, kDuration, 50.0);
  const IntegrationResult result = Integrate(
      MakeMultibodyOde(model), MultibodyState(q0, qd0), times, options);
  Drift drift;
  drift.ok = result.ok() && result.times.size() == times.size();
  drift.message = result.message;
  const int n = model->dof();
  auto energy = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd q = x.head(n);
    const Eigen::VectorXd qd = x.tail(n);
    const double kinetic = KineticEnergy<double>(*model, q, qd);
    return std::make_pair(kinetic,
                          kinetic + PotentialEnergy<double>(*model, q));
  };
  const auto [t0, e0] = energy(result.states.front());
  drift.initial = e0;
  for (const Eigen::VectorXd& x : result.states) {
    const auto [t, e] = energy(x);
    drift.relative = std::max(drift.relative, std::abs(e - e0) / std::abs(e0));
    drift.exchange = std::max(drift.exchange, std::abs(t - t0));
  }
  for (const Eigen::VectorXd& x : result.states) {
    drift.travel =
        std::max(drift.travel,
                 (x - result.states.front()).head(n).cwiseAbs().maxCoeff());
  }
  return drift;
}

struct EnergyParam {
  std::string model;  // a case above, or a shipped model name
  bool gravity;
  CvodeOptions::Method method;
};

void PrintTo(const EnergyParam& param, std::ostream* out) {
  *out << param.model << (param.gravity ? " with" : " without") << " gravity, "
       << (param.method == CvodeOptions::kBdf ? "BDF" : "Adams");
}

// The case for a parameter; false (and a reason) when its file is absent.
bool MakeCase(const EnergyParam& param, Case* c, std::string* why) {
  if (param.model == "rod_pendulum") {
    *c = PendulumCase();
  } else if (param.model == "double_pendulum") {
    *c = DoublePendulumCase();
  } else if (param.model == "floating_chain") {
    *c = FloatingChainCase();
  } else if (param.model == "floating_prismatic_chain") {
    *c = FloatingPrismaticCase();
  } else {
    const std::filesystem::path file = std::filesystem::path(DataDirectory()) /
                                       "workbench" / "models" /
                                       (param.model + ".toml");
    if (!std::filesystem::exists(file)) {
      *why = file.string() + " is absent";
      return false;
    }
    c->spec = LoadModelSpec(file.string());
    const MultibodyModel model(c->spec);
    // The reference pose, set in motion: every coordinate at +-0.5 rad/s
    // or m/s on top of the pose's own velocity.
    c->q0 = model.poses().empty() ? Eigen::VectorXd::Zero(model.dof())
                                  : model.poses().front().q;
    c->qd0 = model.poses().empty() ? Eigen::VectorXd::Zero(model.dof())
                                   : model.poses().front().qd;
    for (int i = 0; i < model.dof(); ++i) c->qd0[i] += i % 2 ? -0.5 : 0.5;
    return true;
  }
  c->spec.source = "<test:" + c->spec.name + ">";
  return true;
}

class EnergyDriftTest : public ::testing::TestWithParam<EnergyParam> {};

TEST_P(EnergyDriftTest, TotalEnergyIsConserved) {
  Case c;
  std::string why;
  if (!MakeCase(GetParam(), &c, &why)) GTEST_SKIP() << why;
  if (!GetParam().gravity) c.spec.gravity = 0.0;
  const Drift drift =
      MeasureDrift(c.spec, c.q0, c.qd0, TightCvodeOptions(GetParam().method));
  ASSERT_TRUE(drift.ok) << drift.message;
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", drift.relative);
  RecordProperty("relative_energy_drift", text);
  // A meaningful denominator and real motion: the test could fail.
  ASSERT_GT(std::abs(drift.initial), 1e-3);
  EXPECT_GT(drift.travel, 0.05);
  if (GetParam().gravity) {
    EXPECT_GT(drift.exchange, 1e-3 * std::abs(drift.initial));
  }
  EXPECT_LE(drift.relative, kMaxRelativeDrift);
}

std::vector<EnergyParam> AllParams() {
  std::vector<EnergyParam> params;
  for (const char* model :
       {"rod_pendulum", "double_pendulum", "floating_chain",
        "floating_prismatic_chain",
        // Shipped models (workbench/models/*.toml).
        "pendulum", "walker", "walker_pin_feet", "monoped"}) {
    for (const bool gravity : {true, false}) {
      for (const auto method : {CvodeOptions::kBdf, CvodeOptions::kAdams}) {
        params.push_back({model, gravity, method});
      }
    }
  }
  return params;
}

INSTANTIATE_TEST_SUITE_P(
    Models, EnergyDriftTest, ::testing::ValuesIn(AllParams()),
    [](const ::testing::TestParamInfo<EnergyParam>& param_info) {
      return param_info.param.model +
             (param_info.param.gravity ? "_gravity" : "_no_gravity") +
             (param_info.param.method == CvodeOptions::kBdf ? "_bdf"
                                                            : "_adams");
    });

// The drift measure responds to the integration error: a loose tolerance
// drifts visibly more than the tight one.
TEST(EnergyToleranceTest, LooseToleranceDriftsMore) {
  Case c = DoublePendulumCase();
  c.spec.source = "<test>";
  CvodeOptions loose;
  loose.rtol = 1e-5;
  loose.atol = 1e-7;
  const Drift coarse = MeasureDrift(c.spec, c.q0, c.qd0, loose);
  const Drift fine =
      MeasureDrift(c.spec, c.q0, c.qd0, TightCvodeOptions(CvodeOptions::kBdf));
  ASSERT_TRUE(coarse.ok && fine.ok);
  EXPECT_GT(coarse.relative, 1e-7);
  EXPECT_GT(coarse.relative, 100.0 * fine.relative);
}

}  // namespace
}  // namespace workbench::integrators
