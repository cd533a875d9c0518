// The block move (double integrator, p: 0 -> 1 m in 1 s from rest to rest,
// minimum integral of u^2) has the closed-form optimum u(t) = 6 - 12 t,
// p(t) = 3 t^2 - 2 t^3, J* = integral u^2 dt = 12 (Pontryagin: u is linear
// in t for this problem; the boundary conditions fix its coefficients).
// Every scheme must reach it to a tolerance consistent with its order.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "workbench/model/double_integrator.h"
#include "workbench/nlp/ipopt_solver.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

struct BlockMoveResult {
  bool converged;
  double objective;
  double max_control_error;   // m/s^2, at every point
  double max_position_error;  // m, at every point
};

BlockMoveResult SolveBlockMove(const std::string& scheme, int knots,
                               int degree = 3) {
  TranscriptionOptions options;
  options.scheme = scheme;
  options.knots = knots;
  options.degree = degree;
  options.duration = 1.0;
  options.objective.control_weight = 1.0;
  options.initial_lower = options.initial_upper = Eigen::Vector2d(0.0, 0.0);
  options.final_lower = options.final_upper = Eigen::Vector2d(1.0, 0.0);
  const Transcription transcription(MakeDoubleIntegrator(), options);
  IpoptSettings settings;
  settings.tolerance = 1e-12;
  const IpoptResult result = SolveWithIpopt(transcription.nlp(), settings);
  BlockMoveResult out{result.converged, result.objective, 0.0, 0.0};
  const CollocationTrajectory trajectory = transcription.Unpack(result.x);
  for (const TrajectoryPoint& p : trajectory.points()) {
    const double t = p.time;
    if (p.collocated) {
      out.max_control_error =
          std::max(out.max_control_error, std::abs(p.u[0] - (6 - 12 * t)));
    }
    out.max_position_error = std::max(
        out.max_position_error, std::abs(p.x[0] - (3 * t * t - 2 * t * t * t)));
  }
  return out;
}

struct Case {
  std::string scheme;
  int degree;
  // Observed order of |J - 12| from 11 to 21 knots (0: exact at 11 knots,
  // the optimum being representable by the scheme's polynomials).
  int objective_order;
  double objective_tolerance;  // |J - 12| at 11 knots
  double state_tolerance;      // m, max |p - p*| over the points, 11 knots
};

void PrintTo(const Case& c, std::ostream* out) {
  *out << c.scheme << "(degree " << c.degree << ")";
}

class BlockMoveTest : public ::testing::TestWithParam<Case> {};

TEST_P(BlockMoveTest, MatchesAnalyticOptimum) {
  const Case& c = GetParam();
  const BlockMoveResult r = SolveBlockMove(c.scheme, 11, c.degree);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.objective, 12.0, c.objective_tolerance);
  EXPECT_LE(r.max_position_error, c.state_tolerance);
  RecordProperty("objective", std::to_string(r.objective));
  if (c.objective_order > 0) {
    // Halving h divides the error by about 2^order.
    const BlockMoveResult fine = SolveBlockMove(c.scheme, 21, c.degree);
    ASSERT_TRUE(fine.converged);
    const double ratio =
        std::abs(r.objective - 12.0) / std::abs(fine.objective - 12.0);
    EXPECT_GT(ratio, 0.8 * std::pow(2.0, c.objective_order));
    EXPECT_LT(ratio, 1.25 * std::pow(2.0, c.objective_order));
    // The state error falls at least at the scheme's order (the trapezoid's
    // max over the points converges from 3.4 towards 4 here).
    const double state_ratio = r.max_position_error / fine.max_position_error;
    const int order = FindScheme(c.scheme)->order(c.degree);
    EXPECT_GT(state_ratio, 0.75 * std::pow(2.0, order));
    RecordProperty("state_error_ratio", std::to_string(state_ratio));
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryScheme, BlockMoveTest,
    ::testing::Values(Case{"backward_euler", 1, 2, 0.2, 0.1},
                      Case{"trapezoidal", 1, 2, 0.5, 5e-3},
                      Case{"trapezoidal_2nd", 1, 2, 0.25, 2e-3},
                      Case{"hermite_simpson", 1, 0, 1e-9, 1e-12},
                      Case{"hermite_simpson_compressed", 1, 0, 1e-9, 1e-12},
                      Case{"hermite_simpson_2nd", 1, 0, 1e-9, 1e-12},
                      Case{"radau", 1, 2, 0.2, 0.1},
                      Case{"radau", 2, 0, 1e-9, 5e-4},
                      Case{"radau", 3, 0, 1e-9, 1e-12},
                      Case{"radau", 5, 0, 1e-9, 1e-12}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      return param_info.param.scheme + "_" +
             std::to_string(param_info.param.degree);
    });

}  // namespace
}  // namespace workbench
