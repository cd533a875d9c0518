#include "workbench/common/input_error.h"

namespace workbench {

std::string FormatInputError(const std::string& file, int line,
                             const std::string& key,
                             const std::string& expected) {
  std::string message = file.empty() ? std::string("<input>") : file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": ";
  if (!key.empty()) message += "key '" + key + "': ";
  message += expected;
  // Keep the message on one line whatever the caller passed in.
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return message;
}

void ThrowInputError(const std::string& file, int line, const std::string& key,
                     const std::string& expected) {
  throw InputError(FormatInputError(file, line, key, expected));
}

}  // namespace workbench
