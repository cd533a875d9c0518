// The trajectory schema read back as it was written: a solved block move
// (Hermite-Simpson, knots and midpoints) through trajectory.csv and the
// reader gives the same points, bit for bit (17 significant digits), and
// the same interpolant; a file missing a column names it.

#include "workbench/io/trajectory_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;

class TrajectoryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = LoadTask("block_move");
    solution_ = SolveTask(task_);
    ASSERT_TRUE(solution_.converged);
    // One folder per test: CTest runs them in parallel.
    directory_ =
        fs::path(::testing::TempDir()) / "trajectory_file_test" /
        ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(directory_);
  }

  TaskSpec task_;
  TaskSolution solution_;
  fs::path directory_;
};

TEST_F(TrajectoryFileTest, PointsReadBackExactly) {
  const CollocationTrajectory& written = *solution_.trajectory;
  WriteTrajectoryFiles(*task_.model, written, directory_, 4);
  const CollocationTrajectory read =
      ReadTrajectoryPoints((directory_ / "trajectory.csv").string(),
                           *task_.model, FindScheme("hermite_simpson"));
  ASSERT_EQ(read.points().size(), written.points().size());
  ASSERT_EQ(read.segment_count(), written.segment_count());
  for (size_t i = 0; i < read.points().size(); ++i) {
    const TrajectoryPoint& a = read.points()[i];
    const TrajectoryPoint& b = written.points()[i];
    EXPECT_EQ(a.time, b.time) << i;
    EXPECT_EQ(a.is_knot, b.is_knot) << i;
    EXPECT_EQ(a.x, b.x) << i;
    EXPECT_EQ(a.xdot, b.xdot) << i;
    EXPECT_EQ(a.u, b.u) << i;
  }
  // The interpolant between the points agrees too.
  EXPECT_EQ(read.Evaluate(0.37).x, written.Evaluate(0.37).x);
  // dense.csv: 4 samples per segment and the final time, its own header.
  const CsvTable dense = CsvTable::Read(directory_ / "dense.csv");
  EXPECT_EQ(dense.rows(), 4 * written.segment_count() + 1);
  EXPECT_FALSE(dense.Has("point"));
  EXPECT_EQ(dense.Unit("a.p"), "m/s^2");
}

TEST_F(TrajectoryFileTest, KnotSamplesAreTheKnotRows) {
  WriteTrajectoryFiles(*task_.model, *solution_.trajectory, directory_, 2);
  const KnotSamples knots = ReadKnotSamples(
      (directory_ / "trajectory.csv").string(), *task_.model, "guess.file");
  ASSERT_EQ(static_cast<int>(knots.times.size()), task_.knots.back());
  EXPECT_EQ(knots.times.front(), 0.0);
  EXPECT_DOUBLE_EQ(knots.times.back(), 1.0);
  EXPECT_DOUBLE_EQ(knots.samples.back().x[0], 1.0);  // p at the end, m
}

TEST_F(TrajectoryFileTest, MissingColumnIsNamed) {
  const fs::path path = directory_ / "short.csv";
  std::ofstream(path) << "t [s],point,segment,q.p [m]\n0,knot,0,0\n";
  try {
    ReadTrajectoryPoints(path.string(), *task_.model,
                         FindScheme("hermite_simpson"));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("short.csv:1: key 'v.p'"), std::string::npos)
        << message;
    EXPECT_NE(message.find("model 'double_integrator'"), std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace workbench
