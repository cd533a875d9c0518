// The contact schedule (contact/contact_schedule.h) and the scheduled
// strategy that imposes it: mode rules at phase boundaries, validation of
// schedules against the mesh, and the sliding block (closed form: it
// decelerates at mu g from v0 and stops at t = v0 / (mu g)) solved with a
// schedule whose switch is not at the stop, which the free phase durations
// move to the closed-form stop time.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/sliding_block.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"
#include "workbench/contact/contact_schedule.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/io/csv_table.h"
#include "workbench/io/trajectory_file.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/solve.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

using testing::kBlockFriction;
using testing::kBlockGravity;
using testing::kBlockInitialSpeed;
using testing::kBlockMass;

ContactSchedule TwoPhases(ScheduledMode first, ScheduledMode second) {
  ContactSchedule schedule;
  schedule.boundaries = {0.0, 0.4, 1.0};
  schedule.contacts = {"bottom"};
  schedule.modes = {{first}, {second}};
  return schedule;
}

TEST(ContactScheduleTest, BoundaryPointsTakeTheMoreConstrainingMode) {
  using M = ScheduledMode;
  struct Case {
    M before, after, boundary;
    bool touchdown;
  };
  const Case cases[] = {
      {M::kFlight, M::kSticking, M::kSticking, true},
      {M::kFlight, M::kSlidingForward, M::kSlidingForward, true},
      {M::kSticking, M::kFlight, M::kSticking, false},
      {M::kSlidingBackward, M::kFlight, M::kSlidingBackward, false},
      {M::kSticking, M::kSlidingForward, M::kSticking, false},
      {M::kSlidingForward, M::kSticking, M::kSticking, false},
      {M::kSlidingForward, M::kSlidingBackward, M::kSticking, false},
  };
  for (const Case& c : cases) {
    const ContactSchedule schedule = TwoPhases(c.before, c.after);
    const PointContactMode at = ModeAtFraction(schedule, 0, 0.4);
    EXPECT_EQ(at.mode, c.boundary)
        << ScheduledModeKey(c.before) << " -> " << ScheduledModeKey(c.after);
    EXPECT_EQ(at.touchdown, c.touchdown) << ScheduledModeKey(c.before);
    // Inside the phases: their own mode, no touchdown.
    EXPECT_EQ(ModeAtFraction(schedule, 0, 0.2).mode, c.before);
    EXPECT_EQ(ModeAtFraction(schedule, 0, 0.7).mode, c.after);
    EXPECT_FALSE(ModeAtFraction(schedule, 0, 0.7).touchdown);
    // The horizon's ends belong to one phase.
    EXPECT_EQ(ModeAtFraction(schedule, 0, 0.0).mode, c.before);
    EXPECT_EQ(ModeAtFraction(schedule, 0, 1.0).mode, c.after);
  }
}

TEST(ContactScheduleTest, ModeKeysRoundTrip) {
  for (ScheduledMode mode :
       {ScheduledMode::kFlight, ScheduledMode::kSticking,
        ScheduledMode::kSlidingForward, ScheduledMode::kSlidingBackward}) {
    EXPECT_EQ(ScheduledModeFromKey(ScheduledModeKey(mode)), mode);
  }
  EXPECT_FALSE(ScheduledModeFromKey("sliding").has_value());
}

TEST(ContactScheduleTest, ProblemsNameWhatWasExpected) {
  const std::vector<double> mesh = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  ContactSchedule schedule =
      TwoPhases(ScheduledMode::kSlidingForward, ScheduledMode::kSticking);
  EXPECT_FALSE(ScheduleProblem(schedule, mesh).has_value());
  schedule.boundaries[1] = 0.5;
  ASSERT_TRUE(ScheduleProblem(schedule, mesh).has_value());
  EXPECT_NE(ScheduleProblem(schedule, mesh)->find("not one"),
            std::string::npos);
  schedule.boundaries = {0.0, 0.4};
  EXPECT_NE(ScheduleProblem(schedule, mesh)->find("from 0 to 1"),
            std::string::npos);
  schedule = TwoPhases(ScheduledMode::kFlight, ScheduledMode::kSticking);
  schedule.modes.pop_back();
  EXPECT_NE(ScheduleProblem(schedule, mesh)->find("one row of modes"),
            std::string::npos);
}

