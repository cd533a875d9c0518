// Task-file keys of mesh refinement: [refine] (tol, strategy, max_passes,
// max_knots, max_new_knots, max_degree, reentry, retry, absolute_tol,
// replay_horizon) and
// the path bounds
// [bounds] lower / upper that the Bryson-Denham task needs (p <= 1/9 m at
// every point).
// Bad values stop with one line naming the file, line and key.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "workbench/common/input_error.h"
#include "workbench/meshrefine/refine_loop.h"
#include "workbench/task/task.h"

namespace workbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A block-move task (double integrator, p from 0 to 1 m) plus `extra`.
std::string BlockMove(const std::string& extra) {
  return "name = \"t\"\nmodel = \"double_integrator\"\n"
         "[horizon]\nduration = 1.0\n"
         "[initial]\nq = { p = 0.0 }\nv = { p = 0.0 }\n"
         "[final]\nq = { p = 1.0 }\nv = { p = 0.0 }\n" +
         extra;
}

TEST(RefineTaskFileTest, DefaultsWithoutARefineSection) {
  const TaskSpec task = ParseTask(BlockMove(""), "t.toml");
  EXPECT_DOUBLE_EQ(task.refine.tol, 1e-3);
  EXPECT_EQ(task.refine.strategy, "hp");
  EXPECT_EQ(task.refine.max_passes, 8);
  EXPECT_EQ(task.refine.max_knots, 2000);
  EXPECT_EQ(task.refine.max_new_knots, 0);  // no limit
  EXPECT_EQ(task.refine.max_degree, 9);
  EXPECT_TRUE(task.refine.retry);
  EXPECT_TRUE(task.refine.absolute_tol.empty());        // the relative tol
  EXPECT_EQ(task.transcription.state_lower.size(), 0);  // the model's
}

TEST(RefineTaskFileTest, AbsoluteBoundsPerStateUnit) {
  const TaskSpec task = ParseTask(
      BlockMove("[refine]\nabsolute_tol = { m = 1e-4, \"m/s\" = 2e-3 }\n"),
      "t.toml");
  ASSERT_EQ(task.refine.absolute_tol.size(), 2u);
  EXPECT_DOUBLE_EQ(task.refine.absolute_tol.at("m"), 1e-4);
  EXPECT_DOUBLE_EQ(task.refine.absolute_tol.at("m/s"), 2e-3);
  EXPECT_EQ(meshrefine::RefineOptions::FromTask(task).absolute_tolerance,
            task.refine.absolute_tol);
}

TEST(RefineTaskFileTest, ReplayHorizon) {
  const TaskSpec plain = ParseTask(BlockMove(""), "t.toml");
  EXPECT_EQ(plain.refine.replay_horizon, 0.0);  // no replay goal
  const TaskSpec task =
      ParseTask(BlockMove("[refine]\nreplay_horizon = 0.25\n"), "t.toml");
  EXPECT_DOUBLE_EQ(task.refine.replay_horizon, 0.25);
  EXPECT_DOUBLE_EQ(meshrefine::RefineOptions::FromTask(task).replay_horizon,
                   0.25);
}

TEST(RefineTaskFileTest, RefineKeys) {
  const TaskSpec task =
      ParseTask(BlockMove("[refine]\ntol = 1e-5\nstrategy = \"uniform\"\n"
                          "max_passes = 3\nmax_knots = 300\nmax_degree = 6\n"
                          "max_new_knots = 12\nretry = false\n"),
                "t.toml");
  EXPECT_DOUBLE_EQ(task.refine.tol, 1e-5);
  EXPECT_EQ(task.refine.strategy, "uniform");
  EXPECT_EQ(task.refine.max_passes, 3);
  EXPECT_EQ(task.refine.max_knots, 300);
  EXPECT_EQ(task.refine.max_degree, 6);
  EXPECT_EQ(task.refine.max_new_knots, 12);
  EXPECT_EQ(meshrefine::RefineOptions::FromTask(task).settings.max_new_knots,
            12);
  EXPECT_FALSE(task.refine.retry);
  EXPECT_FALSE(meshrefine::RefineOptions::FromTask(task).retry_failed_passes);
}

TEST(RefineTaskFileTest, ReentryIsOneOfTheHomotopyValues) {
  EXPECT_EQ(ParseTask(BlockMove(""), "t.toml").refine.reentry, 0.0);
  const TaskSpec task = ParseTask(
      BlockMove("[contact]\nstrategy = \"relaxed\"\nhomotopy = [0.1, 0.01, "
                "1e-4]\n[refine]\nreentry = 0.01\n"),
      "t.toml");
  EXPECT_DOUBLE_EQ(task.refine.reentry, 0.01);
  EXPECT_EQ(meshrefine::RefineOptions::FromTask(task).homotopy,
            HomotopyPlan::kReentryThenAll);
}

