#ifndef WORKBENCH_COMMON_PI_EXPRESSION_H_
#define WORKBENCH_COMMON_PI_EXPRESSION_H_

#include <optional>
#include <string_view>

namespace workbench {

// Evaluates a number or a product/quotient of numbers and `pi` with an
// optional leading sign ("-pi/4", "0.8*pi", "5/3*pi"). Empty when the text
// is not such an expression or its value is not finite.
std::optional<double> ParsePiExpression(std::string_view text);

}  // namespace workbench

#endif  // WORKBENCH_COMMON_PI_EXPRESSION_H_
