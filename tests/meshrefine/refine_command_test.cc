// `workbench refine TASK ...`: the result folder and refinement.csv it
// writes, its exit codes (0 tolerance reached, 3 not reached or a solver
// failure, 2 bad input with nothing written), the [refine] keys of a task
// file as defaults of the flags.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"
#include "workbench/io/csv_table.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;
using testing::ReadTextFile;
using testing::RunResult;

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class RefineCommandTest : public testing::WorkbenchCommandTest {
 protected:
  // Solves the pendulum swing-up on 11 knots into dir_/solved.
  fs::path SolvePendulum() {
    const fs::path solved = dir_ / "solved";
    EXPECT_EQ(Workbench({"solve", "pendulum_swing_up", "--knots", "11", "--out",
                         solved.string()})
                  .exit_code,
              0);
    return solved;
  }
  // Solves the block move on 5 knots into dir_/block.
  fs::path SolveBlockMove() {
    const fs::path block = dir_ / "block";
    EXPECT_EQ(Workbench({"solve", "block_move", "--knots", "5", "--out",
                         block.string()})
                  .exit_code,
              0);
    return block;
  }
  // `args` fail as an input error: exit 2, one stderr line containing
  // `text`, and `unwritten` not created.
  void ExpectInputError(const std::vector<std::string>& args,
                        const std::string& text, const fs::path& unwritten) {
    const RunResult run = Workbench(args);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
    EXPECT_NE(run.err.find(text), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(unwritten));
  }
  // The rows of refinement.csv of a two-pass h refinement of the pendulum
  // swing-up (or the task file `task`) from 11 knots with `flags` added,
  // written to dir_/name.
  std::vector<std::string> RefinePendulum(
      const std::string& name, std::vector<std::string> flags,
      const std::string& task = "pendulum_swing_up") {
    std::vector<std::string> args = {"refine",
                                     task,
                                     "--knots",
                                     "11",
                                     "--tol",
                                     "1e-3",
                                     "--strategy",
                                     "h",
                                     "--max-passes",
                                     "2",
                                     "--no-replay",
                                     "--out",
                                     (dir_ / name).string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const RunResult run = Workbench(args);
    EXPECT_NE(run.exit_code, 2) << run.err;
    return Lines(dir_ / name / "refinement.csv");
  }
};

TEST_F(RefineCommandTest, BlockMoveReachesTheTolerance) {
  const fs::path out = dir_ / "out";
  const RunResult run =
      Workbench({"refine", "block_move", "--scheme", "trapezoidal", "--tol",
                 "1e-6", "--strategy", "hp", "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  for (const char* file :
       {"trajectory.csv", "dense.csv", "summary.json", "refinement.csv"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  const std::vector<std::string> rows = Lines(out / "refinement.csv");
  ASSERT_EQ(rows.size(), 3u);  // header, the trapezoidal and the HS pass
  EXPECT_EQ(rows[1].rfind("0,initial,trapezoidal,11,10,44,1:10,", 0), 0u)
      << rows[1];
  EXPECT_EQ(rows[2].rfind("1,hp,hermite_simpson,11,10,84,1:10,", 0), 0u)
      << rows[2];
  EXPECT_NE(ReadTextFile(out / "summary.json").find("hermite_simpson"),
            std::string::npos);
  EXPECT_NE(run.out.find("tolerance reached"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" m (relative"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" m/s (relative"), std::string::npos) << run.out;
}

TEST_F(RefineCommandTest, UnreachedToleranceExitsThree) {
  const fs::path out = dir_ / "out";
  const RunResult run =
      Workbench({"refine", "block_move", "--scheme", "trapezoidal", "--tol",
                 "1e-14", "--strategy", "uniform", "--max-passes", "2",
                 "--no-replay", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("pass budget used up"), std::string::npos) << run.out;
  const std::vector<std::string> rows = Lines(out / "refinement.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NE(rows[2].find(",off,"), std::string::npos) << rows[2];
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
}

TEST_F(RefineCommandTest, TaskFileRefineSectionSetsTheDefaults) {
  const fs::path task = dir_ / "move.toml";
  std::ofstream(task)
      << "name = \"move\"\nmodel = \"double_integrator\"\n"
         "[horizon]\nduration = 1.0\n[mesh]\nknots = 6\n"
         "[initial]\nq = { p = 0.0 }\nv = { p = 0.0 }\n"
         "[final]\nq = { p = 1.0 }\nv = { p = 0.0 }\n"
         "[refine]\ntol = 1e-9\nstrategy = \"uniform\"\nmax_passes = 2\n";
  const fs::path out = dir_ / "out";
  const RunResult run = Workbench(
      {"refine", task.string(), "--no-replay", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 3) << run.out << run.err;
  const std::vector<std::string> rows = Lines(out / "refinement.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].rfind("1,uniform,trapezoidal,11,10,", 0), 0u) << rows[2];
}

// The column `name` of the data rows of a CSV whose first row names them.
std::vector<std::string> Column(const std::vector<std::string>& rows,
                                const std::string& name) {
  auto split = [](const std::string& line) {
    return SplitCsvRecord(line, "refinement.csv", 0);
  };
  const std::vector<std::string> header = split(rows.at(0));
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  std::vector<std::string> column;
  for (size_t r = 1; r < rows.size() && it != header.end(); ++r) {
    column.push_back(split(rows[r]).at(it - header.begin()));
  }
  return column;
}

// --warm-start DIR: pass 0 starts from a converged result on the same mesh
// instead of the task's guess, so it needs fewer Ipopt iterations than the
// cold pass 0 of the same refinement, and the passes after it see the same
// mesh and error (the same optimum, to Ipopt's tolerance).
TEST_F(RefineCommandTest, WarmStartFromAResultShortensPassZero) {
  const fs::path solved = SolvePendulum();
  const std::vector<std::string> cold_rows = RefinePendulum("cold", {});
  const std::vector<std::string> warm_rows =
      RefinePendulum("warm", {"--warm-start", solved.string()});
  ASSERT_EQ(cold_rows.size(), 3u);
  ASSERT_EQ(warm_rows.size(), 3u);
  const std::vector<std::string> cold_its = Column(cold_rows, "iterations");
  const std::vector<std::string> warm_its = Column(warm_rows, "iterations");
  EXPECT_LT(std::stoi(warm_its[0]), std::stoi(cold_its[0]));
  EXPECT_EQ(Column(warm_rows, "knots"), Column(cold_rows, "knots"));
  const std::vector<std::string> cold_eta =
      Column(cold_rows, "max_relative_eta [-]");
  const std::vector<std::string> warm_eta =
      Column(warm_rows, "max_relative_eta [-]");
  EXPECT_NEAR(std::stod(warm_eta[0]), std::stod(cold_eta[0]),
              1e-3 * std::stod(cold_eta[0]));

  // A result of another model is an input error naming the flag.
  const fs::path out = dir_ / "bad";
  ExpectInputError({"refine", "pendulum_swing_up", "--warm-start",
                    SolveBlockMove().string(), "--out", out.string()},
                   "--warm-start", out);
}

// --from DIR: pass 0 is the given converged result itself, not solved
// again: its row reports the iterations summary.json records for the solve
// that produced it, and its error is that of the cold pass 0 (the same
// deterministic solve of the same task).
TEST_F(RefineCommandTest, FromAResultIsPassZero) {
  const fs::path solved = SolvePendulum();
  const std::string summary = ReadTextFile(solved / "summary.json");
  const std::vector<std::string> cold_rows = RefinePendulum("cold", {});
  const std::vector<std::string> from_rows =
      RefinePendulum("from", {"--from", solved.string()});
  ASSERT_EQ(from_rows.size(), 3u);
  ASSERT_EQ(cold_rows.size(), 3u);
  const std::string iterations = Column(from_rows, "iterations")[0];
  EXPECT_NE(summary.find("\"iterations\": " + iterations), std::string::npos)
      << iterations << " not in " << summary;
  EXPECT_EQ(Column(from_rows, "max_relative_eta [-]"),
            Column(cold_rows, "max_relative_eta [-]"));
  EXPECT_EQ(Column(from_rows, "knots"), Column(cold_rows, "knots"));
}

// --from DIR refines as the solve in memory does, to the last digit: a
// pass read back from its files has its mesh rebuilt from its knot times,
// and the pass in memory refines that mesh too. On a 3 s horizon the
// task's knot fractions times T and back differ from them by an ulp (on
// the shipped 2 s, a power of two, they do not), enough for the refined
// passes to part.
TEST_F(RefineCommandTest, FromAResultRefinesAsTheSolveInMemory) {
  const fs::path task = dir_ / "swing_3s.toml";
  std::string text = ReadTextFile(fs::path(WORKBENCH_TEST_SOURCE_DIR) /
                                  "workbench/tasks/pendulum_swing_up.toml");
  text.replace(text.find("duration = 2.0"), 14, "duration = 3.0");
  std::ofstream(task) << text;
  const fs::path solved = dir_ / "solved_3s";
  ASSERT_EQ(Workbench({"solve", task.string(), "--knots", "11", "--out",
                       solved.string()})
                .exit_code,
            0);
  const std::vector<std::string> cold_rows =
      RefinePendulum("cold_3s", {}, task.string());
  const std::vector<std::string> from_rows =
      RefinePendulum("from_3s", {"--from", solved.string()}, task.string());
  ASSERT_EQ(cold_rows.size(), 3u);
  ASSERT_EQ(from_rows.size(), 3u);
  for (const char* column :
       {"knots", "iterations", "objective", "max_relative_eta [-]"}) {
    EXPECT_EQ(Column(from_rows, column)[1], Column(cold_rows, column)[1])
        << column;
  }
  for (const char* file : {"trajectory.csv", "multipliers.csv"}) {
    EXPECT_EQ(ReadTextFile(dir_ / "from_3s" / file),
              ReadTextFile(dir_ / "cold_3s" / file))
        << file;
  }
}

TEST_F(RefineCommandTest, FromErrors) {
  const fs::path out = dir_ / "out";
  // A result that did not converge (Ipopt stopped after 2 iterations).
  const fs::path task = dir_ / "short.toml";
  std::string text = ReadTextFile(fs::path(WORKBENCH_TEST_SOURCE_DIR) /
                                  "workbench/tasks/pendulum_swing_up.toml");
  text.replace(text.find("max_iter = 1000"), 15, "max_iter = 2");
  std::ofstream(task) << text;
  const fs::path stopped = dir_ / "stopped";
  ASSERT_EQ(Workbench({"solve", task.string(), "--knots", "11", "--out",
                       stopped.string()})
                .exit_code,
            3);
  ExpectInputError({"refine", "pendulum_swing_up", "--from", stopped.string(),
                    "--out", out.string()},
                   "expected a converged result", out);
  // Another horizon: the block move lasts 1 s, a 7.5 s copy of it does not
  // fit.
  const fs::path block = SolveBlockMove();
  const fs::path longer = dir_ / "longer.toml";
  std::string block_text = ReadTextFile(fs::path(WORKBENCH_TEST_SOURCE_DIR) /
                                        "workbench/tasks/block_move.toml");
  const size_t at = block_text.find("duration = ");
  ASSERT_NE(at, std::string::npos);
  block_text.replace(at, block_text.find('\n', at) - at, "duration = 7.5");
  std::ofstream(longer) << block_text;
  ExpectInputError({"refine", longer.string(), "--from", block.string(),
                    "--out", out.string()},
                   "horizon", out);
  ExpectInputError({"refine", "block_move", "--from", block.string(),
                    "--warm-start", block.string(), "--out", out.string()},
                   "not both", out);
}

// --schedule: a schedule.csv checked before anything is solved, against
// the flags, the model's contact points and the task's horizon (the
// perturbation task: walker, 2 s).
TEST_F(RefineCommandTest, ScheduleErrors) {
  const fs::path out = dir_ / "out";
  auto write = [&](const std::string& name, const std::string& rows) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << "phase,t_start [s],t_end [s],mode.toe_r\n" << rows;
    return path.string();
  };
  const std::string good =
      write("good.csv", "0,0,0.5,sticking\n1,0.5,2,flight\n");
  ExpectInputError(
      {"refine", "perturbation", "--schedule", good, "--out", out.string()},
      "expected --polish with it", out);
  const std::string bad_mode =
      write("bad_mode.csv", "0,0,0.5,sticking\n1,0.5,2,hovering\n");
  ExpectInputError({"refine", "perturbation", "--polish", "--schedule",
                    bad_mode, "--out", out.string()},
                   bad_mode + ":3: key 'mode.toe_r'", out);
  const std::string short_horizon =
      write("short.csv", "0,0,0.5,sticking\n1,0.5,1.5,flight\n");
  ExpectInputError({"refine", "perturbation", "--polish", "--schedule",
                    short_horizon, "--out", out.string()},
                   "key 't_end': expected the last phase to end at the task's "
                   "horizon 2 s",
                   out);
  const fs::path nose = dir_ / "nose.csv";
  std::ofstream(nose)
      << "phase,t_start [s],t_end [s],mode.nose\n0,0,2,flight\n";
  ExpectInputError({"refine", "perturbation", "--polish", "--schedule",
                    nose.string(), "--out", out.string()},
                   "key 'mode.nose': expected a contact point of model walker",
                   out);
  ExpectInputError({"refine", "perturbation", "--polish", "--schedule",
                    (dir_ / "absent.csv").string(), "--out", out.string()},
                   "absent.csv", out);
}

TEST_F(RefineCommandTest, BadInputWritesNothing) {
  const fs::path out = dir_ / "out";
  const std::vector<std::vector<std::string>> cases = {
      {"--strategy", "bisect"},
      {"--tol", "nan"},
      {"--tol", "-1"},
      {"--max-passes", "0"},
      {"--max-degree", "12"},
      {"--knots", "1"},
      {"--scheme", "euler"},
      {"--degree", "0"},
      {"--max-new-knots", "0"},
      {"--absolute-tol", "m=abc"},
      {"--absolute-tol", "m=1e-5,m=1e-4"},
      {"--absolute-tol", "m=1e-5"},                    // no bound for m/s
      {"--absolute-tol", "m=1e-5,m/s=1e-4,rad=1e-3"},  // no rad row
      {"--absolute-tol", "m=1e-5,m/s=1e-4", "--tol", "1e-3"},
      {"--replay-horizon", "0"},
      {"--replay-horizon", "nan"},
      {"--replay-horizon", "0.5", "--no-replay"},
      {"--replay-horizon", "5"},  // longer than the 1 s horizon
      {"--reentry", "1e-3"}};     // block_move has no homotopy
  for (const std::vector<std::string>& flags : cases) {
    std::vector<std::string> args = {"refine", "block_move"};
    args.insert(args.end(), flags.begin(), flags.end());
    args.insert(args.end(), {"--out", out.string()});
    const RunResult run = Workbench(args);
    EXPECT_EQ(run.exit_code, 2)
        << flags[0] << " " << flags[1] << ": " << run.out << run.err;
    EXPECT_EQ(run.err.rfind("error: ", 0), 0u) << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
    EXPECT_NE(run.err.find("expected"), std::string::npos) << run.err;
    EXPECT_EQ(run.out, "") << flags[0] << ": the banner came before the error";
    EXPECT_FALSE(fs::exists(out)) << flags[0];
  }
  const RunResult missing = Workbench({"refine", "no_such_task"});
  EXPECT_EQ(missing.exit_code, 2);
}

}  // namespace
}  // namespace workbench
