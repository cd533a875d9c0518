// CVODE wrapper: accuracy against closed-form solutions, failure reporting,
// option checks, Jacobian paths and thread safety.

#include "workbench/integrators/cvode_integrator.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace workbench::integrators {
namespace {

constexpr double kRtol = 1e-8;
constexpr double kAtol = 1e-10;
// Allowed global error in units of the local tolerance rtol |x| + atol. The
// global error of a variable-step method at tolerance tol is a modest
// multiple of tol over a few time constants or periods.
constexpr double kToleranceMultiple = 50.0;

std::vector<double> Linspace(double t0, double t1, int intervals) {
  std::vector<double> t;
  for (int k = 0; k <= intervals; ++k) {
    t.push_back(t0 + (t1 - t0) * k / intervals);
  }
  return t;
}

CvodeOptions Options(CvodeOptions::Method method,
                     CvodeOptions::Iteration iteration) {
  CvodeOptions options;
  options.method = method;
  options.iteration = iteration;
  options.rtol = kRtol;
  options.atol = kAtol;
  return options;
}

struct MethodCase {
  const char* name;
  CvodeOptions::Method method;
  CvodeOptions::Iteration iteration;
};

class ClosedFormTest : public ::testing::TestWithParam<MethodCase> {};

// x' = -lambda x (component-wise rates), reference x(t) = x0 exp(-lambda t).
TEST_P(ClosedFormTest, ExponentialDecay) {
  const Eigen::Vector3d rate(0.5, 2.0, 7.0);  // 1/s
  OdeSystem system;
  system.size = 3;
  system.rhs = [&](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    *xdot = -rate.cwiseProduct(x);
  };
  const Eigen::Vector3d x0(1.0, -2.0, 3.0);
  const std::vector<double> times = Linspace(0.0, 3.0, 30);
  const IntegrationResult result = Integrate(
      system, x0, times, Options(GetParam().method, GetParam().iteration));
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_EQ(result.times.size(), times.size());
  double worst = 0.0;
  for (size_t k = 0; k < times.size(); ++k) {
    EXPECT_EQ(result.times[k], times[k]);
    for (int i = 0; i < 3; ++i) {
      const double exact = x0[i] * std::exp(-rate[i] * times[k]);
      const double scale = kRtol * std::abs(exact) + kAtol;
      worst = std::max(worst, std::abs(result.states[k][i] - exact) / scale);
    }
  }
  RecordProperty("worst_error_in_tolerances", std::to_string(worst));
  EXPECT_LE(worst, kToleranceMultiple);
  EXPECT_GT(result.steps, 0);
  EXPECT_GE(result.rhs_evaluations, result.steps);
}

// x'' = -w^2 x, x(0) = 1, x'(0) = 0: x = cos(w t), x' = -w sin(w t), over
// three periods.
TEST_P(ClosedFormTest, HarmonicOscillator) {
  const double w = 3.0;  // rad/s
  OdeSystem system;
  system.size = 2;
  system.rhs = [w](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    (*xdot)[0] = x[1];
    (*xdot)[1] = -w * w * x[0];
  };
  const std::vector<double> times = Linspace(0.0, 3 * 2 * M_PI / w, 60);
  const IntegrationResult result =
      Integrate(system, Eigen::Vector2d(1.0, 0.0), times,
                Options(GetParam().method, GetParam().iteration));
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_EQ(result.states.size(), times.size());
  double worst = 0.0;  // in units of rtol * amplitude + atol
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    worst = std::max(worst, std::abs(result.states[k][0] - std::cos(w * t)) /
                                (kRtol * 1.0 + kAtol));
    worst =
        std::max(worst, std::abs(result.states[k][1] + w * std::sin(w * t)) /
                            (kRtol * w + kAtol));
  }
  RecordProperty("worst_error_in_tolerances", std::to_string(worst));
  EXPECT_LE(worst, kToleranceMultiple);
  // The answer is not trivially exact: a looser tolerance is visibly worse.
  CvodeOptions loose = Options(GetParam().method, GetParam().iteration);
  loose.rtol = 1e-4;
  const IntegrationResult coarse =
      Integrate(system, Eigen::Vector2d(1.0, 0.0), times, loose);
  ASSERT_TRUE(coarse.ok()) << coarse.message;
  EXPECT_GT(std::abs(coarse.states.back()[0] - 1.0), 1e-7);
  EXPECT_LT(coarse.steps, result.steps);
}