// ScheduleFromCsv reads what ScheduleCsv writes: the same phases, modes and
// contacts, boundaries as fractions of the horizon it returns.
TEST(ContactScheduleTest, ScheduleCsvRoundTrips) {
  ContactSchedule schedule;
  schedule.boundaries = {0.0, 0.25, 0.6, 1.0};
  schedule.contacts = {"heel", "toe"};
  schedule.modes = {{ScheduledMode::kFlight, ScheduledMode::kSlidingForward},
                    {ScheduledMode::kSticking, ScheduledMode::kSticking},
                    {ScheduledMode::kSlidingBackward, ScheduledMode::kFlight}};
  const double duration = 1.6;  // s
  double horizon = 0.0;
  const ContactSchedule read = ScheduleFromCsv(
      CsvTable::Parse(ScheduleCsv(schedule, duration), "schedule.csv"),
      &horizon);
  EXPECT_DOUBLE_EQ(horizon, duration);
  EXPECT_EQ(read.contacts, schedule.contacts);
  EXPECT_EQ(read.modes, schedule.modes);
  ASSERT_EQ(read.boundaries.size(), schedule.boundaries.size());
  for (size_t b = 0; b < read.boundaries.size(); ++b) {
    EXPECT_NEAR(read.boundaries[b], schedule.boundaries[b], 1e-12);
  }
  EXPECT_EQ(read.boundaries.front(), 0.0);
  EXPECT_EQ(read.boundaries.back(), 1.0);
}

// Each bad schedule.csv names the file, the line and the column.
TEST(ContactScheduleTest, ScheduleCsvErrorsNameLineAndColumn) {
  const std::string header = "phase,t_start [s],t_end [s],mode.toe\n";
  struct Case {
    std::string body, expected;
  };
  const std::vector<Case> cases = {
      {"0,0,0.5,sticking\n1,0.5,1,sliding\n", "edited.csv:3: key 'mode.toe'"},
      {"0,0,0.5,sticking\n1,0.6,1,flight\n", "edited.csv:3: key 't_start'"},
      {"0,0.1,0.5,sticking\n", "edited.csv:2: key 't_start'"},
      {"0,0,0.5,sticking\n2,0.5,1,flight\n", "edited.csv:3: key 'phase'"},
      {"0,0,0.5,sticking\n1,0.5,0.5,flight\n", "edited.csv:3: key 't_end'"},
      {"", "edited.csv: key 'phase'"},
  };
  for (const Case& c : cases) {
    double horizon = 0.0;
    try {
      ScheduleFromCsv(CsvTable::Parse(header + c.body, "edited.csv"), &horizon);
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    }
  }
  double horizon = 0.0;
  EXPECT_THROW(ScheduleFromCsv(CsvTable::Parse("phase,t_start,t_end\n0,0,1\n",
                                               "no_modes.csv"),
                               &horizon),
               InputError);
}

