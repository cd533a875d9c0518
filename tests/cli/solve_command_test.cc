// workbench solve --warm-start and --homotopy: a result of one scheme starts
// a solve of another on the task's mesh; bad values fail as input errors
// (exit 2, one stderr line, nothing written).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/command_runner.h"
#include "workbench/io/csv_table.h"

namespace {

namespace fs = std::filesystem;

using workbench::CsvTable;
using workbench::testing::ReadTextFile;
using workbench::testing::RunResult;

class SolveCommandTest : public workbench::testing::WorkbenchCommandTest {
 protected:
  nlohmann::json Summary(const fs::path& result) {
    return nlohmann::json::parse(ReadTextFile(result / "summary.json"));
  }
  void ExpectInputError(const RunResult& run, const std::string& key,
                        const fs::path& unwritten) {
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_EQ(run.err.rfind("error: ", 0), 0u) << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
    EXPECT_NE(run.err.find(key), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(unwritten));
  }
};

// The pendulum swing-up (no contacts, so one solve per mesh) solved with the
// trapezoid, then with Hermite-Simpson from that result: the warm start is
// the same optimum to within the trapezoid's O(h^2) error, so it converges
// in fewer iterations than the cold Hermite-Simpson solve from the task's
// linear guess, to the same objective.
TEST_F(SolveCommandTest, WarmStartFromAnotherSchemesResult) {
  const fs::path trapezoid = dir_ / "trapezoid";
  ASSERT_EQ(Workbench({"solve", "pendulum_swing_up", "--knots", "21", "--out",
                       trapezoid.string()})
                .exit_code,
            0);
  const fs::path cold = dir_ / "cold";
  const fs::path warm = dir_ / "warm";
  const RunResult cold_run =
      Workbench({"solve", "pendulum_swing_up", "--knots", "21", "--scheme",
                 "hermite_simpson", "--out", cold.string()});
  ASSERT_EQ(cold_run.exit_code, 0) << cold_run.err;
  const RunResult warm_run =
      Workbench({"solve", "pendulum_swing_up", "--knots", "21", "--scheme",
                 "hermite_simpson", "--warm-start", trapezoid.string(), "--out",
                 warm.string()});
  ASSERT_EQ(warm_run.exit_code, 0) << warm_run.err;
  const nlohmann::json c = Summary(cold), w = Summary(warm);
  EXPECT_TRUE(w["converged"].get<bool>());
  EXPECT_LT(w["iterations"].get<int>(), c["iterations"].get<int>());
  const double jc = c["objective"].get<double>();
  EXPECT_NEAR(w["objective"].get<double>(), jc, 1e-6 * std::abs(jc));
}

TEST_F(SolveCommandTest, WarmStartErrors) {
  const fs::path out = dir_ / "out";
  ExpectInputError(
      Workbench({"solve", "pendulum_swing_up", "--warm-start",
                 (dir_ / "missing").string(), "--out", out.string()}),
      "missing", out);
  // A result of another model.
  const fs::path block = dir_ / "block";
  ASSERT_EQ(Workbench({"solve", "block_move", "--knots", "5", "--out",
                       block.string()})
                .exit_code,
            0);
  ExpectInputError(Workbench({"solve", "pendulum_swing_up", "--warm-start",
                              block.string(), "--out", out.string()}),
                   "--warm-start", out);
}

TEST_F(SolveCommandTest, HomotopyErrors) {
  const fs::path out = dir_ / "out";
  for (const char* bad : {"", "0.1,x", "0.1,-1", "nan", "0.1,,0.01"}) {
    ExpectInputError(Workbench({"solve", "pendulum_swing_up", "--homotopy", bad,
                                "--out", out.string()}),
                     "--homotopy", out);
  }
}

// --effort-scale replaces the control box by the model's effort limits
// times the scale: the pendulum (limit 10 N m, unbounded optimum peaking at
// 3.4 N m on 11 knots) at 0.32 keeps |u| <= 3.2 N m at a higher cost
// (at 0.3 the 2 s swing-up is infeasible).
TEST_F(SolveCommandTest, EffortScaleBoundsTheControls) {
  const fs::path free = dir_ / "free", tight = dir_ / "tight";
  ASSERT_EQ(Workbench({"solve", "pendulum_swing_up", "--knots", "11", "--out",
                       free.string()})
                .exit_code,
            0);
  ASSERT_EQ(Workbench({"solve", "pendulum_swing_up", "--knots", "11",
                       "--effort-scale", "0.32", "--out", tight.string()})
                .exit_code,
            0);
  auto max_abs_control = [](const fs::path& result) {
    const CsvTable table = CsvTable::Read(result / "trajectory.csv");
    EXPECT_EQ(table.Unit("u.theta"), "N m");
    double peak = 0.0;
    for (double u : table.Numbers("u.theta"))
      peak = std::max(peak, std::abs(u));
    return peak;
  };
  const double free_peak = max_abs_control(free);
  EXPECT_GT(free_peak, 3.3);  // N m: the box at 3.2 N m binds
  EXPECT_LE(max_abs_control(tight), 3.2 + 1e-6);
  EXPECT_GT(Summary(tight)["objective"].get<double>(),
            Summary(free)["objective"].get<double>());
}

TEST_F(SolveCommandTest, EffortScaleErrors) {
  const fs::path out = dir_ / "out";
  for (const char* bad : {"", "0", "-1", "x", "1,2", "inf"}) {
    ExpectInputError(Workbench({"solve", "pendulum_swing_up", "--effort-scale",
                                bad, "--out", out.string()}),
                     "--effort-scale", out);
  }
}

// --linear-solver: SparseLdl reaches MUMPS's optimum (an independent
// factorization with threshold pivoting) and the summary names it.
TEST_F(SolveCommandTest, LinearSolverChoiceGivesTheSameOptimum) {
  const fs::path mumps = dir_ / "mumps", ldl = dir_ / "ldl";
  ASSERT_EQ(Workbench({"solve", "pendulum_swing_up", "--knots", "11",
                       "--linear-solver", "mumps", "--out", mumps.string()})
                .exit_code,
            0);
  ASSERT_EQ(Workbench({"solve", "pendulum_swing_up", "--knots", "11",
                       "--linear-solver", "ldl", "--out", ldl.string()})
                .exit_code,
            0);
  EXPECT_EQ(Summary(mumps)["linear_solver"], "mumps");
  EXPECT_EQ(Summary(ldl)["linear_solver"], "ldl");
  EXPECT_EQ(Summary(mumps)["ldl_factorizations"], 0);
  EXPECT_GT(Summary(ldl)["ldl_factorizations"].get<int>(), 0);
  const double reference = Summary(mumps)["objective"].get<double>();
  EXPECT_NEAR(Summary(ldl)["objective"].get<double>(), reference,
              1e-6 * reference);
  ExpectInputError(Workbench({"solve", "pendulum_swing_up", "--linear-solver",
                              "ma27", "--out", (dir_ / "bad").string()}),
                   "--linear-solver", dir_ / "bad");
}

}  // namespace
