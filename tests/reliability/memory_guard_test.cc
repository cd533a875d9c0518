// The memory guard: EstimateNlpSize against the NLP the transcription
// really builds, and a mesh too large for memory refused at once (exit 2,
// one line naming the estimated size, nothing written) by the task-file
// loader, solve, refine and study.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"
#include "workbench/common/input_error.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/task.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string task, scheme;
  int degree, knots;
};

// The estimate is within a factor of the real sizes: variables closely,
// constraints and nonzeros roughly (the nonzeros' memory dominates; the
// contact tasks have about twice the constraint rows estimated).
TEST(NlpSizeEstimateTest, MatchesTheTranscription) {
  const std::vector<Case> cases = {
      {"gait", "hermite_simpson", 1, 12},
      {"gait", "trapezoidal", 1, 20},
      {"getting_up", "radau", 3, 8},
      {"block_move", "hermite_simpson_compressed", 1, 15},
      {"pendulum_swing_up", "backward_euler", 1, 30},
      {"bryson_denham", "radau", 5, 6},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.task + " " + c.scheme + " " + std::to_string(c.knots));
    TaskSpec task = LoadTask(c.task);
    TranscriptionOptions options = task.transcription;
    options.scheme = c.scheme;
    options.degree = c.degree;
    options.knots = c.knots;
    const Transcription transcription(task.model, options);
    const SparseNlp& nlp = transcription.nlp();
    const NlpSizeEstimate e = EstimateNlpSize(
        *task.model, c.scheme, c.degree, c.knots,
        static_cast<int>(transcription.enabled_contacts().size()));
    const double variables = nlp.num_variables();
    const double constraints = nlp.num_constraints();
    const double jacobian = nlp.jacobian_rows().size();
    const double hessian = nlp.hessian_rows().size();
    EXPECT_GT(e.variables, 0.7 * variables);
    EXPECT_LT(e.variables, 1.25 * variables);
    EXPECT_GT(e.constraints, 0.4 * constraints);
    EXPECT_LT(e.constraints, 2.5 * constraints);
    EXPECT_GT(e.jacobian_nonzeros, 0.5 * jacobian);
    EXPECT_LT(e.jacobian_nonzeros, 2.0 * jacobian);
    EXPECT_GT(e.hessian_nonzeros, 0.25 * hessian);
    EXPECT_LT(e.hessian_nonzeros, 4.0 * hessian);
  }
}

TEST(NlpSizeEstimateTest, GrowsLinearlyWithTheKnots) {
  const TaskSpec task = LoadTask("gait");
  const NlpSizeEstimate small =
      EstimateNlpSize(*task.model, "hermite_simpson", 1, 1001, 2);
  const NlpSizeEstimate large =
      EstimateNlpSize(*task.model, "hermite_simpson", 1, 1000001, 2);
  EXPECT_NEAR(static_cast<double>(large.variables) / small.variables, 1000.0,
              1.0);
  EXPECT_GT(large.memory_bytes, 1e10);  // the walker at 1e6 knots: > 10 GB
}

TEST(NlpSizeEstimateTest, FormatsBytes) {
  EXPECT_EQ(FormatBytes(512.0), "512 B");
  EXPECT_EQ(FormatBytes(1.5 * 1024 * 1024), "1.5 MB");
  EXPECT_EQ(FormatBytes(64.0 * 1024 * 1024 * 1024), "64 GB");
}

TEST(MemoryGuardTest, TaskFileWithTooManyKnotsFailsAtItsLine) {
  const std::string text =
      "name = \"huge\"\nmodel = \"walker\"\n[mesh]\nknots = 1000000\n"
      "scheme = \"hermite_simpson\"\n[horizon]\nduration = 1.0\n";
  try {
    ParseTask(text, "huge.toml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find("huge.toml:4: key 'mesh.knots'"), std::string::npos)
        << message;
    EXPECT_NE(message.find("1000000 knots of hermite_simpson on 'walker'"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("B to solve, more than the "), std::string::npos)
        << message;
  }
}

TEST(MemoryGuardTest, LimitFromTheEnvironment) {
  const TaskSpec task = LoadTask("gait");
  ::setenv("WORKBENCH_MEMORY_LIMIT_MB", "1", 1);
  EXPECT_THROW(CheckTaskFitsInMemory(task, "gait", 0, "--knots"), InputError);
  ::setenv("WORKBENCH_MEMORY_LIMIT_MB", "100000", 1);
  EXPECT_NO_THROW(CheckTaskFitsInMemory(task, "gait", 0, "--knots"));
  ::unsetenv("WORKBENCH_MEMORY_LIMIT_MB");
  EXPECT_GT(NlpMemoryLimitBytes(), 1e8);  // this machine has > 100 MB
}

class MemoryGuardCommandTest : public workbench::testing::WorkbenchCommandTest {
 protected:
  // Runs the command, expecting exit 2 within a second of CPU time and
  // without allocating (peak resident memory under 500 MB), with one line
  // on stderr that names the estimate, and nothing written to `out`. CPU
  // time, not wall time: a loaded machine may keep the process waiting.
  void ExpectRefused(const std::vector<std::string>& args, const fs::path& out,
                     const std::string& key) {
    rusage before{}, after{};
    getrusage(RUSAGE_CHILDREN, &before);
    const workbench::testing::RunResult run = Workbench(args);
    getrusage(RUSAGE_CHILDREN, &after);
    auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
    const double cpu = seconds(after.ru_utime) - seconds(before.ru_utime) +
                       seconds(after.ru_stime) - seconds(before.ru_stime);
    EXPECT_LT(cpu, 1.0) << "s of CPU";
    EXPECT_LT(after.ru_maxrss, 500 * 1024) << "kB, the largest child so far";
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
    EXPECT_NE(run.err.find("key '" + key + "'"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("expected a mesh whose NLP fits in memory"),
              std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find("variables"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("B to solve, more than the "), std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(out)) << out;
  }
};

TEST_F(MemoryGuardCommandTest, SolveRefusesAMillionKnotsOnTheWalker) {
  const fs::path out = dir_ / "out";
  ExpectRefused({"solve", "gait", "--knots", "1000000", "--out", out.string()},
                out, "--knots");
}

TEST_F(MemoryGuardCommandTest, RefineRefusesItsLargestMesh) {
  const fs::path out = dir_ / "out";
  ExpectRefused(
      {"refine", "gait", "--max-knots", "1000000", "--out", out.string()}, out,
      "--max-knots");
}

TEST_F(MemoryGuardCommandTest, TaskFileAndStudyRefuseAMillionKnots) {
  const fs::path task = dir_ / "huge.toml";
  std::ofstream(task) << "name = \"huge\"\nmodel = \"walker\"\n"
                         "[mesh]\nknots = 1000000\n"
                         "[horizon]\nduration = 1.0\n";
  const fs::path out = dir_ / "out";
  ExpectRefused({"solve", task.string(), "--out", out.string()}, out,
                "mesh.knots");
  const fs::path study = dir_ / "huge_study.toml";
  std::ofstream(study) << "name = \"huge\"\ntasks = [\"gait\"]\n"
                          "knots = [100000]\n";
  // 1e5 knots of the walker fit in a large machine; a 2 GB limit refuses.
  ::setenv("WORKBENCH_MEMORY_LIMIT_MB", "2048", 1);
  ExpectRefused({"study", study.string(), "--out", out.string()}, out, "knots");
  ::unsetenv("WORKBENCH_MEMORY_LIMIT_MB");
}

}  // namespace
}  // namespace workbench
