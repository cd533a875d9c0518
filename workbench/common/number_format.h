#ifndef WORKBENCH_COMMON_NUMBER_FORMAT_H_
#define WORKBENCH_COMMON_NUMBER_FORMAT_H_

// Numbers as text for messages, logs and result files, by printf's rules.

#include <cstdio>
#include <string>

namespace workbench {

// `value` with `digits` significant digits, printf "%.*g": 0.0125 -> "0.0125"
// (digits 3), 1.5e-7 -> "1.5e-07".
inline std::string FormatSignificant(double value, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

// `value` in scientific notation with `digits` decimals, printf "%.*e":
// 0.0125 -> "1.250e-02" (digits 3).
inline std::string FormatScientific(double value, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*e", digits, value);
  return buffer;
}

}  // namespace workbench

#endif  // WORKBENCH_COMMON_NUMBER_FORMAT_H_
