// The quadrature of the error integrals and the dynamics error eps / eta
// (integrators/quadrature.h, integrators/collocation_error.h).
//
// References:
//  * Gauss-Legendre with n points is exact for degree 2n - 1 and not for 2n
//    (its error constant is nonzero); integrals of monomials are 1/(k+1).
//  * integral |p| for polynomials with known roots, in closed form.
//  * The block move's optimum p = 3t^2 - 2t^3 m, v = 6t - 6t^2 m/s,
//    a = u = 6 - 12t m/s^2 (tasks/block_move.toml) put into each scheme's
//    points: Hermite-Simpson's cubic and the 2nd-order trapezoid's cubic
//    reproduce it, so eps = 0; the first-order trapezoid's quadratic gives
//    eps_q = 6 h^2 tau (1 - tau) (derived in the test), eta_q = h^3; backward
//    Euler's line with u held at u_k+1 gives eps_v = 0 and an eps_q linear
//    in tau.
//  * A solved pendulum swing-up: eps at every collocated point is the
//    dynamics constraint's residual, zero to the solver's tolerance.

#include "workbench/integrators/collocation_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/support/exact_trajectory.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/quadrature.h"
#include "workbench/model/double_integrator.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench::integrators {
namespace {

using testing::ExactBlockMove;

// Scientific notation for recorded values.
std::string Sci(double value) { return FormatScientific(value, 3); }

// --- Quadrature -----------------------------------------------------------

TEST(GaussLegendreRuleTest, ExactUpToDegreeTwoNMinusOne) {
  for (int n : {1, 2, 3, 5, 8, 13, 20, 64}) {
    const QuadratureRule rule = GaussLegendreRule(n);
    ASSERT_EQ(static_cast<int>(rule.nodes.size()), n);
    for (int k = 0; k <= 2 * n; ++k) {
      double sum = 0.0;
      for (int j = 0; j < n; ++j) {
        sum += rule.weights[j] * std::pow(rule.nodes[j], k);
      }
      const double exact = 1.0 / (k + 1);
      if (k <= 2 * n - 1) {
        EXPECT_NEAR(sum, exact, 1e-14) << "n = " << n << ", degree " << k;
      } else {
        // Degree 2n: the rule's error is nonzero (it is not exact).
        EXPECT_GT(std::abs(sum - exact), 1e-16 * exact) << "n = " << n;
      }
    }
    for (int j = 0; j + 1 < n; ++j) EXPECT_LT(rule.nodes[j], rule.nodes[j + 1]);
  }
  EXPECT_THROW(GaussLegendreRule(0), std::invalid_argument);
  EXPECT_THROW(GaussLegendreRule(65), std::invalid_argument);
}

TEST(IntegrateAbsoluteTest, PolynomialsWithoutSignChange) {
  // (1 + t)^3 on [0, 2]: (3^4 - 1) / 4 = 20, and -t^5 on [0, 1]: 1/6.
  const AbsoluteIntegralResult r = IntegrateAbsolute(
      [](double t) {
        Eigen::VectorXd g(2);
        g << std::pow(1 + t, 3), -std::pow(t, 5);
        return g;
      },
      2, 0.0, 2.0);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.integral[0], 20.0, 1e-13);
  EXPECT_NEAR(r.integral[1], 64.0 / 6.0, 1e-13);
  EXPECT_LE(r.error_estimate.maxCoeff(), 1e-9 * 20.0);
}

