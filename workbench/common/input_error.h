#ifndef WORKBENCH_COMMON_INPUT_ERROR_H_
#define WORKBENCH_COMMON_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace workbench {

// Bad user input: a malformed file, an unknown key or name, a value out of its
// domain. The message is one line: "FILE:LINE: key 'K': expected E" (line and
// key omitted where they do not apply). The command line turns it into exit
// code 2 with nothing written.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

// Formats the one-line message of an InputError. `line` <= 0 omits the line.
std::string FormatInputError(const std::string& file, int line,
                             const std::string& key,
                             const std::string& expected);

[[noreturn]] void ThrowInputError(const std::string& file, int line,
                                  const std::string& key,
                                  const std::string& expected);

// Exit codes of the workbench command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeFailure = 1;  // an unexpected internal error
inline constexpr int kExitInputError = 2;      // bad input, nothing written
inline constexpr int kExitSolverFailure = 3;   // a solver ran and failed

}  // namespace workbench

#endif  // WORKBENCH_COMMON_INPUT_ERROR_H_
