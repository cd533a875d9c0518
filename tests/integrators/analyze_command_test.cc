// `workbench analyze RESULT_DIR` and the result reader behind it
// (workbench/task/result_folder.h).
//
// References: the reader against the in-memory solution it was written from
// (WriteSolution prints 17 significant digits, so the interpolants must
// agree to round-off), the command's tables (errors.csv, phases.csv)
// against the library calls on the same solution, and the input-error contract
// (one line, exit 2, nothing written).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"
#include "workbench/analysis/contact_phases.h"
#include "workbench/common/file_output.h"
#include "workbench/integrators/collocation_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;
using testing::ReadTextFile;
using testing::RunResult;

struct SchemeCase {
  std::string scheme;
  int degree;
};

const std::vector<SchemeCase> kSchemes = {{"backward_euler", 1},
                                          {"trapezoidal", 1},
                                          {"trapezoidal_2nd", 1},
                                          {"hermite_simpson", 1},
                                          {"hermite_simpson_compressed", 1},
                                          {"hermite_simpson_2nd", 1},
                                          {"radau", 1},
                                          {"radau", 3}};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) lines.push_back(line);
  return lines;
}

TEST(ResultReaderTest, ReadsBackWhatWriteSolutionWrote) {
  const fs::path dir = fs::temp_directory_path() / ("workbench_result_reader_" +
                                                    std::to_string(::getpid()));
  for (const SchemeCase& c : kSchemes) {
    TaskSpec task = LoadTask("pendulum_swing_up");
    task.knots = {7};
    task.transcription.scheme = c.scheme;
    task.transcription.degree = c.degree;
    const TaskSolution solution = SolveTask(task);
    ASSERT_TRUE(solution.converged) << c.scheme;
    fs::remove_all(dir);
    WriteSolution(task, solution, dir.string());
    const SolveResult read = ReadSolveResult(dir.string());
    EXPECT_EQ(read.scheme, c.scheme);
    // The stages' CPU times and task objectives come back too.
    ASSERT_EQ(read.stages.size(), solution.stages.size());
    for (size_t i = 0; i < read.stages.size(); ++i) {
      EXPECT_DOUBLE_EQ(read.stages[i].result.cpu_time,
                       solution.stages[i].result.cpu_time);
      EXPECT_DOUBLE_EQ(read.stages[i].complementarity.objective_term,
                       solution.stages[i].complementarity.objective_term);
    }
    EXPECT_TRUE(read.converged);
    EXPECT_TRUE(read.notes.empty());
    const CollocationTrajectory& original = *solution.trajectory;
    const CollocationTrajectory& back = *read.trajectory;
    ASSERT_EQ(back.segment_count(), original.segment_count());
    EXPECT_EQ(back.degrees(), original.degrees());
    for (int s = 0; s < original.segment_count(); ++s) {
      EXPECT_DOUBLE_EQ(back.knot_times()[s], original.knot_times()[s]);
      for (double tau : {0.0, 0.17, 0.5, 0.83, 1.0}) {
        const double t =
            original.knot_times()[s] +
            tau * (original.knot_times()[s + 1] - original.knot_times()[s]);
        const TrajectorySample a = original.EvaluateOnSegment(s, t);
        const TrajectorySample b = back.EvaluateOnSegment(s, t);
        EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), 1e-13) << c.scheme;
        EXPECT_LE((a.xdot - b.xdot).cwiseAbs().maxCoeff(), 1e-12) << c.scheme;
        EXPECT_LE((a.u - b.u).cwiseAbs().maxCoeff(), 1e-12) << c.scheme;
      }
    }
    const auto ea =
        integrators::ComputeCollocationErrors(*task.model, original);
    const auto eb =
        integrators::ComputeCollocationErrors(*read.task.model, back);
    for (size_t s = 0; s < ea.size(); ++s) {
      EXPECT_LE((ea[s].eta - eb[s].eta).cwiseAbs().maxCoeff(),
                1e-10 * (1 + ea[s].eta.maxCoeff()))
          << c.scheme;
    }
  }
  fs::remove_all(dir);
}

