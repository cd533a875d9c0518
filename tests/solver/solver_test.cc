// workbench::Solve, the library entry point: the shipped block move and the
// same problem built in C++ around the functor model reach the closed-form
// optimum (integral u^2 dt = 12, Hermite-Simpson represents it exactly);
// the analysis sees a plan with no dynamics error; bad options are reported
// in the summary, not thrown.

#include "workbench/solver/solver.h"

#include <gtest/gtest.h>

#include <string>

#include "workbench/model/double_integrator.h"

namespace workbench {
namespace {

TEST(SolverTest, SolvesTheShippedBlockMove) {
  SolveOptions options;
  SolveSummary summary;
  Solve(LoadTask("block_move"), options, &summary);
  ASSERT_TRUE(summary.error.empty()) << summary.error;
  EXPECT_TRUE(summary.converged);
  EXPECT_NEAR(summary.objective, 12.0, 1e-6);
  EXPECT_EQ(summary.BriefReport().rfind(
                "block_move (double_integrator, hermite_simpson): "
                "Solve_Succeeded, ",
                0),
            0u)
      << summary.BriefReport();
  ASSERT_TRUE(summary.analysis.has_value());
  ASSERT_EQ(summary.max_eta.size(), 2);
  EXPECT_LT(summary.max_eta.maxCoeff(), 1e-6);  // m and m/s
  EXPECT_NE(summary.FullReport().find("max eta q.p: "), std::string::npos);
}

TEST(SolverTest, SolvesAFunctorModelBuiltInCpp) {
  const TaskSpec task =
      TaskForModel("block_move_in_cpp", MakeDoubleIntegrator(), 1.0, 11,
                   Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0));
  SolveOptions options;
  options.analyze = false;
  SolveSummary summary;
  Solve(task, options, &summary);
  ASSERT_TRUE(summary.error.empty()) << summary.error;
  EXPECT_TRUE(summary.converged);
  EXPECT_NEAR(summary.objective, 12.0, 1e-6);
  EXPECT_FALSE(summary.analysis.has_value());
  ASSERT_TRUE(summary.trajectory.has_value());
  EXPECT_NEAR(summary.trajectory->Evaluate(0.5).x[0], 0.5, 1e-6);  // m
}

TEST(SolverTest, BadOptionsAreReportedNotThrown) {
  SolveOptions options;
  options.scheme = "simpson";
  SolveSummary summary;
  Solve(LoadTask("block_move"), options, &summary);
  EXPECT_FALSE(summary.converged);
  EXPECT_NE(summary.error.find("scheme"), std::string::npos) << summary.error;
  EXPECT_EQ(summary.BriefReport().rfind("workbench: ", 0), 0u);
}

}  // namespace
}  // namespace workbench