TEST(ContactScheduleTest, ReversingSlidesSplitWhereTheSlipCrossesZero) {
  // Trapezoidal samples at the knots 0, 0.25, ..., 1 s (horizon 1 s, so
  // times are fractions), one phase over the horizon, slip threshold 5e-3
  // m/s. Expected splits, from the linear slip between samples:
  //   a: 0.4 -> -0.6 m/s in segment 0: zero at 0.25 * 0.4 / 1.0 = 0.1, not
  //      a knot (a new one), forward before, backward after;
  //   c: 0.5, 0.5, then 2e-3 (below the threshold, at rest) at knot 0.5 and
  //      -0.5 after: zero at 0.5 + 0.25 * 2e-3 / 0.502, within 5 % of the
  //      segment of knot 0.5 at rest, so the split snaps to that knot;
  //   b sticks in every phase; d slides forward throughout (no reversal).
  ContactSamples samples;
  samples.times = {0.0, 0.25, 0.5, 0.75, 1.0};
  samples.knot_samples = {0, 1, 2, 3, 4};
  samples.names = {"a", "b", "c", "d"};
  samples.gaps.assign(4, std::vector<double>(5, 0.0));
  samples.normal_forces.assign(4, std::vector<double>(5, 100.0));
  samples.slips = {{0.4, -0.6, -1.0, -1.0, -0.5},
                   {0.0, 0.0, 0.0, 0.0, 0.0},
                   {0.5, 0.5, 2e-3, -0.5, -0.5},
                   {0.3, 0.2, 0.1, 0.2, 0.3}};
  ContactSchedule schedule;
  schedule.boundaries = {0.0, 1.0};
  schedule.contacts = samples.names;
  schedule.modes = {{ScheduledMode::kSlidingBackward, ScheduledMode::kSticking,
                     ScheduledMode::kSlidingBackward,
                     ScheduledMode::kSlidingForward}};
  const std::vector<double> mesh = samples.times;
  std::vector<double> knots;
  const ContactSchedule split =
      SplitSlipReversals(schedule, samples, mesh, 5e-3, &knots);
  ASSERT_EQ(split.phases(), 3);
  EXPECT_DOUBLE_EQ(split.boundaries[1], 0.1);
  EXPECT_DOUBLE_EQ(split.boundaries[2], 0.5);
  ASSERT_EQ(knots.size(), 1u);
  EXPECT_DOUBLE_EQ(knots[0], 0.1);
  const ScheduledMode fwd = ScheduledMode::kSlidingForward;
  const ScheduledMode bwd = ScheduledMode::kSlidingBackward;
  const ScheduledMode stick = ScheduledMode::kSticking;
  const std::vector<std::vector<ScheduledMode>> expected = {
      {fwd, stick, fwd, fwd}, {bwd, stick, fwd, fwd}, {bwd, stick, bwd, fwd}};
  EXPECT_EQ(split.modes, expected);
  // On the mesh with the new knot the schedule is valid, and v_t = 0 holds
  // on both new boundaries (opposite slides meet at rest).
  std::vector<double> refined = {0.0, 0.1, 0.25, 0.5, 0.75, 1.0};
  EXPECT_FALSE(ScheduleProblem(split, refined).has_value());
  EXPECT_TRUE(ScheduleProblem(split, mesh).has_value());
  EXPECT_EQ(ModeAtFraction(split, 0, 0.1).state_mode, stick);
  EXPECT_EQ(ModeAtFraction(split, 2, 0.5).state_mode, stick);
  // Without a reversal nothing changes.
  std::vector<double> none;
  const ContactSchedule same =
      SplitSlipReversals(split, samples, refined, 5e-3, &none);
  EXPECT_EQ(same.modes, split.modes);
  EXPECT_TRUE(none.empty());
}

