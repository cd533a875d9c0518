// SolveTaskOnMesh (workbench/task/solve.h): a task solved on a given
// non-uniform, mixed-degree mesh, warm-started from another mesh's
// trajectory, with the homotopy shortened to its last step.
//
// References: the block move's closed-form optimum (integral u^2 = 12,
// u = 6 - 12 t, which Hermite-Simpson and Radau of degree >= 2 represent
// exactly on any mesh) and, for the homotopy, the full homotopy solved on
// the same mesh (an independent sequence of solves).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/sliding_block.h"
#include "workbench/common/input_error.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_spec.h"
#include "workbench/model/multibody_model.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench {
namespace {

// `segments` uniform trapezoidal segments on [0, T].
TaskMesh UniformTrapezoidalMesh(int segments) {
  TaskMesh mesh;
  mesh.scheme = "trapezoidal";
  for (int k = 0; k <= segments; ++k) {
    mesh.fractions.push_back(static_cast<double>(k) / segments);
  }
  mesh.degrees.assign(segments, 1);
  return mesh;
}

TEST(SolveTaskOnMeshTest, MixedDegreeRadauMeshReachesTheBlockMoveOptimum) {
  const TaskSpec task = LoadTask("block_move");
  TaskMesh mesh;
  mesh.scheme = "radau";
  mesh.fractions = {0.0, 0.1, 0.15, 0.5, 0.9, 1.0};
  mesh.degrees = {2, 5, 3, 9, 2};
  const TaskSolution solution =
      SolveTaskOnMesh(task, mesh, MeshWarmStart(), HomotopyPlan::kAllSteps);
  ASSERT_TRUE(solution.converged);
  ASSERT_EQ(solution.stages.size(), 1u);
  EXPECT_NEAR(solution.stages.back().result.objective, 12.0, 1e-8);
  EXPECT_EQ(solution.transcription->mesh(), mesh.fractions);
  EXPECT_EQ(solution.transcription->degrees(), mesh.degrees);
  EXPECT_EQ(solution.transcription->scheme().name(), "radau");
  EXPECT_EQ(solution.stages.back().knots, 6);
  ASSERT_TRUE(solution.trajectory.has_value());
  for (const TrajectoryPoint& p : solution.trajectory->points()) {
    if (p.collocated) {
      EXPECT_NEAR(p.u[0], 6.0 - 12.0 * p.time, 1e-6) << "t = " << p.time;
    }
  }
}

TEST(SolveTaskOnMeshTest, WarmStartAcrossSchemes) {
  // A trapezoidal solution warm-starts Hermite-Simpson on another,
  // non-uniform mesh: the previous pass's interpolant is a valid start
  // whatever the scheme.
  TaskSpec task = LoadTask("block_move");
  task.transcription.scheme = "trapezoidal";
  task.knots = {11};
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  TaskMesh mesh;
  mesh.scheme = "hermite_simpson";
  mesh.fractions = {0.0, 0.3, 0.45, 1.0};
  mesh.degrees = {1, 1, 1};
  const TaskSolution fine =
      SolveTaskOnMesh(task, mesh, coarse.trajectory, HomotopyPlan::kAllSteps);
  ASSERT_TRUE(fine.converged);
  EXPECT_NEAR(fine.stages.back().result.objective, 12.0, 1e-8);
  EXPECT_EQ(fine.transcription->scheme().name(), "hermite_simpson");
  // The cold start from the linear guess on the same mesh, for contrast.
  const TaskSolution cold =
      SolveTaskOnMesh(task, mesh, MeshWarmStart(), HomotopyPlan::kAllSteps);
  ASSERT_TRUE(cold.converged);
  EXPECT_NEAR(cold.stages.back().result.objective,
              fine.stages.back().result.objective, 1e-8);
}

TEST(SolveTaskOnMeshTest, RejectsABadMesh) {
  const TaskSpec task = LoadTask("block_move");
  TaskMesh mesh;
  mesh.fractions = {0.0, 0.6, 0.4, 1.0};
  mesh.degrees = {1, 1, 1};
  EXPECT_THROW(SolveTaskOnMesh(task, mesh, MeshWarmStart()), InputError);
}

// The sliding block on 16 knots (tests/support/sliding_block.h).
TaskSpec SlidingBlockTask() {
  return testing::SlidingBlockTask("trapezoidal", 16);
}

// A converged solve warm-started primal-dual on its own mesh at its own
// epsilon restarts next to where it stopped: Ipopt's pushes from the
// bounds are 1e-9 there (solve.cc), so it takes a few iterations and
// returns the same optimum. Reference: the first solve, and the same
// restart with Ipopt's default pushes of 1e-3 (the task's own options win),
// which move the point off its active bounds and take longer.
TEST(SolveTaskOnMeshTest, ConvergedPointRestartsOnItsOwnMesh) {
  TaskSpec task = SlidingBlockTask();
  const TaskSolution first = SolveTask(task);
  ASSERT_TRUE(first.converged);
  TaskMesh mesh = UniformTrapezoidalMesh(15);
  ASSERT_EQ(first.transcription->mesh(), mesh.fractions);
  const MeshWarmStart warm = MeshWarmStart::FromSolution(first);
  ASSERT_TRUE(warm.has_multipliers());
  const TaskSolution again =
      SolveTaskOnMesh(task, mesh, warm, HomotopyPlan::kLastStep);
  ASSERT_TRUE(again.converged);
  ASSERT_EQ(again.stages.size(), 1u);
  const double objective = first.stages.back().result.objective;
  EXPECT_NEAR(again.stages[0].result.objective, objective,
              1e-8 * std::abs(objective));
  EXPECT_LE(again.stages[0].result.iterations, 10);

  for (const char* push :
       {"warm_start_bound_push", "warm_start_bound_frac",
        "warm_start_slack_bound_push", "warm_start_slack_bound_frac",
        "warm_start_mult_bound_push"}) {
    task.ipopt.options.push_back({push, "1e-3"});
  }
  const TaskSolution pushed =
      SolveTaskOnMesh(task, mesh, warm, HomotopyPlan::kLastStep);
  ASSERT_TRUE(pushed.converged);
  EXPECT_GT(pushed.stages[0].result.iterations,
            again.stages[0].result.iterations);
  RecordProperty("restart_iterations", again.stages[0].result.iterations);
  RecordProperty("default_push_iterations", pushed.stages[0].result.iterations);
}

// The decision documented at HomotopyPlan: a warm start from a solution
// converged at the last epsilon goes straight to that epsilon on the new
// mesh. It must reach what the full homotopy reaches on the same mesh, in
// one solve and fewer iterations.
TEST(SolveTaskOnMeshTest, WarmStartSkipsTheHomotopy) {
  const TaskSpec task = SlidingBlockTask();
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  const TaskMesh mesh = UniformTrapezoidalMesh(30);

  const TaskSolution shortcut = SolveTaskOnMesh(task, mesh, coarse.trajectory,
                                                HomotopyPlan::kLastStepThenAll);
  ASSERT_TRUE(shortcut.converged);
  ASSERT_EQ(shortcut.stages.size(), 1u);  // no fallback was needed
  EXPECT_DOUBLE_EQ(shortcut.stages[0].homotopy, 1e-8);
  EXPECT_LE(shortcut.stages[0].complementarity.max_scaled, 1e-6);

  const TaskSolution full =
      SolveTaskOnMesh(task, mesh, coarse.trajectory, HomotopyPlan::kAllSteps);
  ASSERT_TRUE(full.converged);
  ASSERT_EQ(full.stages.size(), task.homotopy.size());
  int full_iterations = 0;
  for (const SolveStage& s : full.stages)
    full_iterations += s.result.iterations;
  EXPECT_LT(shortcut.stages[0].result.iterations, full_iterations);
  const double objective = full.stages.back().result.objective;
  EXPECT_NEAR(shortcut.stages[0].result.objective, objective,
              1e-6 * std::abs(objective) + 1e-9);
  // The same motion: knot positions agree (m).
  const auto& a = shortcut.trajectory->points();
  const auto& b = full.trajectory->points();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].x[0], b[i].x[0], 1e-5) << "point " << i;
  }
  RecordProperty("shortcut_iterations", shortcut.stages[0].result.iterations);
  RecordProperty("full_homotopy_iterations", full_iterations);

  // Without a warm start the whole homotopy runs whatever the plan says.
  const TaskSolution cold =
      SolveTaskOnMesh(task, mesh, MeshWarmStart(), HomotopyPlan::kLastStep);
  ASSERT_TRUE(cold.converged);
  EXPECT_EQ(cold.stages.size(), task.homotopy.size());
}

