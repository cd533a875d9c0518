#include "workbench/common/pi_expression.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace workbench {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::optional<double> ParsePiExpression(std::string_view text) {
  size_t i = 0;
  auto skip_space = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  };
  auto is_digit = [&](size_t k) {
    return k < text.size() && text[k] >= '0' && text[k] <= '9';
  };
  // One factor: a decimal number or the word pi.
  auto factor = [&]() -> std::optional<double> {
    skip_space();
    if (text.substr(i, 2) == "pi") {
      i += 2;
      return kPi;
    }
    const size_t begin = i;
    while (is_digit(i)) ++i;
    if (i < text.size() && text[i] == '.') {
      ++i;
      while (is_digit(i)) ++i;
    }
    const size_t mantissa = i - begin;
    if (mantissa == 0 || (mantissa == 1 && text[begin] == '.')) {
      return std::nullopt;
    }
    if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
      size_t k = i + 1;
      if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
      if (!is_digit(k)) return std::nullopt;
      while (is_digit(k)) ++k;
      i = k;
    }
    double value = 0.0;
    const auto [end, error] =
        std::from_chars(text.data() + begin, text.data() + i, value);
    if (error != std::errc() || end != text.data() + i) return std::nullopt;
    return value;
  };

  skip_space();
  double sign = 1.0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    sign = text[i] == '-' ? -1.0 : 1.0;
    ++i;
  }
  std::optional<double> value = factor();
  if (!value) return std::nullopt;
  double result = *value;
  while (true) {
    skip_space();
    if (i == text.size()) break;
    const char op = text[i];
    if (op != '*' && op != '/') return std::nullopt;
    ++i;
    value = factor();
    if (!value) return std::nullopt;
    result = op == '*' ? result * *value : result / *value;
  }
  result *= sign;
  if (!std::isfinite(result)) return std::nullopt;
  return result;
}

}  // namespace workbench
