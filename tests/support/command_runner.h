#ifndef WORKBENCH_TESTS_SUPPORT_COMMAND_RUNNER_H_
#define WORKBENCH_TESTS_SUPPORT_COMMAND_RUNNER_H_

// Runs the built `workbench` executable (WORKBENCH_BINARY) from tests, in a
// temporary directory of the test's own that is removed afterwards.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace workbench::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// The argument in single quotes for /bin/sh.
inline std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

inline std::string ReadTextFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fixture with dir_, a fresh directory per test, and Workbench(args).
class WorkbenchCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("workbench_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code error;
    std::filesystem::remove_all(dir_, error);
  }

  // Runs `workbench ARGS...`; stdout and stderr are captured (and also kept
  // in DIR/stdout.txt and DIR/stderr.txt until the next run).
  RunResult Workbench(const std::vector<std::string>& args) {
    std::string command = ShellQuote(WORKBENCH_BINARY);
    for (const std::string& a : args) command += ' ' + ShellQuote(a);
    const std::filesystem::path out = dir_ / "stdout.txt";
    const std::filesystem::path err = dir_ / "stderr.txt";
    command +=
        " >" + ShellQuote(out.string()) + " 2>" + ShellQuote(err.string());
    const int status = std::system(command.c_str());
    RunResult run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = ReadTextFile(out);
    run.err = ReadTextFile(err);
    return run;
  }

  std::filesystem::path dir_;
};

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_COMMAND_RUNNER_H_
