// libFuzzer entry of one target of fuzz/fuzz_targets.h, chosen at build
// time by WORKBENCH_FUZZ_TARGET (its index in Targets()).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  workbench::fuzz::Targets()[WORKBENCH_FUZZ_TARGET].read(input);
  return 0;
}
