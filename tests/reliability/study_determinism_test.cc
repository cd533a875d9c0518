// Studies are reproducible: studies/tiny.toml run twice at -j 1 and twice
// at -j 2 gives byte-identical study.csv tables (the time columns blanked)
// and byte-identical trajectory.csv files per case.

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_runner.h"

namespace workbench {
namespace {

namespace fs = std::filesystem;

using workbench::testing::ReadTextFile;

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

// study.csv with the wall-clock columns ("... [s]" named *_time) blanked.
std::string WithoutTimes(const std::string& table) {
  std::istringstream in(table);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitFields(line);
  std::vector<bool> is_time;
  for (const std::string& h : header) {
    is_time.push_back(h.find("_time [s]") != std::string::npos);
  }
  std::string result = line + "\n";
  while (std::getline(in, line)) {
    std::vector<std::string> fields = SplitFields(line);
    for (size_t i = 0; i < fields.size() && i < is_time.size(); ++i) {
      if (is_time[i]) fields[i] = '-';
    }
    for (size_t i = 0; i < fields.size(); ++i) {
      if (i > 0) result += ',';
      result += fields[i];
    }
    result += "\n";
  }
  return result;
}

class StudyDeterminismTest : public workbench::testing::WorkbenchCommandTest {
 protected:
  fs::path Run(const std::string& name, int jobs) {
    const fs::path out = dir_ / name;
    const workbench::testing::RunResult run =
        Workbench({"study", "studies/tiny.toml", "-j", std::to_string(jobs),
                   "--no-progress", "--out", out.string()});
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    return out;
  }
};

TEST_F(StudyDeterminismTest, SameBytesAtAnyJobCount) {
  const std::vector<fs::path> runs = {Run("j1_a", 1), Run("j2_a", 2),
                                      Run("j1_b", 1), Run("j2_b", 2)};
  const std::string table = ReadTextFile(runs[0] / "study.csv");
  ASSERT_FALSE(table.empty());
  const std::string reference = WithoutTimes(table);
  ASSERT_NE(reference, table) << "the time columns were found";
  int cases = 0;
  for (const auto& entry : fs::directory_iterator(runs[0] / "cases")) {
    const fs::path csv = entry.path() / "trajectory.csv";
    ASSERT_TRUE(fs::exists(csv)) << csv;
    const std::string trajectory = ReadTextFile(csv);
    for (size_t r = 1; r < runs.size(); ++r) {
      EXPECT_EQ(ReadTextFile(runs[r] / "cases" / entry.path().filename() /
                             "trajectory.csv"),
                trajectory)
          << entry.path().filename() << " in " << runs[r];
    }
    ++cases;
  }
  EXPECT_EQ(cases, 8);  // tiny.toml: 2 tasks x 2 schemes x 2 meshes
  for (size_t r = 1; r < runs.size(); ++r) {
    EXPECT_EQ(WithoutTimes(ReadTextFile(runs[r] / "study.csv")), reference)
        << runs[r];
  }
}

}  // namespace
}  // namespace workbench
