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
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/sliding_block.h"
#include "workbench/common/input_error.h"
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

// RefineTask writing the result folder after every pass into `out` (emptied
// first), as `workbench refine` does.
// Refine options of a polish: pass 1 polishes, later passes split by h,
// without replays.
meshrefine::RefineOptions PolishThenRefine(int max_passes) {
  meshrefine::RefineOptions options;
  options.strategy = "h";
  options.max_passes = max_passes;
  options.polish = true;
  options.replay = false;
  return options;
}

meshrefine::RefineResult RefineWritingFolders(
    const TaskSpec& task, const meshrefine::RefineOptions& options,
    const std::filesystem::path& out) {
  std::filesystem::remove_all(out);
  meshrefine::RefineCallbacks callbacks;
  callbacks.on_pass = [&](const meshrefine::RefinePass& pass,
                          const TaskSolution& solution,
                          const std::vector<meshrefine::RefinePass>& passes) {
    meshrefine::WriteRefinePass(task, out.string(), pass, solution, passes);
  };
  return meshrefine::RefineTask(task, options, callbacks);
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
  // The elastic mode slack, its weight raised until the slack reaches its
  // bound (the block's complementarity tolerance, 1e-8 NLP units).
  EXPECT_EQ(polish.task.transcription.contact.strategy,
            kScheduledElasticStrategyName);
  EXPECT_FALSE(polish.task.homotopy.empty());
  const Transcription& elastic = *polish.solution.transcription;
  const int slack = elastic.strategy_variables().slack;
  ASSERT_GE(slack, 0);
  EXPECT_LE(polish.solution.z[slack], 1.01e-8);
  ASSERT_EQ(elastic.phase_duration_variables().size(), 2u);
  // The stop to 1e-5: the elastic rows hold within the slack, and the
  // barrier's last offset from them moves the switch by about 1e-6.
  EXPECT_NEAR(polish.solution.z[elastic.phase_duration_variables()[0]], kStop,
              1e-5 * kStop);  // s
  // The exact schedule from the same start: one solve, no homotopy, the
  // stop to 1e-7 and the schedule's products exactly 0.
  const TaskSpec exact_task =
      ScheduledTask(task, polish.schedule, kScheduledStrategyName);
  EXPECT_TRUE(exact_task.homotopy.empty());
  const TaskSolution exact = SolveTaskOnMesh(
      exact_task, MeshOfTrajectory(*solved.trajectory),
      MeshWarmStart(*solved.trajectory), HomotopyPlan::kAllSteps);
  ASSERT_TRUE(exact.converged) << exact.stages.back().result.status;
  ASSERT_EQ(exact.stages.size(), 1u);
  const Transcription& transcription = *exact.transcription;
  EXPECT_NEAR(exact.z[transcription.phase_duration_variables()[0]], kStop,
              1e-7 * kStop);  // s
  EXPECT_LE(transcription.Complementarity(exact.z).max_scaled, 1e-8);
  EXPECT_THROW(ScheduledTask(task, polish.schedule, "relaxed"),
               std::invalid_argument);
}

