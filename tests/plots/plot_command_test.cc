// `workbench plot` end to end on a small result solved in the test (the
// pendulum swing-up at 11 knots, a fraction of a second): the figure files
// exist and are valid PNG / SVG / GIF (magic bytes, non-trivial size),
// optional tables are plotted when present and noted when absent, and bad
// input stops with one line, exit code 2 and nothing written.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"

namespace workbench::testing {
namespace {

namespace fs = std::filesystem;

class PlotCommandTest : public WorkbenchCommandTest {
 protected:
  // Solves the pendulum swing-up into dir_/result.
  fs::path SolvePendulum() {
    const fs::path result = dir_ / "result";
    const RunResult solve = Workbench({"solve", "pendulum_swing_up", "--knots",
                                       "11", "--out", result.string()});
    EXPECT_EQ(solve.exit_code, 0) << solve.err;
    return result;
  }
};

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

TEST_F(PlotCommandTest, WritesValidPngAndGifFigures) {
  const fs::path result = SolvePendulum();
  const RunResult plot = Workbench({"plot", result.string()});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const fs::path figures = result / "figures";
  for (const char* name : {"stick_frames", "contact_modes", "contact_forces",
                           "positions", "velocities", "controls"}) {
    const fs::path file = figures / (std::string(name) + ".png");
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_GT(fs::file_size(file), 5000u) << file;
    EXPECT_TRUE(StartsWith(ReadTextFile(file), "\x89PNG\r\n\x1a\n")) << file;
    EXPECT_NE(plot.out.find("wrote " + file.string()), std::string::npos);
  }
  const fs::path gif = figures / "motion.gif";
  ASSERT_TRUE(fs::exists(gif));
  EXPECT_TRUE(StartsWith(ReadTextFile(gif), "GIF89a"));
  EXPECT_GT(fs::file_size(gif), 10000u);
  // Absent analysis tables are noted, not errors; no temporary files left.
  EXPECT_NE(plot.out.find("note: collocation_error skipped: no errors.csv"),
            std::string::npos)
      << plot.out;
  EXPECT_NE(plot.out.find("note: replay_drift skipped"), std::string::npos);
  EXPECT_NE(plot.out.find("note: refinement skipped"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(figures)) {
    const std::string file = entry.path().filename().string();
    EXPECT_FALSE(file.ends_with(".tmp") || StartsWith(file, ".")) << file;
  }
}

TEST_F(PlotCommandTest, WritesSvgAndPlotsAnalysisTablesWhenPresent) {
  const fs::path result = SolvePendulum();
  // Tables in the layout `workbench analyze` and mesh refinement write,
  // with made-up values: what is checked is that they are drawn.
  std::ofstream(result / "errors.csv")
      << "segment,t_start [s],t_end [s],eta.q.theta [rad],"
         "eta.v.theta [rad/s],relative_eta.q.theta [-],quadrature_converged\n"
         "0,0,1,1e-3,2e-2,1e-4,true\n1,1,2,3e-5,4e-3,2e-6,true\n";
  std::ofstream(result / "replay.csv")
      << "t [s],drift.q.theta [rad],drift.v.theta [rad/s]\n"
         "0,0,0\n1,1e-6,1e-5\n2,1e-4,1e-3\n";
  std::ofstream(result / "rollout.csv")
      << "t [s],drift.q.theta [rad],drift.v.theta [rad/s]\n"
         "0,0,0\n1,1e-3,1e-2\n2,1e-1,1\n";
  std::ofstream(result / "refinement.csv")
      << "pass,knots,max_eta,max_drift,iterations,status,wall_time_s\n"
         "0,11,0.1,0.2,12,Solve_Succeeded,0.1\n"
         "1,21,0.01,0.03,9,Solve_Succeeded,0.2\n";
  const RunResult plot =
      Workbench({"plot", result.string(), "--format", "svg", "--no-animation"});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const fs::path figures = result / "figures";
  for (const char* name :
       {"stick_frames", "contact_modes", "positions", "collocation_error",
        "errors_relative_eta", "replay_drift", "rollout_drift", "refinement"}) {
    const fs::path file = figures / (std::string(name) + ".svg");
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::string svg = ReadTextFile(file);
    EXPECT_NE(svg.find("<svg"), std::string::npos) << file;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << file;
    EXPECT_GT(svg.size(), 5000u) << file;
  }
  // Labels with units reach the file.
  EXPECT_NE(ReadTextFile(figures / "collocation_error.svg").find("eta [rad/s]"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(figures / "motion.gif"));
  EXPECT_NE(plot.out.find("note: motion.gif skipped"), std::string::npos);
}

TEST_F(PlotCommandTest, BadInputStopsWithOneLineAndWritesNothing) {
  const RunResult missing = Workbench({"plot", (dir_ / "nowhere").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(Lines(missing.err).size(), 1u) << missing.err;
  EXPECT_NE(missing.err.find((dir_ / "nowhere").string()), std::string::npos);

  const fs::path result = SolvePendulum();
  const RunResult format =
      Workbench({"plot", result.string(), "--format", "jpeg"});
  EXPECT_EQ(format.exit_code, 2);
  EXPECT_NE(format.err.find("--format"), std::string::npos) << format.err;

  // A dense.csv without the pendulum's angle column.
  const std::string dense = ReadTextFile(result / "dense.csv");
  std::string renamed = dense;
  renamed.replace(renamed.find("q.theta [rad]"), 13, "q.phi [rad]");
  std::ofstream(result / "dense.csv") << renamed;
  const RunResult column = Workbench({"plot", result.string()});
  EXPECT_EQ(column.exit_code, 2);
  EXPECT_EQ(Lines(column.err).size(), 1u) << column.err;
  EXPECT_NE(column.err.find("dense.csv"), std::string::npos) << column.err;
  EXPECT_NE(column.err.find("q.theta"), std::string::npos) << column.err;

  fs::remove(result / "dense.csv");
  const RunResult file = Workbench({"plot", result.string()});
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_NE(file.err.find("dense.csv"), std::string::npos) << file.err;
  EXPECT_FALSE(fs::exists(result / "figures"));
}

TEST_F(PlotCommandTest, MissingGnuplotIsAClearError) {
  const fs::path result = SolvePendulum();
  ::setenv("WORKBENCH_GNUPLOT", (dir_ / "no_gnuplot_here").c_str(), 1);
  const RunResult plot = Workbench({"plot", result.string()});
  ::unsetenv("WORKBENCH_GNUPLOT");
  EXPECT_NE(plot.exit_code, 0);
  EXPECT_NE(plot.exit_code, 2);  // not bad input: a missing tool
  EXPECT_NE(plot.err.find("gnuplot"), std::string::npos) << plot.err;
  EXPECT_FALSE(fs::exists(result / "figures"));
}

}  // namespace
}  // namespace workbench::testing