// The linear solver "ldl" on the sliding block's shortcut to ε = 1e-8 on
// 30 segments: its factorization without pivoting fails Ipopt's iterative
// refinement there, Ipopt asks for better solutions, and the system goes to
// a factorization with threshold pivoting (ipopt_ldl_bridge.h): PivotingLdl
// by default, MUMPS with "ldl_mumps". The motion must be MUMPS's own (an
// independent factorization with threshold pivoting, solved throughout).
TEST(SolveTaskOnMeshTest, LdlHandsAnUnstableSystemToAPivotingFactorization) {
  TaskSpec task = SlidingBlockTask();
  task.ipopt.linear_solver = "mumps";
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  const TaskMesh mesh = UniformTrapezoidalMesh(30);
  const TaskSolution mumps =
      SolveTaskOnMesh(task, mesh, coarse.trajectory, HomotopyPlan::kLastStep);
  ASSERT_TRUE(mumps.converged);
  EXPECT_EQ(mumps.stages.back().result.ldl_factorizations, 0);
  for (const char* handover : {"ldl", "ldl_mumps"}) {
    SCOPED_TRACE(handover);
    task.ipopt.linear_solver = handover;
    const TaskSolution ldl =
        SolveTaskOnMesh(task, mesh, coarse.trajectory, HomotopyPlan::kLastStep);
    ASSERT_TRUE(ldl.converged) << ldl.stages.back().result.status;
    EXPECT_GT(ldl.stages.back().result.ldl_factorizations, 0);
    EXPECT_GE(ldl.stages.back().result.ldl_handovers, 1);
    const auto& a = mumps.trajectory->points();
    const auto& b = ldl.trajectory->points();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a[i].x[0], b[i].x[0], 1e-5) << "point " << i;  // m
    }
  }
}

