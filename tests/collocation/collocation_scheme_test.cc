// Every registered scheme against polynomials it must treat exactly:
// defects vanish, interpolants reproduce, quadrature integrates, up to the
// polynomial degree the scheme's construction guarantees (Appendix B).

#include "workbench/collocation/collocation_scheme.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace workbench {
namespace {

struct SchemeCase {
  std::string name;
  int degree;
  int defect_exact;         // x (or q) polynomial degree the defects satisfy
  int interpolation_exact;  // x (or q) degree the interpolant reproduces
  int quadrature_exact;     // polynomial degree the quadrature integrates
};

std::ostream& operator<<(std::ostream& out, const SchemeCase& c) {
  return out << c.name << "_" << c.degree;
}

// p(t) = sum_k c_k t^k with fixed, non-trivial coefficients; derivatives.
double Poly(int degree, double t, int derivative) {
  double value = 0.0;
  for (int k = derivative; k <= degree; ++k) {
    double coefficient = 0.3 + 0.2 * k - 0.05 * k * k;
    for (int j = 0; j < derivative; ++j) coefficient *= (k - j);
    value += coefficient * std::pow(t, k - derivative);
  }
  return value;
}

// |a - b| <= 1e-12 max(1, |b|): round-off grows with the polynomial values.
#define EXPECT_CLOSE(a, b) \
  EXPECT_NEAR((a), (b), 1e-12 * std::max(1.0, std::abs(b)))

constexpr double kStart = 0.4;  // s, segment start
constexpr double kH = 0.7;      // s, segment length

// Applies a combination to a polynomial trajectory on the segment: X is the
// `base`-th derivative of p, Xdot the next one, A the one after.
double Apply(const PointCombination& c,
             const std::vector<CollocationPoint>& pts, int degree, int base) {
  double sum = 0.0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double t = kStart + kH * pts[i].tau;
    if (i < c.value.size()) sum += c.value[i] * Poly(degree, t, base);
    if (i < c.derivative.size()) {
      sum += kH * c.derivative[i] * Poly(degree, t, base + 1);
    }
    if (i < c.second.size()) {
      sum += kH * kH * c.second[i] * Poly(degree, t, base + 2);
    }
  }
  return sum;
}

class CollocationSchemeTest : public ::testing::TestWithParam<SchemeCase> {
 protected:
  void SetUp() override {
    scheme_ = FindScheme(GetParam().name);
    ASSERT_NE(scheme_, nullptr);
    degree_ = GetParam().degree;
    points_ = scheme_->Points(degree_);
  }
  std::shared_ptr<const CollocationScheme> scheme_;
  int degree_ = 1;
  std::vector<CollocationPoint> points_;
};

TEST_P(CollocationSchemeTest, PointsSpanTheSegment) {
  ASSERT_GE(points_.size(), 2u);
  EXPECT_EQ(points_.front().tau, 0.0);
  EXPECT_EQ(points_.back().tau, 1.0);
  EXPECT_TRUE(points_.front().has_state);
  EXPECT_TRUE(points_.back().has_state);
  for (size_t i = 1; i < points_.size(); ++i) {
    EXPECT_GT(points_[i].tau, points_[i - 1].tau);
  }
}

TEST_P(CollocationSchemeTest, DefectsVanishOnExactPolynomials) {
  const int p = GetParam().defect_exact;
  for (const DefectEquation& d : scheme_->Defects(degree_)) {
    const int base = d.rows == DefectRows::kVelocity ? 1 : 0;
    EXPECT_CLOSE(Apply(d.combination, points_, p, base), 0.0);
  }
  // Sharpness: at least one defect is violated at degree p + 1.
  double largest = 0.0;
  for (const DefectEquation& d : scheme_->Defects(degree_)) {
    const int base = d.rows == DefectRows::kVelocity ? 1 : 0;
    largest =
        std::max(largest, std::abs(Apply(d.combination, points_, p + 1, base)));
  }
  EXPECT_GT(largest, 1e-6);
}

TEST_P(CollocationSchemeTest, InterpolantReproducesExactPolynomials) {
  const int p = GetParam().interpolation_exact;
  // First-order schemes treat v like q: test v rows on a v of degree p.
  const int pv = scheme_->second_order() ? p : p + 1;
  for (double tau : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const StateInterpolation s = scheme_->InterpolateState(tau, degree_);
    const double t = kStart + kH * tau;
    EXPECT_CLOSE(Apply(s.position, points_, p, 0), Poly(p, t, 0))
        << "tau " << tau;
    EXPECT_CLOSE(Apply(s.position_rate, points_, p, 0), kH * Poly(p, t, 1));
    EXPECT_CLOSE(Apply(s.velocity, points_, pv, 1), Poly(pv, t, 1));
    EXPECT_CLOSE(Apply(s.velocity_rate, points_, pv, 1), kH * Poly(pv, t, 2));
  }
}