INSTANTIATE_TEST_SUITE_P(
    Methods, ClosedFormTest,
    ::testing::Values(
        MethodCase{"BdfNewton", CvodeOptions::kBdf, CvodeOptions::kNewton},
        MethodCase{"AdamsNewton", CvodeOptions::kAdams, CvodeOptions::kNewton},
        MethodCase{"AdamsFixedPoint", CvodeOptions::kAdams,
                   CvodeOptions::kFixedPoint}),
    [](const ::testing::TestParamInfo<MethodCase>& param_info) {
      return std::string(param_info.param.name);
    });

OdeSystem Decay() {
  OdeSystem system;
  system.size = 1;
  system.rhs = [](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    (*xdot)[0] = -x[0];
  };
  return system;
}

TEST(CvodeIntegratorTest, NanRightHandSideFailsCleanly) {
  OdeSystem system;
  system.size = 2;
  system.rhs = [](double, const Eigen::VectorXd&, Eigen::VectorXd* xdot) {
    xdot->setConstant(std::numeric_limits<double>::quiet_NaN());
  };
  const IntegrationResult result =
      Integrate(system, Eigen::Vector2d(1.0, 2.0), Linspace(0, 1, 10), {});
  EXPECT_EQ(result.status, IntegrationResult::kRhsFailure);
  EXPECT_NE(result.message.find("CV_"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("nan"), std::string::npos) << result.message;
  ASSERT_EQ(result.times.size(), 1u);  // only the initial state
  EXPECT_EQ(result.states[0], Eigen::Vector2d(1.0, 2.0));
}

TEST(CvodeIntegratorTest, LateNanKeepsEarlierOutputs) {
  // Finite until t = 0.5 s, then NaN in one component.
  OdeSystem system = Decay();
  system.rhs = [](double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    (*xdot)[0] = t < 0.5 ? -x[0] : std::nan("");
  };
  for (const bool with_jacobian : {false, true}) {
    if (with_jacobian) {
      system.jacobian = [](double, const Eigen::VectorXd&,
                           Eigen::MatrixXd* jac) { (*jac)(0, 0) = -1.0; };
    }
    const IntegrationResult result =
        Integrate(system, Eigen::VectorXd::Ones(1), Linspace(0, 1, 10), {});
    EXPECT_EQ(result.status, IntegrationResult::kRhsFailure);
    EXPECT_NE(result.message.find("CV_"), std::string::npos);
    ASSERT_GE(result.times.size(), 4u);  // 0, 0.1, 0.2, 0.3 at least
    EXPECT_LE(result.times.back(), 0.5);
    EXPECT_NEAR(result.states[3][0], std::exp(-0.3), 1e-6);
  }
}

TEST(CvodeIntegratorTest, ThrowingRightHandSideFailsCleanly) {
  OdeSystem system = Decay();
  system.rhs = [](double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    if (t > 0.25) throw std::runtime_error("model exploded");
    (*xdot)[0] = -x[0];
  };
  const IntegrationResult result =
      Integrate(system, Eigen::VectorXd::Ones(1), Linspace(0, 1, 4), {});
  EXPECT_EQ(result.status, IntegrationResult::kRhsFailure);
  EXPECT_NE(result.message.find("model exploded"), std::string::npos)
      << result.message;
  ASSERT_GE(result.times.size(), 1u);
  EXPECT_LE(result.times.back(), 0.25);
}

TEST(CvodeIntegratorTest, NanJacobianFailsCleanly) {
  OdeSystem system = Decay();
  system.jacobian = [](double, const Eigen::VectorXd&, Eigen::MatrixXd* jac) {
    (*jac)(0, 0) = std::nan("");
  };
  const IntegrationResult result =
      Integrate(system, Eigen::VectorXd::Ones(1), Linspace(0, 1, 10), {});
  EXPECT_EQ(result.status, IntegrationResult::kRhsFailure);
  EXPECT_NE(result.message.find("CV_"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("Jacobian"), std::string::npos)
      << result.message;
}

TEST(CvodeIntegratorTest, TooMuchWorkIsReported) {
  CvodeOptions options;
  options.max_steps = 5;
  OdeSystem system;
  system.size = 2;
  system.rhs = [](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    (*xdot)[0] = x[1];
    (*xdot)[1] = -100.0 * x[0];
  };
  const IntegrationResult result =
      Integrate(system, Eigen::Vector2d(1.0, 0.0), {0.0, 10.0}, options);
  EXPECT_EQ(result.status, IntegrationResult::kTooMuchWork);
  EXPECT_NE(result.message.find("CV_TOO_MUCH_WORK"), std::string::npos)
      << result.message;
  EXPECT_EQ(result.times.size(), 1u);
  EXPECT_GT(result.reached_time, 0.0);
  EXPECT_LT(result.reached_time, 10.0);
  EXPECT_EQ(result.steps, 5);
}

TEST(CvodeIntegratorTest, InvalidOptionsAreRejected) {
  std::string why;
  EXPECT_TRUE(CvodeOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(why.empty());
  struct Case {
    const char* option;
    CvodeOptions options;
  };
  std::vector<Case> cases;
  auto with = [](auto change) {
    CvodeOptions o;
    change(&o);
    return o;
  };
  cases.push_back({"rtol", with([](CvodeOptions* o) { o->rtol = 0.0; })});
  cases.push_back({"rtol", with([](CvodeOptions* o) { o->rtol = -1e-6; })});
  cases.push_back(
      {"rtol", with([](CvodeOptions* o) { o->rtol = std::nan(""); })});
  cases.push_back({"atol", with([](CvodeOptions* o) { o->atol = 0.0; })});
  cases.push_back({"atol", with([](CvodeOptions* o) { o->atol = INFINITY; })});
  cases.push_back(
      {"max_step", with([](CvodeOptions* o) { o->max_step = -1.0; })});
  cases.push_back(
      {"max_steps", with([](CvodeOptions* o) { o->max_steps = 0; })});
  cases.push_back({"method", with([](CvodeOptions* o) {
                     o->method = static_cast<CvodeOptions::Method>(7);
                   })});
  for (const Case& c : cases) {
    EXPECT_FALSE(c.options.IsValid(&why)) << c.option;
    EXPECT_EQ(why.rfind(c.option, 0), 0u) << why;
    const IntegrationResult result =
        Integrate(Decay(), Eigen::VectorXd::Ones(1), {0.0, 1.0}, c.options);
    EXPECT_EQ(result.status, IntegrationResult::kInvalidInput);
    EXPECT_EQ(result.message, why);
    EXPECT_TRUE(result.times.empty());
  }
}

TEST(CvodeIntegratorTest, InvalidProblemsAreRejected) {
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  EXPECT_EQ(Integrate(Decay(), one, {0.0, 1.0, 1.0}, {}).status,
            IntegrationResult::kInvalidInput);
  EXPECT_EQ(Integrate(Decay(), one, {1.0, 0.0}, {}).status,
            IntegrationResult::kInvalidInput);
  EXPECT_EQ(Integrate(Decay(), one, {}, {}).status,
            IntegrationResult::kInvalidInput);
  EXPECT_EQ(Integrate(Decay(), one, {0.0, std::nan("")}, {}).status,
            IntegrationResult::kInvalidInput);
  EXPECT_EQ(Integrate(Decay(), Eigen::VectorXd::Ones(2), {0.0, 1.0}, {}).status,
            IntegrationResult::kInvalidInput);
  EXPECT_EQ(
      Integrate(Decay(), Eigen::VectorXd::Constant(1, INFINITY), {0.0, 1.0}, {})
          .status,
      IntegrationResult::kInvalidInput);
  OdeSystem no_rhs;
  no_rhs.size = 1;
  EXPECT_EQ(Integrate(no_rhs, one, {0.0, 1.0}, {}).status,
            IntegrationResult::kInvalidInput);
  // A single output time is the initial state.
  const IntegrationResult only_start = Integrate(Decay(), one, {2.0}, {});
  ASSERT_TRUE(only_start.ok());
  EXPECT_EQ(only_start.times, std::vector<double>{2.0});
  EXPECT_EQ(only_start.states[0], one);
}

// Never steps past the last output time (CVodeSetStopTime): f is undefined
// beyond it here.
TEST(CvodeIntegratorTest, StopsAtTheLastOutputTime) {
  OdeSystem system = Decay();
  double latest = -1.0;
  system.rhs = [&latest](double t, const Eigen::VectorXd& x,
                         Eigen::VectorXd* xdot) {
    latest = std::max(latest, t);
    if (t > 1.0) throw std::runtime_error("evaluated past the end");
    (*xdot)[0] = -x[0];
  };
  const IntegrationResult result =
      Integrate(system, Eigen::VectorXd::Ones(1), {0.0, 0.3, 1.0}, {});
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_LE(latest, 1.0);
  EXPECT_EQ(result.times.back(), 1.0);
  EXPECT_NEAR(result.states.back()[0], std::exp(-1.0), 1e-7);
}

// A stiff linear system x' = A x, eigenvalues -1 and -1000 1/s. Reference:
// x(t) = V exp(D t) V^-1 x0 from the eigen-decomposition A = V D V^-1.
TEST(CvodeIntegratorTest, UserAndDifferenceQuotientJacobiansAgree) {
  Eigen::Matrix2d a;
  a << -500.5, 499.5, 499.5, -500.5;  // eigenvalues -1, -1000
  OdeSystem system;
  system.size = 2;
  system.rhs = [a](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    *xdot = a * x;
  };
  const Eigen::Vector2d x0(1.0, 0.0);
  const std::vector<double> times = Linspace(0.0, 2.0, 20);
  CvodeOptions options;  // BDF + Newton
  const IntegrationResult dq = Integrate(system, x0, times, options);
  long user_calls = 0;
  system.jacobian = [a, &user_calls](double, const Eigen::VectorXd&,
                                     Eigen::MatrixXd* jac) {
    ++user_calls;
    *jac = a;
  };
  const IntegrationResult user = Integrate(system, x0, times, options);
  ASSERT_TRUE(dq.ok()) << dq.message;
  ASSERT_TRUE(user.ok()) << user.message;
  EXPECT_GT(user_calls, 0);
  EXPECT_EQ(user.jacobian_evaluations, user_calls);
  EXPECT_GT(dq.jacobian_evaluations, 0);

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(a);
  const Eigen::Matrix2d v = eigen.eigenvectors();
  for (size_t k = 0; k < times.size(); ++k) {
    const Eigen::Vector2d exact =
        v *
        (eigen.eigenvalues() * times[k]).array().exp().matrix().asDiagonal() *
        v.transpose() * x0;
    for (int i = 0; i < 2; ++i) {
      const double scale = options.rtol * std::abs(exact[i]) + options.atol;
      EXPECT_LE(std::abs(user.states[k][i] - exact[i]),
                kToleranceMultiple * scale)
          << "t = " << times[k];
      EXPECT_LE(std::abs(dq.states[k][i] - exact[i]),
                kToleranceMultiple * scale)
          << "t = " << times[k];
      // Each within the bound of the exact solution, so within twice it of
      // each other.
      EXPECT_LE(std::abs(user.states[k][i] - dq.states[k][i]),
                2.0 * kToleranceMultiple * scale);
    }
  }
}

// Independent integrations on several threads give the serial answer bit
// for bit (no shared state between calls).
TEST(CvodeIntegratorTest, ConcurrentCallsAreIndependent) {
  auto system_for = [](double w) {
    OdeSystem system;
    system.size = 2;
    system.rhs = [w](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
      (*xdot)[0] = x[1];
      (*xdot)[1] = -w * w * std::sin(x[0]);
    };
    return system;
  };
  const std::vector<double> times = Linspace(0.0, 5.0, 50);
  constexpr int kThreads = 4;
  std::vector<IntegrationResult> serial(kThreads);
  for (int i = 0; i < kThreads; ++i) {
    serial[i] =
        Integrate(system_for(1.0 + i), Eigen::Vector2d(1.0, 0.0), times, {});
  }
  std::vector<IntegrationResult> parallel(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      parallel[i] =
          Integrate(system_for(1.0 + i), Eigen::Vector2d(1.0, 0.0), times, {});
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i) {
    ASSERT_TRUE(parallel[i].ok()) << parallel[i].message;
    EXPECT_EQ(parallel[i].steps, serial[i].steps);
    for (size_t k = 0; k < times.size(); ++k) {
      EXPECT_EQ(parallel[i].states[k], serial[i].states[k]);
    }
  }
  EXPECT_NE(serial[0].states.back(), serial[1].states.back());
}

TEST(CvodeIntegratorTest, UniformOutputTimes) {
  const std::vector<double> t = UniformOutputTimes(0.0, 2.0, 100.0);
  ASSERT_EQ(t.size(), 201u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 2.0);
  EXPECT_DOUBLE_EQ(t[57], 0.57);
  EXPECT_EQ(UniformOutputTimes(0.0, 1.0, 3.0),
            (std::vector<double>{0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}));
  const std::vector<double> odd = UniformOutputTimes(1.0, 1.05, 10.0);
  ASSERT_EQ(odd.size(), 12u);  // 1.0, 1.1, ..., 2.0, then 2.05
  EXPECT_DOUBLE_EQ(odd[10], 2.0);
  EXPECT_EQ(odd.back(), 1.0 + 1.05);
  EXPECT_THROW(UniformOutputTimes(0.0, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(UniformOutputTimes(0.0, 1.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace workbench::integrators