TEST(IntegrateAbsoluteTest, SignChangesAreResolved) {
  // p = (t - 0.3)(t - 0.7) on [0, 1], with the antiderivative
  // P(t) = t^3/3 - t^2/2 + 0.21 t:
  //   integral |p| = |P(0.3) - P(0)| + |P(0.7) - P(0.3)| + |P(1) - P(0.7)|.
  auto P = [](double t) { return t * t * t / 3 - t * t / 2 + 0.21 * t; };
  const double exact = std::abs(P(0.3) - P(0.0)) + std::abs(P(0.7) - P(0.3)) +
                       std::abs(P(1.0) - P(0.7));
  // sin(7 pi t) has 6 interior roots on [0, 1]: integral |sin| = 2 / pi.
  const AbsoluteIntegralResult r = IntegrateAbsolute(
      [](double t) {
        Eigen::VectorXd g(2);
        g << (t - 0.3) * (t - 0.7), std::sin(7 * M_PI * t);
        return g;
      },
      2, 0.0, 1.0);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.integral[0], exact, 1e-15);
  EXPECT_NEAR(r.integral[1], 2.0 / M_PI, 1e-14);
  // Without the sign-change scan (one sample), the kinks are left to
  // bisection: still within the bound, at more evaluations.
  AbsoluteIntegralOptions coarse;
  coarse.samples = 1;
  const AbsoluteIntegralResult b = IntegrateAbsolute(
      [](double t) {
        return Eigen::VectorXd::Constant(1, (t - 0.3) * (t - 0.7));
      },
      1, 0.0, 1.0, coarse);
  EXPECT_TRUE(b.converged);
  EXPECT_NEAR(b.integral[0], exact, 1e-9 * exact);
}

TEST(IntegrateAbsoluteTest, ReportsNonFiniteValues) {
  const AbsoluteIntegralResult r = IntegrateAbsolute(
      [](double t) {
        return Eigen::VectorXd::Constant(1, t > 0.5 ? std::nan("") : 1.0);
      },
      1, 0.0, 1.0);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isnan(r.integral[0]));
}

// --- eps and eta on the block move's exact solution ------------------------

double P(double t) { return 3 * t * t - 2 * t * t * t; }
double V(double t) { return 6 * t - 6 * t * t; }
double A(double t) { return 6 - 12 * t; }

TEST(CollocationErrorTest, VanishesWhereTheInterpolantIsExact) {
  const auto model = MakeDoubleIntegrator();
  for (const std::string scheme :
       {"hermite_simpson", "hermite_simpson_compressed", "hermite_simpson_2nd",
        "trapezoidal_2nd"}) {
    const CollocationTrajectory traj = ExactBlockMove(scheme, 10);
    for (const SegmentError& e : ComputeCollocationErrors(*model, traj)) {
      EXPECT_LE(e.eta.maxCoeff(), 1e-15) << scheme << " segment " << e.segment;
      EXPECT_LE(e.max_residual.maxCoeff(), 1e-13) << scheme;
    }
  }
  const CollocationTrajectory radau = ExactBlockMove("radau", 5, 3);
  for (const SegmentError& e : ComputeCollocationErrors(*model, radau)) {
    EXPECT_LE(e.eta.maxCoeff(), 1e-14) << "radau 3, segment " << e.segment;
  }
}