// SlideWhereTheEndsSlip on knots 0, 0.25, ..., 1 (times are fractions),
// threshold 5e-3 m/s:
//   a sticks over the first phase [0, 0.5] but slips 0.4 m/s at t = 0: the
//     phase splits at knot 0.25, a sliding forward before it;
//   b sticks over the last phase [0.5, 1] but slips -0.3 m/s at t = 1: the
//     last phase splits at 0.75, b sliding backward after it;
//   c sticks with 2e-3 m/s of slip at t = 0 (below the threshold): kept.
TEST(ContactScheduleTest, PointsSlidingAtTheEndsSlideOverTheEndSegments) {
  ContactSamples samples;
  samples.times = {0.0, 0.25, 0.5, 0.75, 1.0};
  samples.knot_samples = {0, 1, 2, 3, 4};
  samples.names = {"a", "b", "c"};
  samples.gaps.assign(3, std::vector<double>(5, 0.0));
  samples.normal_forces.assign(3, std::vector<double>(5, 100.0));
  samples.slips = {{0.4, 0.0, 0.0, 0.0, 0.0},
                   {0.0, 0.0, 0.0, 0.0, -0.3},
                   {2e-3, 0.0, 0.0, 0.0, 0.0}};
  const ScheduledMode stick = ScheduledMode::kSticking;
  const ScheduledMode fwd = ScheduledMode::kSlidingForward;
  const ScheduledMode bwd = ScheduledMode::kSlidingBackward;
  ContactSchedule schedule;
  schedule.boundaries = {0.0, 0.5, 1.0};
  schedule.contacts = samples.names;
  schedule.modes = {{stick, stick, stick}, {stick, stick, stick}};
  const ContactSchedule slid =
      SlideWhereTheEndsSlip(schedule, samples, samples.times, 5e-3);
  EXPECT_EQ(slid.boundaries, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  const std::vector<std::vector<ScheduledMode>> expected = {
      {fwd, stick, stick},
      {stick, stick, stick},
      {stick, stick, stick},
      {stick, bwd, stick}};
  EXPECT_EQ(slid.modes, expected);
  EXPECT_FALSE(ScheduleProblem(slid, samples.times).has_value());
  // End phases of one segment change their mode without a split; a point
  // already sliding there is left as read.
  schedule.boundaries = {0.0, 0.25, 1.0};
  schedule.modes = {{fwd, stick, stick}, {stick, stick, stick}};
  samples.slips[1].back() = 0.0;
  const ContactSchedule kept =
      SlideWhereTheEndsSlip(schedule, samples, samples.times, 5e-3);
  EXPECT_EQ(kept.boundaries, schedule.boundaries);
  EXPECT_EQ(kept.modes, schedule.modes);
  samples.slips[0][0] = -0.4;
  schedule.modes[0][0] = stick;
  const ContactSchedule one =
      SlideWhereTheEndsSlip(schedule, samples, samples.times, 5e-3);
  EXPECT_EQ(one.boundaries, schedule.boundaries);
  EXPECT_EQ(one.modes[0][0], bwd);
}

TEST(ContactScheduleTest, TranscriptionRejectsAScheduleItCannotImpose) {
  TaskSpec task = testing::SlidingBlockTask(
      "trapezoidal", 16, DynamicsForm::kImplicit, kScheduledStrategyName);
  TranscriptionOptions options = task.transcription;
  options.knots = 16;
  options.contact.gap_shift = false;
  std::string why;
  // No schedule.
  EXPECT_FALSE(options.IsValid(*task.model, &why));
  EXPECT_NE(why.find("contact.schedule"), std::string::npos) << why;
  // A schedule with a contact-implicit strategy.
  options.contact.schedule =
      TwoPhases(ScheduledMode::kSlidingForward, ScheduledMode::kSticking);
  options.contact.strategy = "relaxed";
  EXPECT_FALSE(options.IsValid(*task.model, &why));
  EXPECT_NE(why.find("'relaxed'"), std::string::npos) << why;
  // The shifted gap.
  options.contact.strategy = kScheduledStrategyName;
  options.contact.gap_shift = true;
  EXPECT_FALSE(options.IsValid(*task.model, &why));
  EXPECT_NE(why.find("gap_shift"), std::string::npos) << why;
  options.contact.gap_shift = false;
  EXPECT_TRUE(options.IsValid(*task.model, &why)) << why;
  // A boundary off the mesh (16 knots: fractions k / 15).
  options.contact.schedule.boundaries[1] = 0.41;
  EXPECT_FALSE(options.IsValid(*task.model, &why));
  EXPECT_THROW(Transcription(task.model, options), InputError);
}

// The sliding block on 16 knots with the schedule sliding, then sticking
// from knot 6 (0.24 s).
TaskSpec SlideThenStickTask() {
  TaskSpec task = testing::SlidingBlockTask(
      "trapezoidal", 16, DynamicsForm::kImplicit, kScheduledStrategyName);
  task.transcription.contact.gap_shift = false;
  task.transcription.contact.schedule =
      TwoPhases(ScheduledMode::kSlidingForward, ScheduledMode::kSticking);
  return task;
}

// Sliding from 0 to 0.24 s (knot 6 of 16), sticking after: the free
// phase durations move the switch to the stop, v0 / (mu g) = 0.4077 s, and
// the trapezoid reproduces the closed form x = v0 t - mu g t^2 / 2 at
// every knot (x is quadratic and v linear in t on both phases).
TEST(ScheduledStrategyTest, FreePhaseDurationsFindTheClosedFormStop) {
  TaskSpec task = SlideThenStickTask();
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged) << solution.stages.back().result.status;
  const Transcription& transcription = *solution.transcription;
  ASSERT_EQ(transcription.phase_duration_variables().size(), 2u);
  const double stop = kBlockInitialSpeed / (kBlockFriction * kBlockGravity);
  const double sliding =
      solution.z[transcription.phase_duration_variables()[0]];
  EXPECT_NEAR(sliding, stop, 1e-7 * stop);  // s
  EXPECT_NEAR(transcription.Duration(solution.z), 0.6, 1e-12);
  // A smooth NLP: tens of iterations, even from the held guess.
  EXPECT_LT(solution.stages.back().result.iterations, 100);
  for (const TrajectoryPoint& p : solution.trajectory->points()) {
    const double t = std::min(p.time, stop);
    const double x =
        kBlockInitialSpeed * t - 0.5 * kBlockFriction * kBlockGravity * t * t;
    EXPECT_NEAR(p.x[0], x, 1e-7) << "t = " << p.time;  // m
    if (p.time < stop - 1e-9) {
      // Coulomb friction on the cone's edge, against the slip (N).
      EXPECT_NEAR(p.lambda[1], -kBlockFriction * kBlockMass * kBlockGravity,
                  1e-6);
    } else {
      EXPECT_NEAR(p.x[3], 0.0, 1e-7);  // m/s, at rest (Ipopt tol 1e-9)
    }
  }
}

