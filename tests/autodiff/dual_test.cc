// The nestable dual number against closed-form first and second derivatives.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "workbench/autodiff/scalar_types.h"

namespace workbench {
namespace {

using D2 = Dual<Dual<double, 1>, 1>;

// x seeded in both levels: f(x).v[0].a = f'(x), f(x).v[0].v[0] = f''(x).
D2 Seed(double x) {
  D2 d(Dual<double, 1>(x, 0));
  d.v[0] = Dual<double, 1>(1.0);
  return d;
}

struct Case {
  const char* name;
  D2 (*f)(const D2&);
  double (*df)(double);
  double (*d2f)(double);
};

TEST(DualTest, ElementaryFunctionsHaveExactFirstAndSecondDerivatives) {
  const Case cases[] = {
      {"sin", [](const D2& x) { return sin(x); },
       [](double x) { return std::cos(x); },
       [](double x) { return -std::sin(x); }},
      {"cos", [](const D2& x) { return cos(x); },
       [](double x) { return -std::sin(x); },
       [](double x) { return -std::cos(x); }},
      {"tan", [](const D2& x) { return tan(x); },
       [](double x) { return 1.0 / (std::cos(x) * std::cos(x)); },
       [](double x) {
         return 2.0 * std::tan(x) / (std::cos(x) * std::cos(x));
       }},
      {"exp", [](const D2& x) { return exp(x); },
       [](double x) { return std::exp(x); },
       [](double x) { return std::exp(x); }},
      {"log", [](const D2& x) { return log(x); },
       [](double x) { return 1.0 / x; },
       [](double x) { return -1.0 / (x * x); }},
      {"sqrt", [](const D2& x) { return sqrt(x); },
       [](double x) { return 0.5 / std::sqrt(x); },
       [](double x) { return -0.25 / (x * std::sqrt(x)); }},
      {"tanh", [](const D2& x) { return tanh(x); },
       [](double x) { return 1.0 - std::tanh(x) * std::tanh(x); },
       [](double x) {
         const double t = std::tanh(x);
         return -2.0 * t * (1.0 - t * t);
       }},
      {"pow2.5", [](const D2& x) { return pow(x, 2.5); },
       [](double x) { return 2.5 * std::pow(x, 1.5); },
       [](double x) { return 3.75 * std::pow(x, 0.5); }},
      {"x/(1+x*x)", [](const D2& x) { return x / (D2(1.0) + x * x); },
       [](double x) { return (1 - x * x) / std::pow(1 + x * x, 2); },
       [](double x) {
         return (2 * x * x * x - 6 * x) / std::pow(1 + x * x, 3);
       }},
  };
  for (const Case& c : cases) {
    for (double x : {0.3, 0.9, 1.4}) {
      const D2 y = c.f(Seed(x));
      EXPECT_NEAR(y.v[0].a, c.df(x), 1e-13 * std::max(1.0, std::abs(c.df(x))))
          << c.name << " at " << x;
      EXPECT_NEAR(y.a.v[0], c.df(x), 1e-13 * std::max(1.0, std::abs(c.df(x))))
          << c.name << " at " << x;
      EXPECT_NEAR(y.v[0].v[0], c.d2f(x),
                  1e-12 * std::max(1.0, std::abs(c.d2f(x))))
          << c.name << " at " << x;
    }
  }
}

// atan2(y, x): d/dy = x/r^2, d2/dy2 = -2xy/r^4 (x held fixed).
TEST(DualTest, Atan2PartialDerivatives) {
  const double x = 0.7, y = -0.4, r2 = x * x + y * y;
  const D2 result = atan2(Seed(y), D2(x));
  EXPECT_NEAR(result.a.a, std::atan2(y, x), 1e-15);
  EXPECT_NEAR(result.v[0].a, x / r2, 1e-14);
  EXPECT_NEAR(result.v[0].v[0], -2 * x * y / (r2 * r2), 1e-13);
}

// Implicit conversion from double is what lets Eigen's Cholesky run on the
// nested type: solve a 2x2 SPD system whose matrix depends on the variable.
TEST(DualTest, EigenCholeskyDifferentiatesTwice) {
  // A(s) = [[2 + s, 1], [1, 3]], b = [1, 0]; x0(s) = 3 / (3 (2 + s) - 1).
  const double s = 0.25;
  Eigen::Matrix<D2, 2, 2> a;
  a << D2(2.0) + Seed(s), D2(1.0), D2(1.0), D2(3.0);
  const Eigen::Matrix<D2, 2, 1> b(D2(1.0), D2(0.0));
  const Eigen::Matrix<D2, 2, 1> x = a.llt().solve(b);
  const double d = 3 * (2 + s) - 1;
  EXPECT_NEAR(x[0].a.a, 3 / d, 1e-15);
  EXPECT_NEAR(x[0].v[0].a, -9 / (d * d), 1e-14);
  EXPECT_NEAR(x[0].v[0].v[0], 54 / (d * d * d), 1e-13);
}

}  // namespace
}  // namespace workbench