TEST(RefineTaskFileTest, PathBounds) {
  // Out and back (the final p = 0 m lies within p <= 1/9 m).
  const TaskSpec task = ParseTask(
      "name = \"t\"\nmodel = \"double_integrator\"\n"
      "[horizon]\nduration = 1.0\n"
      "[initial]\nq = { p = 0.0 }\nv = { p = 1.0 }\n"
      "[final]\nq = { p = 0.0 }\nv = { p = -1.0 }\n"
      "[bounds]\nupper = { p = \"1/9\" }\nlower = { \"v.p\" = -2 }\n",
      "t.toml");
  ASSERT_EQ(task.transcription.state_upper.size(), 2);
  EXPECT_DOUBLE_EQ(task.transcription.state_upper[0], 1.0 / 9.0);  // m
  EXPECT_EQ(task.transcription.state_upper[1], kInf);
  EXPECT_EQ(task.transcription.state_lower[0], -kInf);
  EXPECT_DOUBLE_EQ(task.transcription.state_lower[1], -2.0);  // m/s
  // The shipped Bryson-Denham task uses the same key.
  const TaskSpec bryson = LoadTask("bryson_denham");
  EXPECT_DOUBLE_EQ(bryson.transcription.state_upper[0], 1.0 / 9.0);
  EXPECT_DOUBLE_EQ(bryson.transcription.objective.control_weight, 0.5);
  EXPECT_DOUBLE_EQ(bryson.refine.tol, 1e-6);
}

struct BadCase {
  std::string name, extra;
  int line;
  std::string key, detail;
};

class BadRefineKeyTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadRefineKeyTest, ThrowsOneLineInputError) {
  const BadCase& c = GetParam();
  try {
    ParseTask(BlockMove(c.extra), "bad.toml");
    FAIL() << "no InputError for:\n" << c.extra;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind("bad.toml:" + std::to_string(c.line) + ": ", 0), 0u)
        << message;
    const size_t key = message.find("key '" + c.key + "': ");
    EXPECT_NE(key, std::string::npos) << message;
    EXPECT_NE(message.find("expected", key), std::string::npos) << message;
    EXPECT_NE(message.find(c.detail), std::string::npos) << message;
  }
}

// Line numbers: the block-move text has 10 lines; `extra` starts at 11.
INSTANTIATE_TEST_SUITE_P(
    TaskFile, BadRefineKeyTest,
    ::testing::Values(
        BadCase{"UnknownStrategy", "[refine]\nstrategy = \"bisect\"\n", 12,
                "refine.strategy", "uniform, h, hp"},
        BadCase{"ZeroTolerance", "[refine]\ntol = 0.0\n", 12, "refine.tol",
                "positive"},
        BadCase{"DegreeTooHigh", "[refine]\nmax_degree = 10\n", 12,
                "refine.max_degree", "1..9"},
        BadCase{"NoPasses", "[refine]\nmax_passes = 0\n", 12,
                "refine.max_passes", "1..1000"},
        BadCase{"NoNewKnots", "[refine]\nmax_new_knots = 0\n", 12,
                "refine.max_new_knots", "knots"},
        BadCase{"UnknownRefineKey", "[refine]\nmerge = true\n", 12,
                "refine.merge", "max_degree"},
        BadCase{"RetryNotABoolean", "[refine]\nretry = 1\n", 12, "refine.retry",
                "true or false"},
        BadCase{"AbsoluteBoundForAUnitNotInTheState",
                "[refine]\nabsolute_tol = { m = 1e-4, \"m/s\" = 1e-3, rad = "
                "1e-3 }\n",
                12, "refine.absolute_tol.rad", "m/s"},
        BadCase{"AbsoluteBoundMissingForAStateUnit",
                "[refine]\nabsolute_tol = { m = 1e-4 }\n", 12,
                "refine.absolute_tol", "missing 'm/s'"},
        BadCase{"AbsoluteBoundNotPositive",
                "[refine]\nabsolute_tol = { m = 0.0, \"m/s\" = 1e-3 }\n", 12,
                "refine.absolute_tol.m", "m"},
        BadCase{"ReplayHorizonNotPositive", "[refine]\nreplay_horizon = 0.0\n",
                12, "refine.replay_horizon", "s"},
        BadCase{"AbsoluteBoundsNotATable", "[refine]\nabsolute_tol = 1e-3\n",
                12, "refine.absolute_tol", "table"},
        BadCase{"ReentryWithoutHomotopy", "[refine]\nreentry = 1e-3\n", 12,
                "refine.reentry", "homotopy"},
        BadCase{"ReentryNotAHomotopyValue",
                "[contact]\nhomotopy = [0.1, 0.01]\n[refine]\nreentry = "
                "0.05\n",
                14, "refine.reentry", "0.05"},
        BadCase{"BoundsCrossed",
                "[bounds]\nlower = { p = 2.0 }\nupper = { p = 1.5 }\n", 13,
                "bounds.upper.p", "lower <= upper"},
        BadCase{"BoundsExcludeTheStart", "[bounds]\nlower = { p = 0.5 }\n", 12,
                "bounds.lower.p", "the initial box"},
        BadCase{"BoundsUnknownEntry", "[bounds]\nupper = { x = 1.0 }\n", 12,
                "bounds.upper.x", "unknown state entry"},
        BadCase{"BoundsNotANumber", "[bounds]\nupper = { p = \"high\" }\n", 12,
                "bounds.upper.p", "expected"}),
    [](const ::testing::TestParamInfo<BadCase>& param) {
      return param.param.name;
    });

}  // namespace
}  // namespace workbench
