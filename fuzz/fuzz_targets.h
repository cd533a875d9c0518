#ifndef FUZZ_FUZZ_TARGETS_H_
#define FUZZ_FUZZ_TARGETS_H_

// One entry per reader of user files, shared by the libFuzzer targets
// (fuzz/*_fuzzer.cc) and the regression test of the inputs they found
// (tests/reliability/fuzz_regression_test.cc). Each parses `input` as a user
// file of its kind. The only exception a reader may throw is InputError, with a
// one-line message; an entry swallows it and lets anything else escape
// (a crash for libFuzzer, a failure for the test). A broken invariant of
// the parsed result throws std::logic_error.

#include <string>
#include <vector>

namespace workbench::fuzz {

void ReadModelToml(const std::string& input);
void ReadTaskToml(const std::string& input);
// As a study file in studies/ of the source tree.
void ReadStudyToml(const std::string& input);
// The first line picks model and scheme, "MODEL SCHEME" (e.g.
// "walker hermite_simpson", as summary.json would); the rest is the CSV.
void ReadTrajectoryCsv(const std::string& input);
void ReadMultipliersCsv(const std::string& input);
void ReadSummaryJson(const std::string& input);
void ReadPiExpression(const std::string& input);

struct Target {
  const char* name;  // also the folder of its inputs, e.g. "model_toml"
  void (*read)(const std::string& input);
};

// Every target, in the order above.
const std::vector<Target>& Targets();

}  // namespace workbench::fuzz

#endif  // FUZZ_FUZZ_TARGETS_H_
