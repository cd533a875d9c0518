// Runs the workbench command on bad input: exit code 2, one line on stderr
// naming the file or option, nothing written.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"

namespace {

namespace fs = std::filesystem;

using workbench::testing::ReadTextFile;
using workbench::testing::RunResult;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class CliErrorsTest : public workbench::testing::WorkbenchCommandTest {
 protected:
  // Writes `text` to DIR/name and returns the path.
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream out(path);
    out << text;
    return path.string();
  }

  // Exit code 2 and exactly one stderr line containing every `needle`.
  void ExpectInputError(const RunResult& run,
                        const std::vector<std::string>& needles) {
    EXPECT_EQ(run.exit_code, 2) << run.err;
    const std::vector<std::string> lines = Lines(run.err);
    ASSERT_EQ(lines.size(), 1u) << run.err;
    EXPECT_EQ(lines[0].rfind("error: ", 0), 0u) << lines[0];
    for (const std::string& needle : needles) {
      EXPECT_NE(lines[0].find(needle), std::string::npos)
          << "expected '" << needle << "' in: " << lines[0];
    }
  }
};

constexpr const char* kGoodModel = R"(name = "good"
[[body]]
name = "rod"
parent = "world"
mass = 1
inertia = 0.1
com = [0, -0.5]
[body.joint]
type = "revolute"
name = "theta"
[pose.rest]
q = { theta = 0.5 }
)";

TEST_F(CliErrorsTest, MalformedModelFile) {
  const std::string path =
      Write("malformed.toml", "name = \"m\"\n[[body]]\nmass = 1.0.0\n");
  ExpectInputError(Workbench({"model", "info", path}),
                   {path + ":3:", "mass", "TOML"});
}

TEST_F(CliErrorsTest, UnknownKey) {
  const std::string path =
      Write("unknown.toml", std::string(kGoodModel) + "colour = \"red\"\n");
  ExpectInputError(Workbench({"model", "info", path}),
                   {path + ":13:", "pose.rest.colour", "unknown key"});
}

TEST_F(CliErrorsTest, MissingBody) {
  const std::string path = Write("nobody.toml", "name = \"m\"\n");
  ExpectInputError(Workbench({"model", "info", path}), {path + ":1:", "body"});
}

TEST_F(CliErrorsTest, MissingParent) {
  std::string text = kGoodModel;
  text.replace(text.find("parent = \"world\""), 16, "parent = \"torso\"");
  const std::string path = Write("parent.toml", text);
  ExpectInputError(Workbench({"model", "info", path}),
                   {path + ":4:", "body.rod.parent", "torso"});
}

TEST_F(CliErrorsTest, NegativeMass) {
  std::string text = kGoodModel;
  text.replace(text.find("mass = 1"), 8, "mass = -1");
  const std::string path = Write("negative.toml", text);
  ExpectInputError(Workbench({"model", "info", path}),
                   {path + ":5:", "body.rod.mass", "non-negative"});
}

TEST_F(CliErrorsTest, NanValue) {
  std::string text = kGoodModel;
  text.replace(text.find("inertia = 0.1"), 13, "inertia = nan");
  const std::string path = Write("nan.toml", text);
  ExpectInputError(Workbench({"model", "info", path}),
                   {path + ":6:", "body.rod.inertia", "nan"});
}

TEST_F(CliErrorsTest, MissingFile) {
  const std::string path = (dir_ / "absent.toml").string();
  ExpectInputError(Workbench({"model", "info", path}), {path, "no such file"});
}

TEST_F(CliErrorsTest, UnknownSubcommand) {
  const RunResult run = Workbench({"frobnicate"});
  EXPECT_EQ(run.exit_code, 2);
  // The error line comes first; the command list follows it.
  const std::vector<std::string> lines = Lines(run.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0].rfind("error: unknown command 'frobnicate'", 0), 0u)
      << run.err;
  int error_lines = 0;
  for (const std::string& line : lines)
    error_lines += line.rfind("error", 0) == 0;
  EXPECT_EQ(error_lines, 1) << run.err;
  EXPECT_TRUE(run.out.empty());
}

