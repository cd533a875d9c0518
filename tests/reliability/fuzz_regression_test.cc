// The readers of user files on the inputs fuzzing found (tests/fuzz/TARGET/,
// each file one input that once crashed, hung or tripped a sanitizer) and
// on the shipped files the fuzz corpora start from: every reader either
// accepts an input or rejects it with a one-line InputError
// (fuzz/fuzz_targets.h); nothing else escapes.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"
#include "tests/support/command_runner.h"

namespace workbench::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = WORKBENCH_TEST_SOURCE_DIR;

const Target& TargetNamed(const std::string& name) {
  for (const Target& t : Targets()) {
    if (t.name == name) return t;
  }
  ADD_FAILURE() << "no fuzz target " << name;
  return Targets().front();
}

// The regular files of `directory`, sorted; none when it does not exist.
std::vector<fs::path> FilesIn(const fs::path& directory) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(directory, error)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(FuzzRegressionTest, EveryTargetHasItsName) {
  std::vector<std::string> names;
  for (const Target& t : Targets()) names.push_back(t.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"model_toml", "task_toml", "study_toml",
                                      "trajectory_csv", "multipliers_csv",
                                      "summary_json", "pi_expression"}))
      << "order differs: fix the expectation, fuzz/CMakeLists.txt and "
         "scripts/fuzz.sh together";
}

TEST(FuzzRegressionTest, FoundInputsFailOnlyWithInputErrors) {
  int inputs = 0;
  for (const Target& t : Targets()) {
    for (const fs::path& file : FilesIn(kSource / "tests/fuzz" / t.name)) {
      const std::string text = workbench::testing::ReadTextFile(file);
      EXPECT_NO_THROW(t.read(text)) << file;
      ++inputs;
    }
  }
  EXPECT_GT(inputs, 0) << "tests/fuzz/*/ holds the inputs fuzzing found";
}

TEST(FuzzRegressionTest, ShippedFilesAreRead) {
  const std::vector<std::pair<std::string, fs::path>> seeds = {
      {"model_toml", "workbench/models"},
      {"task_toml", "workbench/tasks"},
      {"study_toml", "studies"},
  };
  for (const auto& [name, directory] : seeds) {
    const std::vector<fs::path> files = FilesIn(kSource / directory);
    ASSERT_FALSE(files.empty()) << directory;
    for (const fs::path& file : files) {
      if (file.extension() != ".toml") continue;
      EXPECT_NO_THROW(
          TargetNamed(name).read(workbench::testing::ReadTextFile(file)))
          << file;
    }
  }
}

}  // namespace
}  // namespace workbench::fuzz
