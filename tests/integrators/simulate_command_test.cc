// `workbench simulate` end to end: the files it writes, the initial-state
// options, and the solver-failure exit code. The reference for the states is
// the library road (LoadModel, MakeMultibodyOde, Integrate) with the same
// settings; for the initial states, the pose values of pendulum.toml.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/integrators/multibody_ode.h"
#include "workbench/io/csv_table.h"
#include "workbench/model/model_file.h"

namespace workbench::integrators {
namespace {

namespace fs = std::filesystem;

using workbench::testing::ReadTextFile;

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadTextFile(path));
  for (std::string line; std::getline(in, line);) {
    rows.push_back(
        SplitCsvRecord(line, path.string(), static_cast<int>(rows.size()) + 1));
  }
  return rows;
}

// "key = value" lines of summary.txt.
std::map<std::string, std::string> ReadSummary(const fs::path& path) {
  std::map<std::string, std::string> summary;
  std::istringstream in(ReadTextFile(path));
  for (std::string line; std::getline(in, line);) {
    const size_t equals = line.find(" = ");
    EXPECT_NE(equals, std::string::npos) << line;
    if (equals != std::string::npos) {
      summary[line.substr(0, equals)] = line.substr(equals + 3);
    }
  }
  return summary;
}

class SimulateCommandTest : public workbench::testing::WorkbenchCommandTest {
 protected:
  // Runs the command; returns its exit code, stdout in *out.
  int Simulate(std::vector<std::string> args, std::string* out) {
    args.insert(args.begin(), "simulate");
    const workbench::testing::RunResult run = Workbench(args);
    *out = run.out;
    return run.exit_code;
  }
};

TEST_F(SimulateCommandTest, WritesStatesAndSummary) {
  const fs::path out = dir_ / "nested" / "out";  // created by the command
  std::string stdout_text;
  ASSERT_EQ(Simulate({"pendulum", "--init", "theta=1,v:theta=0.5", "--time",
                      "1", "--rate", "20", "--rtol", "1e-10", "--atol", "1e-12",
                      "--out", out.string()},
                     &stdout_text),
            0)
      << ReadTextFile(dir_ / "stderr.txt");
  EXPECT_NE(stdout_text.find((out / "states.csv").string()), std::string::npos);
  EXPECT_NE(stdout_text.find((out / "summary.txt").string()),
            std::string::npos);

  const auto rows = ReadCsv(out / "states.csv");
  ASSERT_EQ(rows.size(), 1u + 21u);  // header, t = 0, 0.05, ..., 1 s
  EXPECT_EQ(rows[0], (std::vector<std::string>{
                         "t [s]", "q.theta [rad]", "v.theta [rad/s]",
                         "kinetic_energy [J]", "potential_energy [J]",
                         "total_energy [J]"}));
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(rows[1][1], "1");
  EXPECT_EQ(rows[1][2], "0.5");
  EXPECT_EQ(rows.back()[0], "1");

  // The same integration through the library.
  const auto model = LoadModel("pendulum");
  CvodeOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  const IntegrationResult direct =
      Integrate(MakeMultibodyOde(model), Eigen::Vector2d(1.0, 0.5),
                UniformOutputTimes(0.0, 1.0, 20.0), options);
  ASSERT_TRUE(direct.ok());
  for (size_t k = 0; k < direct.times.size(); ++k) {
    EXPECT_EQ(std::strtod(rows[k + 1][1].c_str(), nullptr),
              direct.states[k][0]);
    EXPECT_EQ(std::strtod(rows[k + 1][2].c_str(), nullptr),
              direct.states[k][1]);
  }

  const auto summary = ReadSummary(out / "summary.txt");
  EXPECT_EQ(summary.at("model"), "pendulum");
  EXPECT_EQ(summary.at("duration [s]"), "1");
  EXPECT_EQ(summary.at("samples"), "21");
  EXPECT_EQ(summary.at("requested samples"), "21");
  EXPECT_EQ(summary.at("cvode status"), "success");
  EXPECT_EQ(std::stol(summary.at("steps")), direct.steps);
  EXPECT_EQ(std::stol(summary.at("rhs evaluations")), direct.rhs_evaluations);
  const double e0 = std::stod(summary.at("initial total energy [J]"));
  const double e1 = std::stod(summary.at("final total energy [J]"));
  EXPECT_NEAR(e0, StateEnergy(*model, direct.states.front()).total(), 1e-9);
  EXPECT_NEAR(e1, StateEnergy(*model, direct.states.back()).total(), 1e-9);
  EXPECT_LT(std::stod(summary.at("relative energy drift [-]")), 1e-7);
  EXPECT_FALSE(fs::exists(out / "states.csv.tmp"));
}

// Items apply left to right and repeated --init options in order.
TEST_F(SimulateCommandTest, InitialStateSpecs) {
  struct Case {
    std::vector<std::string> init;
    std::string theta, omega;  // expected first row, as printed
  };
  const std::vector<Case> cases = {
      {{}, "0", "0"},  // the first pose, "hanging"
      {{"--init", "horizontal"}, "1.5707963267948966", "0"},
      {{"--init", "horizontal", "--init", "v:theta=2"},
       "1.5707963267948966",
       "2"},
      {{"--init", "theta=0.3,v:theta=-1,hanging"}, "0", "0"},
      {{"--init", "hanging,theta=-pi/4"}, "-0.78539816339744828", "0"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path out = dir_ / ("case" + std::to_string(i));
    std::vector<std::string> args = {"pendulum", "--time", "0.1", "--out",
                                     out.string()};
    args.insert(args.end(), cases[i].init.begin(), cases[i].init.end());
    std::string stdout_text;
    ASSERT_EQ(Simulate(args, &stdout_text), 0) << i;
    const auto rows = ReadCsv(out / "states.csv");
    ASSERT_GE(rows.size(), 2u);
    EXPECT_EQ(rows[1][1], cases[i].theta) << i;
    EXPECT_EQ(rows[1][2], cases[i].omega) << i;
  }
}

// CVODE cannot meet a tolerance below round-off: exit code 3, and the files
// still hold what was integrated and the status.
TEST_F(SimulateCommandTest, SolverFailureExitsWithThree) {
  const fs::path out = dir_ / "out";
  std::string stdout_text;
  EXPECT_EQ(Simulate({"pendulum", "--init", "theta=1", "--rtol", "1e-300",
                      "--atol", "1e-300", "--out", out.string()},
                     &stdout_text),
            3);
  const auto summary = ReadSummary(out / "summary.txt");
  EXPECT_EQ(summary.at("cvode status"), "too much accuracy requested");
  EXPECT_NE(summary.at("cvode message").find("CV_TOO_MUCH_ACC"),
            std::string::npos);
  const auto rows = ReadCsv(out / "states.csv");
  ASSERT_EQ(rows.size(), 2u);  // header and the initial state
  EXPECT_EQ(rows[1][1], "1");
  EXPECT_NE(ReadTextFile(dir_ / "stderr.txt").find("CV_TOO_MUCH_ACC"),
            std::string::npos);
}

}  // namespace
}  // namespace workbench::integrators