// The fallback of kLastStepThenAll: with Ipopt limited to 42 iterations
// per solve, the shortcut (45 iterations when unlimited) fails, and the
// whole homotopy from the same warm start (27 to 40 iterations per step)
// converges. Both attempts are in `stages`; `converged` is the fallback's.
// The counts are MUMPS's (with "ldl" the shortcut takes 42 and the last
// homotopy step more, so no limit separates them).
TEST(SolveTaskOnMeshTest, FailedShortcutFallsBackToTheWholeHomotopy) {
  TaskSpec task = SlidingBlockTask();
  task.ipopt.linear_solver = "mumps";
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  const TaskMesh mesh = UniformTrapezoidalMesh(30);
  task.ipopt.max_iterations = 42;
  const TaskSolution solution = SolveTaskOnMesh(task, mesh, coarse.trajectory,
                                                HomotopyPlan::kLastStepThenAll);
  ASSERT_EQ(solution.stages.size(), 1 + task.homotopy.size());
  EXPECT_FALSE(solution.stages[0].result.converged);
  EXPECT_DOUBLE_EQ(solution.stages[0].homotopy, 1e-8);
  EXPECT_DOUBLE_EQ(solution.stages[1].homotopy, 1e-1);
  EXPECT_TRUE(solution.converged) << solution.stages.back().result.status;
  EXPECT_LE(solution.stages.back().complementarity.max_scaled, 1e-6);
  // kLastStep alone reports the failure.
  const TaskSolution alone =
      SolveTaskOnMesh(task, mesh, coarse.trajectory, HomotopyPlan::kLastStep);
  EXPECT_FALSE(alone.converged);
  EXPECT_EQ(alone.stages.size(), 1u);
}

// kReentryThenAll: the refined mesh solves the homotopy from the re-entry
// value down, the first step primal-dual, and reaches what the whole
// homotopy reaches on the same mesh (an independent sequence of solves
// from the same warm start, primal only). A re-entry value that is not one
// of the task's homotopy values stops with an InputError.
TEST(SolveTaskOnMeshTest, ReentryRunsTheHomotopyFromItsValueDown) {
  TaskSpec task = SlidingBlockTask();
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  ASSERT_NE(coarse.converged_multipliers, nullptr);
  const TaskMesh mesh = UniformTrapezoidalMesh(30);
  task.refine.reentry = 1e-3;
  const TaskSolution reentry =
      SolveTaskOnMesh(task, mesh, MeshWarmStart::FromSolution(coarse),
                      HomotopyPlan::kReentryThenAll);
  ASSERT_TRUE(reentry.converged);
  std::vector<double> values;
  for (const SolveStage& s : reentry.stages) values.push_back(s.homotopy);
  EXPECT_EQ(values, (std::vector<double>{1e-3, 1e-4, 1e-6, 1e-8}));
  EXPECT_LE(reentry.stages.back().complementarity.max_scaled, 1e-6);

  const TaskSolution full =
      SolveTaskOnMesh(task, mesh, coarse.trajectory, HomotopyPlan::kAllSteps);
  ASSERT_TRUE(full.converged);
  const double objective = full.stages.back().result.objective;
  EXPECT_NEAR(reentry.stages.back().result.objective, objective,
              1e-6 * std::abs(objective) + 1e-9);

  task.refine.reentry = 5e-3;
  EXPECT_THROW(SolveTaskOnMesh(task, mesh, MeshWarmStart::FromSolution(coarse),
                               HomotopyPlan::kReentryThenAll),
               InputError);
}

}  // namespace
}  // namespace workbench