// The closing solve (ContactOptions::close_slack): with a target of 1e-5,
// the weight rho = 100 leaves the mode slack at 4.7e-5, within ten times
// the target, so the next solve fixes the slack at 1e-5 instead of raising
// rho (which reaches the target at rho = 1000, measured): it converges
// from that point, and the free durations still find the stop.
TEST(ScheduledStrategyTest, ClosingSolveFixesTheSlackAtItsTarget) {
  TaskSpec task = SlideThenStickTask();
  task.transcription.contact.strategy = kScheduledElasticStrategyName;
  task.transcription.contact.complementarity_tolerance = 1e-5;
  task.homotopy = {100.0};
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged) << solution.stages.back().result.status;
  ASSERT_EQ(solution.stages.size(), 2u);
  EXPECT_FALSE(solution.stages[0].closing);
  EXPECT_GT(solution.stages[0].complementarity.slack, 1e-5);
  EXPECT_LT(solution.stages[0].complementarity.slack, 1e-4);
  const SolveStage& closing = solution.stages[1];
  EXPECT_TRUE(closing.closing);
  EXPECT_EQ(closing.homotopy, 100.0);
  EXPECT_FALSE(closing.target_missed);
  EXPECT_NEAR(closing.complementarity.slack, 1e-5, 1e-12);
  EXPECT_EQ(solution.converged_stage, 1);
  const Transcription& transcription = *solution.transcription;
  EXPECT_TRUE(transcription.options().contact.close_slack);
  const double stop = kBlockInitialSpeed / (kBlockFriction * kBlockGravity);
  // Mode rows within 1e-5 (m/s on the sticking slip): the stop within
  // about 1e-5 / (mu g) s.
  EXPECT_NEAR(solution.z[transcription.phase_duration_variables()[0]], stop,
              1e-4);
  // summary.json keeps which stage closed.
  const std::string dir = ::testing::TempDir() + "/closing_stage";
  std::filesystem::remove_all(dir);
  WriteSolution(task, solution, dir);
  std::ifstream file(dir + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(file)),
                         std::istreambuf_iterator<char>());
  const SummaryJson read = ParseSolveSummary(text, dir + "/summary.json");
  ASSERT_EQ(read.stages.size(), 2u);
  EXPECT_FALSE(read.stages[0].closing);
  EXPECT_TRUE(read.stages[1].closing);
}

