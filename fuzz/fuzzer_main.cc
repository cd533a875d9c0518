// libFuzzer entry of one reader of fuzz/fuzz_targets.h, chosen at build
// time by WORKBENCH_FUZZ_READ (e.g. workbench::fuzz::ReadModelToml).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  WORKBENCH_FUZZ_READ(input);
  return 0;
}