TEST(CollocationErrorTest, TrapezoidClosedForm) {
  // Trapezoid (eq. 4.5.3): q(tau) = q_k + h tau v_k + h tau^2/2 (v_k+1 - v_k),
  // qdot(tau) = v_k + tau (v_k+1 - v_k), v(tau) = v_k + h tau a_k
  // + h tau^2/2 (a_k+1 - a_k). With the exact points, v_k+1 - v_k =
  // h (a_k + a_k+1) / 2 and a_k+1 - a_k = -12 h, so
  //   eps_q = v(tau) - qdot(tau) = 6 h^2 tau (1 - tau) >= 0,  eta_q = h^3;
  //   eps_v = u(tau) - vdot(tau) = 0 (both the same line).
  const auto model = MakeDoubleIntegrator();
  for (int knots : {6, 11, 21}) {
    const double h = 1.0 / (knots - 1);
    const CollocationTrajectory traj = ExactBlockMove("trapezoidal", knots - 1);
    const std::vector<SegmentError> errors =
        ComputeCollocationErrors(*model, traj);
    ASSERT_EQ(static_cast<int>(errors.size()), knots - 1);
    for (const SegmentError& e : errors) {
      EXPECT_NEAR(e.eta[0], h * h * h, 1e-12 * h * h * h);
      EXPECT_LE(e.eta[1], 1e-15);
      // The largest |eps_q| where eps was evaluated: a sampled maximum, at
      // most the true one, 1.5 h^2 at tau = 1/2.
      EXPECT_LE(e.max_residual[0], 1.5 * h * h * (1 + 1e-12));
      EXPECT_GE(e.max_residual[0], 1.5 * h * h * (1 - 1e-3));
      // Relative form: w_q = max over the points (here the knots) of
      // max(|p|, |v|).
      double w = 0.0;
      for (int k = 0; k < knots; ++k) {
        w = std::max({w, std::abs(P(k * h)), std::abs(V(k * h))});
      }
      EXPECT_NEAR(e.relative_eta[0], h * h * h / (1 + w), 1e-15);
      EXPECT_LE(e.eta_error[0], 1e-9 * e.eta[0] + 1e-14);
    }
    const double t = 0.5 * h;  // the middle of segment 0
    const Eigen::VectorXd eps = CollocationResidual(*model, traj, t);
    EXPECT_NEAR(eps[0], 1.5 * h * h, 1e-14);
  }
}

TEST(CollocationErrorTest, BackwardEulerClosedForm) {
  // Backward Euler (B.1.8): x(tau) = x_k + h tau f_k+1, xdot = f_k+1, and
  // u(tau) = u_k+1 (held at the collocated end), so
  //   eps_v = u_k+1 - a_k+1 = 0 on the exact solution,
  //   eps_q = v(tau) - v_k+1 = v_k - v_k+1 + h tau a_k+1, linear in tau;
  // it changes sign inside the segments around t = 0.5 s, where the
  // integral of |eps_q| needs the root.
  const auto model = MakeDoubleIntegrator();
  const int knots = 11;
  const double h = 0.1;
  const CollocationTrajectory traj =
      ExactBlockMove("backward_euler", knots - 1);
  const std::vector<SegmentError> errors =
      ComputeCollocationErrors(*model, traj);
  for (const SegmentError& e : errors) {
    const double t0 = e.t_start, t1 = e.t_end;
    EXPECT_NEAR(e.eta[1], 0.0, 1e-14);
    // integral_0^1 |c0 + c1 tau| h dtau, c0 = v_k - v_k+1, c1 = h a_k+1.
    const double c0 = V(t0) - V(t1), c1 = h * A(t1);
    double exact = 0.0;
    const double root = c1 != 0 ? -c0 / c1 : -1.0;
    if (root > 0 && root < 1) {
      exact = h * (std::abs(c0 * root + c1 * root * root / 2) +
                   std::abs(c0 * (1 - root) + c1 * (1 - root * root) / 2));
    } else {
      exact = h * std::abs(c0 + c1 / 2);
    }
    EXPECT_NEAR(e.eta[0], exact, 1e-14) << "segment " << e.segment;
  }
}

TEST(CollocationErrorTest, UnitsFollowTheRows) {
  const auto model = MakeDoubleIntegrator();
  EXPECT_EQ(ResidualUnits(*model), (std::vector<std::string>{"m/s", "m/s^2"}));
  EXPECT_EQ(EtaUnits(*model), (std::vector<std::string>{"m", "m/s"}));
  EXPECT_EQ(PerSecond("rad"), "rad/s");
  EXPECT_EQ(PerSecond("rad/s"), "rad/s^2");
}

// --- A solved problem: eps at the collocated points ------------------------

struct SchemeCase {
  std::string scheme;
  int degree;
};

class CollocatedResidualTest : public ::testing::TestWithParam<SchemeCase> {};