TEST_F(CliErrorsTest, ModelInfoUnknownOption) {
  const std::string path = Write("good.toml", kGoodModel);
  ExpectInputError(Workbench({"model", "info", path, "--verbose"}),
                   {"workbench model info", "--verbose"});
}

TEST_F(CliErrorsTest, ModelInfoWithoutFile) {
  ExpectInputError(Workbench({"model", "info"}),
                   {"workbench model info", "FILE_OR_NAME"});
}

TEST_F(CliErrorsTest, ModelInfoUnknownShippedName) {
  ExpectInputError(Workbench({"model", "info", "no_such_model"}),
                   {"no_such_model", "pendulum"});
}

TEST_F(CliErrorsTest, SimulateNegativeTime) {
  const std::string path = Write("good.toml", kGoodModel);
  const fs::path out = dir_ / "out";
  ExpectInputError(
      Workbench({"simulate", path, "--out", out.string(), "--time=-1"}),
      {"--time"});
  EXPECT_FALSE(fs::exists(out));
  ExpectInputError(
      Workbench({"simulate", path, "--out", out.string(), "--time", "-1"}),
      {"--time"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliErrorsTest, SimulateUnknownInitCoordinate) {
  const std::string path = Write("good.toml", kGoodModel);
  const fs::path out = dir_ / "out";
  ExpectInputError(Workbench({"simulate", path, "--out", out.string(), "--init",
                              "elbow=0.3"}),
                   {"--init", "elbow"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliErrorsTest, SimulateWithoutOut) {
  const std::string path = Write("good.toml", kGoodModel);
  const RunResult run = Workbench({"simulate", path});
  ExpectInputError(run, {"--out"});
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST_F(CliErrorsTest, SimulateBadModelWritesNothing) {
  const std::string path =
      Write("malformed.toml", "name = \"m\"\n[[body]]\nmass = [1\n");
  const fs::path out = dir_ / "out";
  ExpectInputError(Workbench({"simulate", path, "--out", out.string()}),
                   {path + ":"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliErrorsTest, SimulateUnknownOption) {
  const std::string path = Write("good.toml", kGoodModel);
  const fs::path out = dir_ / "out";
  ExpectInputError(
      Workbench({"simulate", path, "--out", out.string(), "--duration", "1"}),
      {"--duration"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliErrorsTest, ModelInfoPrintsAGoodFile) {
  const std::string path = Write("good.toml", kGoodModel);
  const RunResult run = Workbench({"model", "info", path});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  EXPECT_NE(run.out.find("model:        good"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("source:       " + path), std::string::npos);
  EXPECT_NE(run.out.find("dof:          1"), std::string::npos);
  EXPECT_NE(run.out.find("state size:   2"), std::string::npos);
  EXPECT_NE(run.out.find("[-inf, inf] rad"), std::string::npos);
  EXPECT_NE(run.out.find("inf rad/s"), std::string::npos);
  EXPECT_NE(run.out.find("passive"), std::string::npos);
  EXPECT_NE(run.out.find("total mass:   1 kg"), std::string::npos);
  EXPECT_NE(run.out.find("at pose 'rest'"), std::string::npos);
  // V = m g y_com = 1 * 9.81 * (-0.5 cos 0.5) J.
  EXPECT_NE(run.out.find("potential energy:  -4.30454 J"), std::string::npos)
      << run.out;
}

TEST_F(CliErrorsTest, ModelInfoShippedModels) {
  for (const std::string name : {"pendulum", "monoped", "walker"}) {
    SCOPED_TRACE(name);
    if (!fs::exists(fs::path(WORKBENCH_TEST_SOURCE_DIR) / "workbench" /
                    "models" / (name + ".toml"))) {
      ADD_FAILURE() << name << ".toml is not shipped";
      continue;
    }
    const RunResult run = Workbench({"model", "info", name});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(run.err.empty()) << run.err;
    EXPECT_NE(run.out.find("model:        " + name), std::string::npos)
        << run.out;
    EXPECT_NE(run.out.find("total energy:"), std::string::npos);
  }
  const RunResult help = Workbench({"model", "info", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: workbench model info FILE_OR_NAME"),
            std::string::npos)
      << help.out;
}

}  // namespace