// A closing solve that fails (here infeasible: fixed durations switch at
// 0.24 s, where the block still slides at 0.82 m/s) is recorded as a
// failed closing stage, and the homotopy goes on from the weight before it:
// with a target of 0.1, the slack is 0.49 at rho = 1 (within ten times),
// the closing fails, and rho = 10 and 100 follow from the rho = 1 point,
// their slack still above the target (0.19, 0.13; measured), so the solve
// misses its target.
TEST(ScheduledStrategyTest, FailedClosingLeavesTheHomotopyAtTheStepBefore) {
  TaskSpec task = SlideThenStickTask();
  task.transcription.contact.strategy = kScheduledElasticStrategyName;
  task.transcription.contact.schedule.free_durations = false;
  task.transcription.contact.complementarity_tolerance = 0.1;
  task.homotopy = {1e-2};
  task.ipopt.max_iterations = 300;
  const TaskSolution solution = SolveTask(task);
  EXPECT_FALSE(solution.converged);
  std::vector<double> weights;
  int closings = 0;
  for (const SolveStage& stage : solution.stages) {
    weights.push_back(stage.homotopy);
    if (stage.closing) {
      ++closings;
      EXPECT_FALSE(stage.result.converged);
      EXPECT_EQ(stage.homotopy, 1.0);
    } else {
      EXPECT_TRUE(stage.result.converged) << stage.homotopy;
    }
  }
  EXPECT_EQ(closings, 1);
  EXPECT_EQ(weights, (std::vector<double>{1e-2, 1e-1, 1, 1, 10, 100}));
  EXPECT_TRUE(solution.stages.back().target_missed);
  // The last converged stage is the rho = 100 step, on the layout with a
  // free slack.
  EXPECT_EQ(solution.converged_stage, 5);
  EXPECT_FALSE(solution.transcription->options().contact.close_slack);
  EXPECT_GT(solution.stages.back().complementarity.slack, 0.1);
}

// With the durations fixed at the schedule's (switch at 0.24 s), the block
// cannot be at rest at the switch (it decelerates at mu g at most): the
// NLP is infeasible, which is why the durations are variables by default.
TEST(ScheduledStrategyTest, FixedSwitchOffTheStopIsInfeasible) {
  TaskSpec task = SlideThenStickTask();
  task.transcription.contact.schedule.free_durations = false;
  task.ipopt.max_iterations = 200;
  const TaskSolution solution = SolveTask(task);
  EXPECT_FALSE(solution.converged);
  EXPECT_TRUE(solution.transcription->phase_duration_variables().empty());
}

// A ball drop with a plastic impact: the block falls from 0.5 m moving at
// 1 m/s, flight then sticking from 0.3 s (knot 6 of 13). Closed form: it
// lands at t* = sqrt(2 h / g) = 0.3193 s, x = 1 m/s t*, with velocity (1,
// -sqrt(2 g h)) m/s, and the plastic sticking impact stops it: impulse
// (Lambda_par, Lambda_perp) = (-m 1 m/s, m sqrt(2 g h)) = (-2, 6.264) N s,
// inside the cone (mu = 0.5). Trapezoidal knots are exact on free fall.
// The block released at `height` [m] with `forward` speed [m/s] on 13
// knots over 0.6 s, `schedule` imposed (exact scheduled strategy).
ContactSchedule FlightThenStickAtHalfTime() {
  ContactSchedule schedule =
      TwoPhases(ScheduledMode::kFlight, ScheduledMode::kSticking);
  schedule.boundaries[1] = 0.5;  // a knot of the 13
  return schedule;
}

