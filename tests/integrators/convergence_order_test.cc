// Convergence orders of the dynamics error eta (eq. 4.5.8) and of the
// prescribed-force replay drift, fitted as the least-squares slope of
// log(max) against log(h) over five knot counts, asserted within +-0.3 of
// the theory below.
//
// Theory. Inside a segment the scheme's xdot(t) is a polynomial matching
// F(t) = f(x(t), u(t), lambda(t)) at its r collocated points (for the
// position rows of a first-order scheme, F = v(t)). The polynomial
// interpolation error is eps(t) = F^(r)(xi) / r! prod_j (t - t_j) = O(h^r)
// (e.g. Atkinson, "An Introduction to Numerical Analysis", 2nd ed., 1989,
// Theorem 3.2), so eta_k = integral over a segment of length h of |eps| is
// O(h^(r+1)); the absolute value removes the cancellation that makes the
// signed integral (the knot-to-knot local error) O(h^(p+1)):
//   backward Euler:     xdot = F(t_k+1), r = 1               -> eta slope 2
//   trapezoidal:        xdot linear through F_k, F_k+1, r = 2 -> 3
//   trapezoidal_2nd:    vdot = g linear, r = 2 (qdot = v built in: the
//                       position rows vanish)                 -> 3
//   hermite_simpson(_compressed): xdot quadratic through F at 0, 1/2, 1
//                       (the Simpson defect makes xdot(1/2) = F_m), r = 3 -> 4
//   hermite_simpson_2nd: g quadratic, r = 3                   -> 4
//   radau degree d:     xdot of degree d - 1 through F at the d Radau
//                       points, r = d                         -> d + 1
// The replay drift |x_sim - x_plan| is the plan's global error: at the knots
// O(h^p), p = CollocationScheme::order() (backward Euler 1, trapezoid 2,
// Hermite-Simpson 4, Radau 2d - 1 by superconvergence; Hairer and Wanner,
// "Solving ODEs II", §IV.5), between them the state interpolant adds its
// local error ~ eta = O(h^(r+1)), so the maximum falls as h^min(p, r+1):
//   backward Euler 1, trapezoidal(_2nd) 2, Hermite-Simpson (all) 4,
//   Radau d = 2: 3, d = 3: min(5, 4) = 4.
//
// Problems. The block move (tasks/block_move.toml, analytic optimum
// u = 6 - 12t) is represented exactly by Hermite-Simpson and Radau >= 2, and
// for this double integrator any trapezoidal_2nd solution satisfies the
// dynamics exactly between knots (vdot = g and f_v = u are the same line),
// so those schemes have eta at round-off there (asserted); the block move
// measures backward Euler and the trapezoid's position rows. The smooth
// nonlinear pendulum swing-up (tasks/pendulum_swing_up.toml) measures every
// scheme except backward Euler, whose O(1) errors at practical h are
// amplified by the unstable upright equilibrium (for N = 21..81 the drift
// stays at 2-7 rad and its slope at 0.2-0.7: not asymptotic).
//
// Backward Euler and Radau do not collocate knot 0; their control
// interpolants use the collocated points only, so the knot-0 control (fixed
// by a vanishing objective weight alone) does not enter eta or the replay.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/support/log_log_slope.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/collocation_error.h"
#include "workbench/integrators/replay.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench::integrators {
namespace {

using workbench::testing::LogLogSlope;
// Scientific notation for recorded values.
std::string Sci(double value) { return FormatScientific(value, 3); }

struct OrderCase {
  std::string task;
  std::string scheme;
  int degree;
  std::vector<int> knots;
  double eta_slope;         // of max eta over the rows measured
  double drift_slope;       // of max replay drift over all rows
  bool position_rows_only;  // measure q rows (block move trapezoid)
};

void PrintTo(const OrderCase& c, std::ostream* out) {
  *out << c.task << "/" << c.scheme << "(" << c.degree << ")";
}

CollocationTrajectory Solve(const std::string& task_name,
                            const std::string& scheme, int degree, int knots,
                            std::shared_ptr<const DynamicsModel>* model) {
  TaskSpec task = LoadTask(task_name);
  task.knots = {knots};
  task.transcription.scheme = scheme;
  task.transcription.degree = degree;
  // Far below the errors measured (>= 1e-7 here).
  task.ipopt.tolerance = 1e-12;
  task.ipopt.acceptable_tolerance = 1e-10;
  const TaskSolution solution = SolveTask(task);
  EXPECT_TRUE(solution.converged) << scheme << " " << knots;
  *model = task.model;
  return *solution.trajectory;
}

class ConvergenceOrderTest : public ::testing::TestWithParam<OrderCase> {};

TEST_P(ConvergenceOrderTest, SlopesMatchTheory) {
  const OrderCase& c = GetParam();
  std::vector<double> h, eta, drift;
  for (int knots : c.knots) {
    std::shared_ptr<const DynamicsModel> model;
    const CollocationTrajectory traj =
        Solve(c.task, c.scheme, c.degree, knots, &model);
    const int nq = model->position_size();
    const int rows = c.position_rows_only ? nq : model->state_size();
    double max_eta = 0.0;
    for (const SegmentError& e : ComputeCollocationErrors(*model, traj)) {
      ASSERT_TRUE(e.quadrature_converged);
      const double worst = e.eta.head(rows).maxCoeff();
      max_eta = std::max(max_eta, worst);
    }
    ReplayOptions replay;
    replay.cvode.rtol = 1e-12;  // far below the drifts (>= 1e-7 here)
    replay.cvode.atol = 1e-12;
    const ReplayResult full = ReplayPrescribedForces(*model, traj, replay);
    ASSERT_TRUE(full.ok()) << full.message;
    const double max_drift = full.max_drift.maxCoeff();
    h.push_back(traj.end_time() / (knots - 1));
    eta.push_back(max_eta);
    drift.push_back(max_drift);
  }
  const double eta_slope = LogLogSlope(h, eta);
  const double drift_slope = LogLogSlope(h, drift);
  EXPECT_NEAR(eta_slope, c.eta_slope, 0.3);
  EXPECT_NEAR(drift_slope, c.drift_slope, 0.3);
  RecordProperty("eta_slope", Sci(eta_slope));
  RecordProperty("drift_slope", Sci(drift_slope));
  RecordProperty("max_eta_finest", Sci(eta.back()));
  RecordProperty("max_drift_finest", Sci(drift.back()));
}

const std::vector<int> kBlockKnots = {11, 16, 21, 31, 41};
const std::vector<int> kPendulumKnots = {21, 31, 41, 61, 81};

INSTANTIATE_TEST_SUITE_P(
    EveryScheme, ConvergenceOrderTest,
    ::testing::Values(
        OrderCase{"block_move", "backward_euler", 1, kBlockKnots, 2, 1, false},
        OrderCase{"block_move", "trapezoidal", 1, kBlockKnots, 3, 2, true},
        OrderCase{"pendulum_swing_up", "trapezoidal", 1, kPendulumKnots, 3, 2,
                  false},
        OrderCase{"pendulum_swing_up", "trapezoidal_2nd", 1, kPendulumKnots, 3,
                  2, false},
        OrderCase{"pendulum_swing_up", "hermite_simpson", 1, kPendulumKnots, 4,
                  4, false},
        OrderCase{"pendulum_swing_up", "hermite_simpson_compressed", 1,
                  kPendulumKnots, 4, 4, false},
        OrderCase{"pendulum_swing_up", "hermite_simpson_2nd", 1, kPendulumKnots,
                  4, 4, false},
        OrderCase{"pendulum_swing_up", "radau", 2, kPendulumKnots, 3, 3, false},
        OrderCase{"pendulum_swing_up", "radau", 3, kPendulumKnots, 4, 4,
                  false}),
    [](const ::testing::TestParamInfo<OrderCase>& param_info) {
      return param_info.param.task + "_" + param_info.param.scheme + "_" +
             std::to_string(param_info.param.degree);
    });

// Where the scheme's polynomials hold the block move's dynamics exactly,
// eta is at round-off: Hermite-Simpson (cubic p, quadratic u) and the
// 2nd-order trapezoid (vdot and u the same line). Radau 3 represents the
// optimum too (its controls on the collocated points only).
TEST(ExactSchemesTest, BlockMoveEtaAtRoundOff) {
  for (const std::string scheme :
       {"hermite_simpson", "hermite_simpson_compressed", "hermite_simpson_2nd",
        "trapezoidal_2nd", "radau"}) {
    std::shared_ptr<const DynamicsModel> model;
    const CollocationTrajectory traj =
        Solve("block_move", scheme, 3, 11, &model);
    for (const SegmentError& e : ComputeCollocationErrors(*model, traj)) {
      EXPECT_LE(e.eta.maxCoeff(), 1e-10) << scheme << " segment " << e.segment;
    }
  }
}

}  // namespace
}  // namespace workbench::integrators