class AnalyzeCommandTest : public testing::WorkbenchCommandTest {
 protected:
  // Solves the pendulum swing-up (11 knots) into dir_/NAME.
  fs::path Solve(const std::string& name, const SchemeCase& c) {
    const fs::path out = dir_ / name;
    const RunResult r = Workbench(
        {"solve", "pendulum_swing_up", "--scheme", c.scheme, "--degree",
         std::to_string(c.degree), "--knots", "11", "--out", out.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }
};

TEST_F(AnalyzeCommandTest, WorksOnEveryScheme) {
  for (const SchemeCase& c : kSchemes) {
    const std::string name = c.scheme + std::to_string(c.degree);
    const fs::path result = Solve(name, c);
    const RunResult r = Workbench({"analyze", result.string()});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err << r.out;
    // The summary: eta with units per coordinate, replay and rollout.
    EXPECT_NE(r.out.find("q.theta"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" rad "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" rad/s "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("exceeds 1 cm / 1 deg"), std::string::npos);
    EXPECT_NE(r.out.find("diverges (1 cm / 1 deg)"), std::string::npos);
    const std::vector<std::string> errors =
        Lines(ReadTextFile(result / "errors.csv"));
    ASSERT_EQ(errors.size(), 11u) << name;  // header + 10 segments
    for (const char* column :
         {"t_start [s]", "eta.q.theta [rad]", "eta.v.theta [rad/s]",
          "relative_eta.v.theta [-]", "max_residual.v.theta [rad/s^2]",
          "replay_drift.q.theta [rad]", "segment_defect.v.theta [rad/s]"}) {
      EXPECT_NE(errors[0].find(column), std::string::npos) << column;
    }
    const std::vector<std::string> replay =
        Lines(ReadTextFile(result / "replay.csv"));
    EXPECT_EQ(replay[0], "t [s],drift.q.theta [rad],drift.v.theta [rad/s]");
    EXPECT_EQ(replay.size(), 1u + 10 * 10 + 1);  // header, 10 per segment, end
    EXPECT_TRUE(fs::exists(result / "rollout.csv"));
    // phases.csv with the header of docs/outputs.md (the pendulum's one
    // contact point, tip), its phases tiling the 10 segments over 2 s.
    const std::vector<std::string> phases =
        Lines(ReadTextFile(result / "phases.csv"));
    ASSERT_GE(phases.size(), 2u) << name;
    EXPECT_EQ(phases[0],
              "phase,t_start [s],t_end [s],knot_start,knot_end,mode.tip");
    EXPECT_EQ(phases[1].rfind("0,0,", 0), 0u) << phases[1];
    EXPECT_NE(phases.back().find(",2,"), std::string::npos) << phases.back();
    EXPECT_NE(phases.back().find(",10,"), std::string::npos) << phases.back();
    EXPECT_NE(r.out.find("contact phases: " +
                         std::to_string(phases.size() - 1) + " phase"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("switches per point: tip "), std::string::npos);
    EXPECT_NE(r.out.find((result / "phases.csv").string()), std::string::npos);
  }
}

TEST_F(AnalyzeCommandTest, TableMatchesTheLibrary) {
  const fs::path result = Solve("hs", {"hermite_simpson", 1});
  const fs::path out = dir_ / "tables";
  fs::create_directories(out);
  const RunResult r = Workbench(
      {"analyze", result.string(), "--out", out.string(), "--no-rollout"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "rollout.csv"));
  EXPECT_FALSE(fs::exists(result / "errors.csv"));
  EXPECT_FALSE(fs::exists(result / "phases.csv"));
  EXPECT_EQ(ReadTextFile(out / "phases.csv"),
            PhasesCsv(ResultModeSchedule(result, ModeScheduleOptions())));
  const SolveResult read = ReadSolveResult(result.string());
  const auto errors =
      integrators::ComputeCollocationErrors(*read.task.model, *read.trajectory);
  const std::vector<std::string> lines =
      Lines(ReadTextFile(out / "errors.csv"));
  ASSERT_EQ(lines.size(), errors.size() + 1);
  for (size_t s = 0; s < errors.size(); ++s) {
    std::vector<double> values;
    for (const std::string& field :
         SplitCsvRecord(lines[s + 1], "errors.csv", static_cast<int>(s) + 2)) {
      values.push_back(field == "true" ? 1.0 : std::stod(field));
    }
    EXPECT_DOUBLE_EQ(values[3], errors[s].eta[0]);  // eta.q.theta
    EXPECT_DOUBLE_EQ(values[4], errors[s].eta[1]);  // eta.v.theta
  }
}

TEST_F(AnalyzeCommandTest, MissingTaskFileFallsBackToTheModel) {
  const fs::path result = Solve("moved", {"trapezoidal", 1});
  std::string summary = ReadTextFile(result / "summary.json");
  const size_t at = summary.find("\"task_file\": \"");
  ASSERT_NE(at, std::string::npos);
  const size_t start = at + 14;
  summary.replace(start, summary.find('"', start) - start,
                  (dir_ / "gone.toml").string());
  std::ofstream(result / "summary.json") << summary;
  const RunResult r = Workbench({"analyze", result.string(), "--no-rollout"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("note: task file"), std::string::npos) << r.out;
}

TEST_F(AnalyzeCommandTest, BadInputIsOneLineAndExitTwo) {
  auto expect_input_error = [&](const std::vector<std::string>& args,
                                const std::string& mentions) {
    const RunResult r = Workbench(args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
  };
  expect_input_error({"analyze", (dir_ / "none").string()}, "RESULT_DIR");
  expect_input_error({"analyze"}, "RESULT_DIR");
  const fs::path result = Solve("good", {"trapezoidal", 1});
  expect_input_error({"analyze", result.string(), "--rtol", "0"}, "--rtol");
  expect_input_error({"analyze", result.string(), "--samples", "0"},
                     "--samples");
  expect_input_error({"analyze", result.string(), "--method", "euler"},
                     "--method");
  expect_input_error({"analyze", result.string(), "--ground-stiffness", "-1"},
                     "stiffness");
  expect_input_error({"analyze", result.string(), "--min-mode-duration", "-1"},
                     "--min-mode-duration");
  // Broken copies of the result: nothing may be written into them.
  auto broken = [&](const std::string& name) {
    const fs::path copy = dir_ / name;
    fs::create_directories(copy);
    for (const char* file : {"summary.json", "trajectory.csv"}) {
      fs::copy_file(result / file, copy / file);
    }
    return copy;
  };
  const fs::path json = broken("bad_json");
  std::ofstream(json / "summary.json") << "{\"scheme\": ";
  expect_input_error({"analyze", json.string()}, "summary.json");
  EXPECT_FALSE(fs::exists(json / "errors.csv"));
  const fs::path scheme = broken("bad_scheme");
  std::string summary = ReadTextFile(scheme / "summary.json");
  summary.replace(summary.find("\"trapezoidal\""), 13, "\"simpson\"");
  std::ofstream(scheme / "summary.json") << summary;
  expect_input_error({"analyze", scheme.string()}, "scheme");
  const fs::path nan = broken("nan_value");
  std::vector<std::string> rows = Lines(ReadTextFile(nan / "trajectory.csv"));
  {
    // Line 4, column q.theta (the 4th field) becomes "nan".
    std::vector<std::string> fields =
        SplitCsvRecord(rows[3], "trajectory.csv", 4);
    fields[3] = "nan";
    rows[3] = CsvLine(fields);
    rows[3].pop_back();  // CsvLine's line end
  }
  {
    std::ofstream csv(nan / "trajectory.csv");
    for (const std::string& row : rows) csv << row << "\n";
  }
  expect_input_error({"analyze", nan.string()}, "trajectory.csv:4");
  EXPECT_FALSE(fs::exists(nan / "errors.csv"));
  const fs::path missing = broken("no_trajectory");
  fs::remove(missing / "trajectory.csv");
  expect_input_error({"analyze", missing.string()}, "trajectory.csv");
}

}  // namespace
}  // namespace workbench
