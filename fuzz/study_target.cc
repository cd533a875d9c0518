// The study-file reader as a fuzz target (fuzz/fuzz_targets.h).

#include "fuzz/fuzz_common.h"
#include "fuzz/fuzz_targets.h"
#include "workbench/model/model_file.h"
#include "workbench/studies/study.h"

namespace workbench::fuzz {

void ReadStudyToml(const std::string& input) {
  AcceptInputErrors([&] {
    studies::ParseStudy(input, DataDirectory() + "/studies/fuzz.toml");
  });
}

}  // namespace workbench::fuzz
