// Solver failures come back as exit 3 with the solver's status and the last
// iterate written, never as a crash: CVODE on a mass matrix that turns
// singular along the motion, Ipopt on a singular mass matrix at a boundary
// state (stopped by its iteration limit) and on dynamics that are not
// finite (a model whose forces overflow).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;

using workbench::testing::ReadTextFile;

const fs::path kData =
    fs::path(WORKBENCH_TEST_SOURCE_DIR) / "tests/reliability/data";

// Data rows of a CSV file (lines after the header).
int DataRows(const fs::path& path) {
  std::istringstream in(ReadTextFile(path));
  int rows = -1;
  for (std::string line; std::getline(in, line);) rows += line.empty() ? 0 : 1;
  return rows;
}

class SolverFailureTest : public workbench::testing::WorkbenchCommandTest {
 protected:
  // `workbench solve TASK --out DIR`: expects exit 3, the Ipopt status on
  // stdout and in summary.json, and the last iterate in trajectory.csv.
  void ExpectIpoptFailure(const std::string& task) {
    const fs::path out = dir_ / "out";
    const workbench::testing::RunResult run =
        Workbench({"solve", (kData / task).string(), "--out", out.string()});
    ASSERT_EQ(run.exit_code, 3) << run.out << run.err;
    EXPECT_NE(run.out.find("FAILED"), std::string::npos) << run.out;
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
    ASSERT_TRUE(fs::exists(out / "summary.json"));
    const nlohmann::json summary =
        nlohmann::json::parse(ReadTextFile(out / "summary.json"));
    EXPECT_FALSE(summary.at("converged").get<bool>());
    const std::string status = summary.at("status").get<std::string>();
    EXPECT_NE(status, "Solve_Succeeded");
    EXPECT_FALSE(status.empty());
    EXPECT_NE(run.out.find(status), std::string::npos)
        << "the status is printed: " << run.out;
    EXPECT_GT(DataRows(out / "trajectory.csv"), 1) << "the last iterate";
  }
};

TEST_F(SolverFailureTest, CvodeThroughASingularMassMatrix) {
  // Swinging through theta = 0, where M(q) is singular: the cart's
  // acceleration is unbounded there and CVODE cannot step past it.
  const fs::path out = dir_ / "out";
  const workbench::testing::RunResult run =
      Workbench({"simulate", (kData / "massless_cart.toml").string(), "--init",
                 "theta=0,v:theta=1", "--time", "1", "--out", out.string()});
  ASSERT_EQ(run.exit_code, 3) << run.out << run.err;
  EXPECT_NE(run.err.find("error: CVODE failed: "), std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
  // The states up to the failure, and the CVODE status in the summary.
  EXPECT_GE(DataRows(out / "states.csv"), 1);
  const std::string summary = ReadTextFile(out / "summary.txt");
  EXPECT_NE(summary.find("cvode status = "), std::string::npos) << summary;
  EXPECT_EQ(summary.find("cvode status = success"), std::string::npos)
      << summary;
}

TEST_F(SolverFailureTest, IpoptWithASingularMassMatrixAtTheFinalState) {
  ExpectIpoptFailure("massless_cart_to_hanging.toml");
}

TEST_F(SolverFailureTest, IpoptWithOverflowingDynamics) {
  ExpectIpoptFailure("overflowing_pendulum_swing.toml");
}

}  // namespace
}  // namespace workbench
