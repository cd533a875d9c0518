// The mode-scheduled polish (task/polish.h) end to end on the sliding block
// (closed form: it decelerates at mu g from v0 and stops at v0 / (mu g)):
// the contact-implicit solve (relaxed homotopy) on a mesh whose knots miss
// the stop, its schedule read off (sliding forward, then sticking), and the
// polished solve, which moves the switch to the closed-form stop; then the
// refinement loop with --polish.

#include "workbench/task/polish.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/sliding_block.h"
#include "workbench/io/csv_table.h"
#include "workbench/meshrefine/refine_loop.h"
#include "workbench/task/solve.h"

namespace workbench {
namespace {

using testing::kBlockFriction;
using testing::kBlockGravity;
using testing::kBlockInitialSpeed;

constexpr double kStop = kBlockInitialSpeed / (kBlockFriction * kBlockGravity);

// The contact-implicit sliding block on 16 knots (h = 0.04 s: the stop,
// 0.4077 s, falls inside segment 10).
TaskSpec ContactImplicitBlock() {
  return testing::SlidingBlockTask("trapezoidal", 16);
}

TEST(PolishTest, ScheduleOfTheSlidingBlockIsSlideThenStick) {
  const TaskSpec task = ContactImplicitBlock();
  const TaskSolution solved = SolveTask(task);
  ASSERT_TRUE(solved.converged);
  const ContactSamples samples =
      ContactSamplesOfTrajectory(*task.model, *solved.trajectory);
  const ContactSchedule schedule =
      ScheduleFromModes(BuildModeSchedule(samples, {}), samples);
  ASSERT_EQ(schedule.phases(), 2) << ScheduleSummary(schedule);
  EXPECT_EQ(schedule.modes[0][0], ScheduledMode::kSlidingForward);
  EXPECT_EQ(schedule.modes[1][0], ScheduledMode::kSticking);
  // The switch at a knot next to the stop: 0.40 s or 0.44 s.
  EXPECT_NEAR(schedule.boundaries[1] * 0.6, kStop, 0.04);
}

TEST(PolishTest, PolishedSwitchIsTheClosedFormStop) {
  const TaskSpec task = ContactImplicitBlock();
  const TaskSolution solved = SolveTask(task);
  ASSERT_TRUE(solved.converged);
  const Polish polish = PolishTrajectory(task, *solved.trajectory, {});
  ASSERT_TRUE(polish.solution.converged)
      << polish.solution.stages.back().result.status;
  EXPECT_EQ(polish.task.transcription.contact.strategy, kScheduledStrategyName);
  EXPECT_TRUE(polish.task.homotopy.empty());
  ASSERT_EQ(polish.solution.stages.size(), 1u);  // one solve, no homotopy
  const Transcription& transcription = *polish.solution.transcription;
  ASSERT_EQ(transcription.phase_duration_variables().size(), 2u);
  EXPECT_NEAR(polish.solution.z[transcription.phase_duration_variables()[0]],
              kStop, 1e-7 * kStop);  // s
  // Complementarity holds exactly (the products of the schedule's rows).
  EXPECT_LE(transcription.Complementarity(polish.solution.z).max_scaled, 1e-8);
}

TEST(PolishTest, RefineWithPolishKeepsThePhaseBoundaryAKnot) {
  TaskSpec task = ContactImplicitBlock();
  meshrefine::RefineOptions options;
  options.strategy = "h";
  options.settings.tol = 1e-12;  // more passes than the trapezoid needs
  options.max_passes = 3;
  options.polish = true;
  options.replay = false;
  // The result folder after every pass, as `workbench refine` writes it.
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "polish_test_refine";
  std::filesystem::remove_all(out);
  meshrefine::RefineCallbacks callbacks;
  callbacks.on_pass = [&](const meshrefine::RefinePass& pass,
                          const TaskSolution& solution,
                          const std::vector<meshrefine::RefinePass>& passes) {
    meshrefine::WriteRefinePass(task, out.string(), pass, solution, passes);
  };
  const meshrefine::RefineResult result =
      meshrefine::RefineTask(task, options, callbacks);
  ASSERT_GE(result.passes.size(), 2u);
  EXPECT_EQ(result.passes[1].strategy, "polish");
  ASSERT_TRUE(result.passes[1].converged) << result.passes[1].status;
  // Constant deceleration, then rest: the trapezoid is exact on each phase
  // once the switch is a knot, so eta is at rounding level.
  EXPECT_LE(result.passes[1].max_relative_eta, 1e-6);
  EXPECT_LE(result.passes[1].max_relative_eta,
            result.passes[0].max_relative_eta);
  // The polished mesh holds the stop as a knot (its solved knot times).
  const std::vector<double>& fractions = result.passes[1].mesh.mesh.fractions;
  bool has_stop = false;
  for (double f : fractions) has_stop |= std::abs(f * 0.6 - kStop) <= 1e-6;
  EXPECT_TRUE(has_stop);
  // schedule.csv beside the polished result: its two phases, the switch at
  // the stop (s).
  const CsvTable schedule = CsvTable::Read((out / "schedule.csv").string());
  ASSERT_EQ(schedule.rows(), 2);
  EXPECT_EQ(schedule.Unit("t_end"), "s");
  EXPECT_NEAR(schedule.Numbers("t_end")[0], kStop, 1e-6);
  EXPECT_EQ(schedule.Text("mode.bottom"),
            (std::vector<std::string>{"sliding_forward", "sticking"}));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace workbench
