#include "workbench/common/input_error.h"

#include <string_view>

namespace workbench {

std::string FormatInputError(const std::string& file, int line,
                             const std::string& key,
                             const std::string& expected) {
  std::string message;
  message.append(file.empty() ? std::string_view("<input>")
                              : std::string_view(file));
  if (line > 0) message.append(":").append(std::to_string(line));
  message.append(": ");
  if (!key.empty()) message.append("key '").append(key).append("': ");
  message.append(expected);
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