TaskSpec DroppedBlockTask(double height, double forward,
                          const ContactSchedule& schedule) {
  TaskSpec task = testing::SlidingBlockTask(
      "trapezoidal", 13, DynamicsForm::kImplicit, kScheduledStrategyName);
  Eigen::VectorXd x0(6);
  x0 << 0, height, 0, forward, 0, 0;
  task.transcription.initial_lower = task.transcription.initial_upper = x0;
  task.initial = {x0, x0, x0};
  task.transcription.contact.gap_shift = false;
  task.transcription.contact.schedule = schedule;
  return task;
}

TEST(ScheduledStrategyTest, BallDropLandsThroughAPlasticImpact) {
  constexpr double kHeight = 0.5, kForward = 1.0;  // m, m/s
  const TaskSpec task =
      DroppedBlockTask(kHeight, kForward, FlightThenStickAtHalfTime());
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged) << solution.stages.back().result.status;
  const Transcription& transcription = *solution.transcription;
  const double landing = std::sqrt(2.0 * kHeight / kBlockGravity);  // s
  EXPECT_NEAR(solution.z[transcription.phase_duration_variables()[0]], landing,
              1e-7);
  ASSERT_EQ(transcription.impacts().size(), 1u);
  const int impulses = transcription.impacts()[0].impulses;
  const double scale = transcription.force_scale();  // N per variable unit
  EXPECT_NEAR(scale * solution.z[impulses],
              kBlockMass * std::sqrt(2.0 * kBlockGravity * kHeight),
              1e-6);  // N s
  EXPECT_NEAR(scale * solution.z[impulses + 1], -kBlockMass * kForward,
              1e-6);  // N s
  for (const TrajectoryPoint& p : solution.trajectory->points()) {
    const double t = std::min(p.time, landing);
    EXPECT_NEAR(p.x[0], kForward * t, 1e-7) << "t = " << p.time;  // m
    EXPECT_NEAR(p.x[1], kHeight - 0.5 * kBlockGravity * t * t, 1e-7);
    if (p.time > landing + 1e-9) {
      EXPECT_NEAR(p.x[3], 0.0, 1e-7);  // m/s, at rest after the impact
      EXPECT_NEAR(p.x[4], 0.0, 1e-7);
    }
  }
}

