// Trajectory CSV files: header with units, exact round trip of the numbers,
// energies consistent with multibody_algorithms.h, atomic writes.

#include "workbench/integrators/trajectory_csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_models.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::integrators {
namespace {

namespace fs = std::filesystem;
using workbench::testing::Body;
using workbench::testing::Coordinate;

// A floating base with a revolute and a prismatic child: every unit.
std::shared_ptr<const MultibodyModel> TestModel() {
  ModelSpec spec;
  spec.name = "csv_model";
  spec.source = "<test>";
  const BodySpec base =
      Body("base", "world", JointType::kFloating, Eigen::Vector2d::Zero(), 2.0,
           0.1, Eigen::Vector2d::Zero());
  BodySpec arm =
      Body("arm", "base", JointType::kRevolute, Eigen::Vector2d::Zero(), 1.0,
           0.02, Eigen::Vector2d(0.0, -0.3));
  arm.joint.coordinates = {Coordinate("shoulder")};
  BodySpec slider =
      Body("slider", "arm", JointType::kPrismatic, Eigen::Vector2d::Zero(), 0.5,
           0.01, Eigen::Vector2d::Zero());
  slider.joint.axis = Eigen::Vector2d(0.0, -1.0);
  slider.joint.coordinates = {Coordinate("extension")};
  spec.bodies = {base, arm, slider};
  return std::make_shared<const MultibodyModel>(spec);
}

std::vector<std::string> SplitLine(const std::string& line) {
  return SplitCsvRecord(line, "trajectory.csv", 0);
}

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

class TrajectoryCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trajectory_csv_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

TEST_F(TrajectoryCsvTest, HeaderNamesEveryColumnWithItsUnit) {
  const auto model = TestModel();
  const std::vector<std::string> expected = {"t [s]",
                                             "q.x [m]",
                                             "q.y [m]",
                                             "q.theta [rad]",
                                             "q.shoulder [rad]",
                                             "q.extension [m]",
                                             "v.x [m/s]",
                                             "v.y [m/s]",
                                             "v.theta [rad/s]",
                                             "v.shoulder [rad/s]",
                                             "v.extension [m/s]",
                                             "kinetic_energy [J]",
                                             "potential_energy [J]",
                                             "total_energy [J]"};
  EXPECT_EQ(MultibodyCsvHeader(*model), expected);
  const fs::path path = dir_ / "states.csv";
  WriteMultibodyTrajectoryCsv(path, *model, {0.0}, {Eigen::VectorXd::Zero(10)});
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> header = SplitLine(lines[0]);
  EXPECT_EQ(header, expected);
  const std::regex with_unit(R"(^[A-Za-z_][A-Za-z0-9_.]* \[[^\]]+\]$)");
  for (const std::string& column : header) {
    EXPECT_TRUE(std::regex_match(column, with_unit)) << column;
  }
}

TEST_F(TrajectoryCsvTest, ValuesRoundTripExactly) {
  const auto model = TestModel();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
  for (int k = 0; k < 20; ++k) {
    times.push_back(k / 3.0);  // not exactly representable in decimal
    Eigen::VectorXd x(10);
    for (int i = 0; i < 10; ++i) x[i] = u(rng) * std::pow(10.0, i - 5);
    states.push_back(x);
  }
  states[4][2] = 1e-300;  // tiny, and an exact zero
  states[4][3] = -0.0;
  states[5][0] = 0.0;
  const fs::path path = dir_ / "states.csv";
  WriteMultibodyTrajectoryCsv(path, *model, times, states);
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), times.size() + 1);
  for (size_t k = 0; k < times.size(); ++k) {
    const std::vector<std::string> fields = SplitLine(lines[k + 1]);
    ASSERT_EQ(fields.size(), 14u);
    EXPECT_EQ(std::strtod(fields[0].c_str(), nullptr), times[k]);
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(std::strtod(fields[1 + i].c_str(), nullptr), states[k][i])
          << fields[1 + i];
    }
    // Energies: the model's own kinetic and potential energy at the state.
    const Eigen::VectorXd q = states[k].head(5);
    const Eigen::VectorXd qd = states[k].tail(5);
    const double kinetic = KineticEnergy<double>(*model, q, qd);
    const double potential = PotentialEnergy<double>(*model, q);
    EXPECT_EQ(std::strtod(fields[11].c_str(), nullptr), kinetic);
    EXPECT_EQ(std::strtod(fields[12].c_str(), nullptr), potential);
    EXPECT_EQ(std::strtod(fields[13].c_str(), nullptr), kinetic + potential);
  }
  // 17 significant digits, e.g. 1/3 s.
  EXPECT_EQ(SplitLine(lines[2])[0], "0.33333333333333331");
  EXPECT_EQ(FormatCsvNumber(0.1), "0.10000000000000001");
  EXPECT_EQ(FormatCsvNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatCsvNumber(-INFINITY), "-inf");
}

TEST_F(TrajectoryCsvTest, GenericTrajectoryAndQuoting) {
  const std::string csv =
      TrajectoryCsv({"x [m]", "odd, name [m/s]"}, {0.0, 0.5},
                    {Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(3.0, 4.0)});
  EXPECT_EQ(csv,
            "t [s],x [m],\"odd, name [m/s]\"\n"
            "0,1,2\n"
            "0.5,3,4\n");
  EXPECT_THROW(TrajectoryCsv({"x [m]"}, {0.0}, {Eigen::Vector2d(1.0, 2.0)}),
               std::invalid_argument);
  EXPECT_THROW(TrajectoryCsv({"x [m]"}, {0.0, 1.0}, {Eigen::VectorXd::Ones(1)}),
               std::invalid_argument);
}

TEST_F(TrajectoryCsvTest, MissingDirectoryFailsWithoutPartialFile) {
  const auto model = TestModel();
  const fs::path path = dir_ / "no_such_directory" / "states.csv";
  EXPECT_THROW(WriteMultibodyTrajectoryCsv(path, *model, {0.0},
                                           {Eigen::VectorXd::Zero(10)}),
               InputError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  EXPECT_FALSE(fs::exists(path.parent_path()));
  try {
    WriteFileAtomically(path, "x\n");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("states.csv"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST_F(TrajectoryCsvTest, ReplacesAnExistingFileAndLeavesNoTemporary) {
  const fs::path path = dir_ / "summary.txt";
  WriteFileAtomically(path, "old contents\n");
  WriteFileAtomically(path, "new\n");
  std::ifstream in(path);
  std::stringstream contents;
  contents << in.rdbuf();
  EXPECT_EQ(contents.str(), "new\n");
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  // A directory in the way: the rename fails, the temporary is removed and
  // the directory is untouched.
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "child");
  EXPECT_THROW(WriteFileAtomically(blocked, "x\n"), std::runtime_error);
  EXPECT_FALSE(fs::exists(blocked.string() + ".tmp"));
  EXPECT_TRUE(fs::is_directory(blocked / "child"));
}

}  // namespace
}  // namespace workbench::integrators