TEST_P(CollocationSchemeTest, DerivedStatesReproduceExactPolynomials) {
  const int p = GetParam().interpolation_exact;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (points_[i].has_state) continue;
    const PointCombination c = scheme_->DerivedState(i, degree_);
    EXPECT_CLOSE(Apply(c, points_, p, 0),
                 Poly(p, kStart + kH * points_[i].tau, 0));
  }
}

TEST_P(CollocationSchemeTest, QuadratureIntegratesExactPolynomials) {
  const std::vector<double> w = scheme_->QuadratureWeights(degree_);
  ASSERT_EQ(w.size(), points_.size());
  const int p = GetParam().quadrature_exact;
  double sum = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    sum += w[i] * kH * Poly(p + 1, kStart + kH * points_[i].tau, 1);
  }
  // The integrand has degree p; its integral is the difference of p + 1.
  EXPECT_CLOSE(sum, Poly(p + 1, kStart + kH, 0) - Poly(p + 1, kStart, 0));
}

TEST_P(CollocationSchemeTest, ControlInterpolationIsAPartitionOfUnity) {
  for (double tau : {0.0, 0.3, 1.0}) {
    const std::vector<double> w = scheme_->InterpolateControl(tau, degree_);
    ASSERT_EQ(w.size(), points_.size());
    double sum = 0.0;
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-13);
  }
}

// u and lambda at a point enter the dynamics only where the point is
// collocated, so the interpolant must reproduce them there and ignore the
// others (backward Euler and Radau do not collocate knot k in segment k).
TEST_P(CollocationSchemeTest, ControlInterpolationUsesCollocatedPointsOnly) {
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].collocated) continue;
    const std::vector<double> w =
        scheme_->InterpolateControl(points_[i].tau, degree_);
    for (size_t j = 0; j < points_.size(); ++j) {
      EXPECT_NEAR(w[j], i == j ? 1.0 : 0.0, 1e-12) << "point " << i;
    }
  }
  for (double tau : {0.0, 0.3, 0.7, 1.0}) {
    const std::vector<double> w = scheme_->InterpolateControl(tau, degree_);
    for (size_t j = 0; j < points_.size(); ++j) {
      if (!points_[j].collocated) {
        EXPECT_EQ(w[j], 0.0) << "point " << j;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryScheme, CollocationSchemeTest,
    ::testing::Values(SchemeCase{"backward_euler", 1, 1, 1, 0},
                      SchemeCase{"trapezoidal", 1, 2, 2, 1},
                      SchemeCase{"trapezoidal_2nd", 1, 3, 3, 1},
                      SchemeCase{"hermite_simpson", 1, 3, 3, 3},
                      SchemeCase{"hermite_simpson_compressed", 1, 4, 3, 3},
                      SchemeCase{"hermite_simpson_2nd", 1, 4, 4, 3},
                      SchemeCase{"radau", 1, 1, 1, 0},
                      SchemeCase{"radau", 2, 2, 2, 2},
                      SchemeCase{"radau", 3, 3, 3, 4},
                      SchemeCase{"radau", 5, 5, 5, 8},
                      SchemeCase{"radau", 9, 9, 9, 16}),
    [](const ::testing::TestParamInfo<SchemeCase>& param_info) {
      return param_info.param.name + "_" +
             std::to_string(param_info.param.degree);
    });

TEST(SchemeRegistryTest, EveryNameResolvesAndUnknownIsNull) {
  EXPECT_EQ(SchemeNames().size(), 7u);
  for (const std::string& name : SchemeNames()) {
    ASSERT_NE(FindScheme(name), nullptr) << name;
    EXPECT_EQ(FindScheme(name)->name(), name);
  }
  EXPECT_EQ(FindScheme("runge_kutta_99"), nullptr);
}

// Radau IIA nodes for d = 3 (Hairer & Wanner, Table IV.5.5):
// (4 - sqrt 6)/10, (4 + sqrt 6)/10, 1.
TEST(RadauTest, NodesMatchPublishedValues) {
  const auto radau = FindScheme("radau");
  const auto points = radau->Points(3);
  EXPECT_NEAR(points[1].tau, (4.0 - std::sqrt(6.0)) / 10.0, 1e-15);
  EXPECT_NEAR(points[2].tau, (4.0 + std::sqrt(6.0)) / 10.0, 1e-15);
  EXPECT_EQ(points[3].tau, 1.0);
  EXPECT_NEAR(radau->Points(2)[1].tau, 1.0 / 3.0, 1e-15);
  EXPECT_EQ(radau->order(3), 5);
}

}  // namespace
}  // namespace workbench