// The block dropped from 0.2 m at 2 m/s forward touches down, slides and
// sticks. Closed form (Coulomb's law for impulses, contact_schedule.h): it
// lands at t1 = sqrt(2h/g) with vertical speed sqrt(2gh) = 1.981 m/s; the
// plastic impact takes that with the normal impulse m sqrt(2gh), whose
// friction impulse -mu m sqrt(2gh) leaves v+ = v0 - mu sqrt(2gh) = 1.0095
// m/s (> 0, so it slides on); it decelerates at mu g and stops at t2 = t1 +
// v+ / (mu g) = 0.4077 s. The schedule's switches at 0.25 and 0.45 s
// (knots) move there with the free phase durations, and it rests at
// x(t1) + v+^2 / (2 mu g).
TEST(ScheduledStrategyTest, BlockTouchesDownSlidesAndSticks) {
  constexpr double kHeight = 0.2, kForward = 2.0;  // m, m/s
  ContactSchedule schedule;
  schedule.boundaries = {0.0, 0.25 / 0.6, 0.45 / 0.6, 1.0};
  schedule.contacts = {"bottom"};
  schedule.modes = {{ScheduledMode::kFlight},
                    {ScheduledMode::kSlidingForward},
                    {ScheduledMode::kSticking}};
  TaskSpec task = DroppedBlockTask(kHeight, kForward, schedule);
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged) << solution.stages.back().result.status;
  const Transcription& transcription = *solution.transcription;
  const double fall_speed = std::sqrt(2.0 * kBlockGravity * kHeight);  // m/s
  const double landing = std::sqrt(2.0 * kHeight / kBlockGravity);     // s
  const double slide = kForward - kBlockFriction * fall_speed;         // m/s
  const double stop = landing + slide / (kBlockFriction * kBlockGravity);
  ASSERT_EQ(transcription.phase_duration_variables().size(), 3u);
  const std::vector<int>& phases = transcription.phase_duration_variables();
  EXPECT_NEAR(solution.z[phases[0]], landing, 1e-6);  // s
  EXPECT_NEAR(solution.z[phases[0]] + solution.z[phases[1]], stop, 1e-6);
  ASSERT_EQ(transcription.impacts().size(), 1u);
  const int impulses = transcription.impacts()[0].impulses;
  const double scale = transcription.force_scale();  // N per variable unit
  EXPECT_NEAR(scale * solution.z[impulses], kBlockMass * fall_speed,
              1e-6);  // N s
  EXPECT_NEAR(scale * solution.z[impulses + 1],
              -kBlockFriction * kBlockMass * fall_speed, 1e-6);  // N s
  for (const TrajectoryPoint& p : solution.trajectory->points()) {
    // Strictly after the landing knot, whose earlier copy holds v-.
    if (p.time <= landing + 1e-9 || p.time > stop + 1e-9) continue;
    const double after = p.time - landing;  // s
    EXPECT_NEAR(p.x[3], slide - kBlockFriction * kBlockGravity * after, 1e-6)
        << "t = " << p.time;  // m/s
    EXPECT_NEAR(p.x[1], 0.0, 1e-7);
  }
  // At rest at x(t1) + v+^2 / (2 mu g) = 0.5077 m.
  const double rest = kForward * landing +
                      slide * slide / (2.0 * kBlockFriction * kBlockGravity);
  EXPECT_NEAR(solution.trajectory->points().back().x[0], rest, 1e-6);  // m
  // A smaller friction impulse inside the cone would slide it further; on
  // the cone's edge it cannot reach 0.55 m.
  task.transcription.final_lower = Eigen::VectorXd::Constant(6, -kInfinity);
  task.transcription.final_upper = Eigen::VectorXd::Constant(6, kInfinity);
  task.transcription.final_lower[0] = 0.55;  // m
  EXPECT_FALSE(SolveTask(task).converged);
}

// trajectory.csv of a plan with an impact keeps both copies of the impact
// knot (v- then v+ at one time) and reads back to the same points and
// segments; the contact samples take the later copy, one sample per knot
// time.
TEST(ScheduledStrategyTest, ImpactKnotCopiesRoundTripThroughTrajectoryCsv) {
  const TaskSpec task = DroppedBlockTask(0.5, 1.0, FlightThenStickAtHalfTime());
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged);
  const CollocationTrajectory& written = *solution.trajectory;
  const std::string csv = TrajectoryPointsCsv(*task.model, written);
  const CollocationTrajectory read = ParseTrajectoryPoints(
      csv, "trajectory.csv", *task.model, FindScheme("trapezoidal"));
  ASSERT_EQ(read.points().size(), written.points().size());
  EXPECT_EQ(read.segment_points(), written.segment_points());
  int impact_copies = 0;
  for (size_t i = 0; i < read.points().size(); ++i) {
    EXPECT_EQ(read.points()[i].x, written.points()[i].x) << i;
    if (i > 0 && read.points()[i].time == read.points()[i - 1].time) {
      ++impact_copies;
      EXPECT_NEAR(read.points()[i - 1].x[4],
                  -std::sqrt(2.0 * kBlockGravity * 0.5), 1e-6);  // v-, m/s
      EXPECT_NEAR(read.points()[i].x[4], 0.0, 1e-7);             // v+
    }
  }
  EXPECT_EQ(impact_copies, 1);
  const ContactSamples samples =
      ReadContactSamples(CsvTable::Parse(csv, "trajectory.csv"));
  EXPECT_EQ(samples.times.size(), written.points().size() - 1);
  EXPECT_EQ(samples.knot_samples.size(), written.knot_times().size());
}

}  // namespace
}  // namespace workbench