// A schedule given by hand (PolishWithSchedule) instead of read off: its
// switch at 0.30 s, inside segment 7 (0.28-0.32 s), becomes a knot, and
// the free phase durations move it to the closed-form stop as they move a
// read one; a switch within a twentieth of a segment of a knot snaps to it.
TEST(PolishTest, GivenScheduleReachesTheClosedFormStop) {
  const TaskSpec task = ContactImplicitBlock();
  const TaskSolution solved = SolveTask(task);
  ASSERT_TRUE(solved.converged);
  ContactSchedule given;
  given.contacts = {"bottom"};
  given.modes = {{ScheduledMode::kSlidingForward}, {ScheduledMode::kSticking}};
  given.boundaries = {0.0, 0.30 / 0.6, 1.0};
  const Polish polish = PolishWithSchedule(task, *solved.trajectory, given);
  ASSERT_TRUE(polish.solution.converged)
      << polish.solution.stages.back().result.status;
  EXPECT_TRUE(polish.modes.points.empty());
  EXPECT_EQ(polish.solution.trajectory->knot_times().size(), 17u);
  const Transcription& transcription = *polish.solution.transcription;
  EXPECT_NEAR(polish.solution.z[transcription.phase_duration_variables()[0]],
              kStop, 1e-5 * kStop);   // s, as PolishedSwitchIsTheClosedFormStop
  given.boundaries[1] = 0.401 / 0.6;  // 1 ms after the knot at 0.40 s
  const Polish snapped = PolishWithSchedule(task, *solved.trajectory, given);
  EXPECT_DOUBLE_EQ(snapped.schedule.boundaries[1], 0.40 / 0.6);
  EXPECT_EQ(snapped.solution.trajectory->knot_times().size(), 16u);
  // Two switches 0.5 and 1 ms after one knot would both move onto it.
  ContactSchedule crowded = given;
  crowded.modes.push_back({ScheduledMode::kSticking});
  crowded.boundaries = {0.0, 0.4005 / 0.6, 0.401 / 0.6, 1.0};
  EXPECT_THROW(PolishWithSchedule(task, *solved.trajectory, crowded),
               std::invalid_argument);
  given.contacts = {"top"};
  EXPECT_THROW(PolishWithSchedule(task, *solved.trajectory, given),
               std::invalid_argument);
}

// A given schedule that pass 0's mesh empties (two switches 0.5 and 1 ms
// after one knot) is bad input naming its file, not an internal error.
TEST(PolishTest, GivenScheduleEmptiedByTheMeshNamesItsFile) {
  const TaskSpec task = ContactImplicitBlock();
  meshrefine::RefineOptions options = PolishThenRefine(2);
  ContactSchedule crowded;
  crowded.contacts = {"bottom"};
  crowded.modes = {{ScheduledMode::kSlidingForward},
                   {ScheduledMode::kSticking},
                   {ScheduledMode::kSticking}};
  crowded.boundaries = {0.0, 0.4005 / 0.6, 0.401 / 0.6, 1.0};
  options.schedule = crowded;
  options.schedule_source = "hand_edited.csv";
  try {
    meshrefine::RefineTask(task, options, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hand_edited.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("'schedule'"), std::string::npos) << what;
    EXPECT_NE(what.find("emptied by moving it to a knot"), std::string::npos)
        << what;
  }
}

TEST(PolishTest, RefineWithPolishKeepsThePhaseBoundaryAKnot) {
  TaskSpec task = ContactImplicitBlock();
  meshrefine::RefineOptions options = PolishThenRefine(3);
  options.settings.tol = 1e-12;  // more passes than the trapezoid needs
  // The result folder after every pass, as `workbench refine` writes it.
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "polish_test_refine";
  const meshrefine::RefineResult result =
      RefineWritingFolders(task, options, out);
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

// A given schedule the block cannot follow (sticking from t = 0, where it
// slides at v0): the elastic slack stays near v0, the polish pass fails,
// and its schedule is written beside its iterate, to edit and impose again.
TEST(PolishTest, FailedPolishWritesItsSchedule) {
  const TaskSpec task = ContactImplicitBlock();
  meshrefine::RefineOptions options = PolishThenRefine(2);
  ContactSchedule sticking;
  sticking.boundaries = {0.0, 1.0};
  sticking.contacts = {"bottom"};
  sticking.modes = {{ScheduledMode::kSticking}};
  options.schedule = sticking;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "polish_test_failed";
  const meshrefine::RefineResult result =
      RefineWritingFolders(task, options, out);
  ASSERT_EQ(result.passes.size(), 2u);
  EXPECT_FALSE(result.passes[1].converged);
  EXPECT_EQ(result.best_pass, 0);
  const CsvTable schedule =
      CsvTable::Read((out / "failed_pass_1" / "schedule.csv").string());
  EXPECT_EQ(schedule.Text("mode.bottom"), std::vector<std::string>{"sticking"});
  EXPECT_FALSE(std::filesystem::exists(out / "schedule.csv"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace workbench
