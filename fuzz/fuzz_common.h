#ifndef FUZZ_FUZZ_COMMON_H_
#define FUZZ_FUZZ_COMMON_H_

// What every fuzz target shares: the one exception a reader may throw.

#include <stdexcept>
#include <string>

#include "workbench/common/input_error.h"

namespace workbench::fuzz {

// Runs `read`, swallowing InputError only; its message must be one line.
template <typename Read>
void AcceptInputErrors(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) {
      throw std::logic_error("InputError message not one line: " + message);
    }
  }
}

}  // namespace workbench::fuzz

#endif  // FUZZ_FUZZ_COMMON_H_