// Largest |eps| at the points where `trajectory` collocates, each on the
// segment that collocates it.
double ResidualAtCollocatedPoints(const DynamicsModel& model,
                                  const CollocationTrajectory& traj) {
  double worst = 0.0;
  for (int s = 0; s < traj.segment_count(); ++s) {
    const std::vector<CollocationPoint> pts =
        traj.scheme().Points(traj.degrees()[s]);
    const std::vector<int>& ids = traj.segment_points()[s];
    for (size_t i = 0; i < pts.size(); ++i) {
      if (!pts[i].collocated) continue;
      const double t = traj.points()[ids[i]].time;
      worst = std::max(worst, CollocationResidualOnSegment(model, traj, s, t)
                                  .cwiseAbs()
                                  .maxCoeff());
    }
  }
  return worst;
}

TEST_P(CollocatedResidualTest, VanishesToSolverTolerance) {
  const SchemeCase& c = GetParam();
  for (const std::string name : {"block_move", "pendulum_swing_up"}) {
    TaskSpec task = LoadTask(name);
    task.knots = {16};
    task.transcription.scheme = c.scheme;
    task.transcription.degree = c.degree;
    task.ipopt.tolerance = 1e-10;
    const TaskSolution solution = SolveTask(task);
    ASSERT_TRUE(solution.converged) << name;
    const CollocationTrajectory& traj = *solution.trajectory;
    const DynamicsModel& model = *task.model;
    // Ipopt's tolerance on the constraints is 1e-10; the accelerations are
    // O(10 m/s^2 or rad/s^2).
    const double at_points = ResidualAtCollocatedPoints(model, traj);
    EXPECT_LE(at_points, 1e-8) << name;
    RecordProperty("max_eps_at_collocated_points_" + name, Sci(at_points));
    if (name == "block_move") continue;
    // Between the points eps is the scheme's error, far above that; and eta
    // agrees with a brute-force composite rule that ignores the kinks
    // (4000 panels of 4-point Gauss-Legendre per segment: its error from a
    // kink is O(panel^2), below 1e-6 of eta here).
    double between = 0.0;
    const QuadratureRule rule = GaussLegendreRule(4);
    for (const SegmentError& e : ComputeCollocationErrors(model, traj)) {
      between = std::max(between, e.max_residual.maxCoeff());
      EXPECT_TRUE(e.quadrature_converged);
      const int panels = 4000;
      const double width = (e.t_end - e.t_start) / panels;
      Eigen::VectorXd brute = Eigen::VectorXd::Zero(e.eta.size());
      for (int k = 0; k < panels; ++k) {
        for (int j = 0; j < 4; ++j) {
          const double t = e.t_start + width * (k + rule.nodes[j]);
          brute += width * rule.weights[j] *
                   CollocationResidualOnSegment(model, traj, e.segment, t)
                       .cwiseAbs();
        }
      }
      for (int i = 0; i < e.eta.size(); ++i) {
        EXPECT_NEAR(e.eta[i], brute[i], 1e-6 * brute[i] + 1e-15)
            << c.scheme << " segment " << e.segment << " row " << i;
      }
    }
    EXPECT_GT(between, 1e3 * at_points);
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryScheme, CollocatedResidualTest,
    ::testing::Values(SchemeCase{"backward_euler", 1},
                      SchemeCase{"trapezoidal", 1},
                      SchemeCase{"trapezoidal_2nd", 1},
                      SchemeCase{"hermite_simpson", 1},
                      SchemeCase{"hermite_simpson_compressed", 1},
                      SchemeCase{"hermite_simpson_2nd", 1},
                      SchemeCase{"radau", 2}, SchemeCase{"radau", 3}),
    [](const ::testing::TestParamInfo<SchemeCase>& param_info) {
      return param_info.param.scheme + "_" +
             std::to_string(param_info.param.degree);
    });

}  // namespace
}  // namespace workbench::integrators
