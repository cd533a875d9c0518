// Forward-over-reverse Hessians (TapedDual) against nested forward duals and
// central differences of the exact gradient.

#include "workbench/autodiff/taped_dual.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <vector>

#include "workbench/autodiff/scalar_types.h"

namespace workbench {
namespace {

constexpr int kDirections = 4;
using Taped = TapedDual<kDirections>;
using Tangent = Dual<double, kDirections>;
using Nested = Dual<Dual<double, 1>, 1>;

// Every elementary operation of the model code, in a function of four
// inputs (values kept inside the functions' domains).
template <typename T>
T Elementary(const T* z) {
  using std::abs;
  using std::atan2;
  using std::cos;
  using std::exp;
  using std::log;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tan;
  using std::tanh;
  const T a = sin(z[0]) * cos(z[1]) + tan(T(0.3) * z[2]);
  const T b = exp(T(0.2) * z[0] * z[3]) / (T(2.0) + z[1] * z[1]);
  const T c = log(T(3.0) + z[2] * z[2]) * sqrt(T(1.5) + z[3] * z[3]);
  const T d = tanh(z[0] - z[3]) + atan2(z[1], T(2.0) + z[2]);
  const T e = pow(T(1.2) + z[0] * z[0], 1.7) - abs(z[2] - T(5.0)) * z[1];
  T s = a * b;
  s += c;
  s -= -d;
  s *= T(1.0) + T(0.1) * e;
  s /= T(4.0) + z[3] * z[3];
  return s + (z[0] < z[1] ? z[0] : z[1]);  // a comparison, as abs needs
}

// Solves M(z) x = b with M(z) symmetric positive definite by Eigen's LLT
// (as the explicit dynamics form does) and returns b^T x.
template <typename T>
T QuadraticFormOfInverse(const T* z) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 3, 3> m;
  m << T(4.0) + sin(z[0]), z[1] * T(0.3), T(0.2) * z[2] * z[0],  //
      z[1] * T(0.3), T(5.0) + cos(z[1] * z[3]), T(0.1) * z[3],   //
      T(0.2) * z[2] * z[0], T(0.1) * z[3], T(6.0) + z[2] * z[2];
  Eigen::Matrix<T, 3, 1> b;
  b << z[3], T(1.0), z[0] * z[1];
  const Eigen::Matrix<T, 3, 1> x = m.llt().solve(b);
  return b.dot(x);
}

// Gradient and Hessian of f at z by one taped evaluation and reverse sweep
// with all four directions seeded.
template <typename F>
void ForwardOverReverse(const F& f, const Eigen::Vector4d& z,
                        Eigen::Vector4d* gradient, Eigen::Matrix4d* hessian) {
  HessianTape<kDirections> tape;
  Taped zt[kDirections];
  for (int i = 0; i < kDirections; ++i) {
    zt[i] = Taped::Leaf(Tangent(z[i], i), &tape);
  }
  const Taped value = f(zt);
  std::vector<Tangent>& adjoints = tape.ResetAdjoints();
  adjoints[value.index].a = 1.0;
  tape.Reverse();
  for (int i = 0; i < kDirections; ++i) {
    (*gradient)[i] = adjoints[zt[i].index].a;
    for (int k = 0; k < kDirections; ++k) {
      (*hessian)(i, k) = adjoints[zt[i].index].v[k];
    }
  }
}

// The Hessian by nested forward duals, one pair of directions at a time.
template <typename F>
Eigen::Matrix4d ForwardOverForward(const F& f, const Eigen::Vector4d& z) {
  Eigen::Matrix4d hessian;
  for (int i = 0; i < kDirections; ++i) {
    for (int j = 0; j < kDirections; ++j) {
      Nested zn[kDirections];
      for (int k = 0; k < kDirections; ++k) zn[k] = Nested(z[k]);
      zn[i].v[0] = Dual<double, 1>(1.0);
      zn[j].a.v[0] += 1.0;
      hessian(i, j) = f(zn).v[0].v[0];
    }
  }
  return hessian;
}

template <typename F>
void ExpectExactSecondDerivatives(const F& f) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector4d z(uniform(rng), uniform(rng), uniform(rng),
                            uniform(rng));
    Eigen::Vector4d gradient;
    Eigen::Matrix4d hessian;
    ForwardOverReverse(f, z, &gradient, &hessian);
    const Eigen::Matrix4d reference = ForwardOverForward(f, z);
    EXPECT_LE((hessian - reference).cwiseAbs().maxCoeff(),
              1e-12 * (1.0 + reference.cwiseAbs().maxCoeff()));
    EXPECT_LE((hessian - hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    // Central differences of the taped gradient.
    const double h = 1e-6;
    Eigen::Matrix4d difference;
    for (int k = 0; k < kDirections; ++k) {
      Eigen::Vector4d zp = z, zm = z, gp, gm;
      Eigen::Matrix4d unused;
      zp[k] += h;
      zm[k] -= h;
      ForwardOverReverse(f, zp, &gp, &unused);
      ForwardOverReverse(f, zm, &gm, &unused);
      difference.col(k) = (gp - gm) / (2.0 * h);
    }
    EXPECT_LE((hessian - difference).cwiseAbs().maxCoeff(),
              1e-6 * (1.0 + hessian.cwiseAbs().maxCoeff()));
    // The value parts of the adjoints are the gradient.
    for (int k = 0; k < kDirections; ++k) {
      Nested zn[kDirections];
      for (int i = 0; i < kDirections; ++i) zn[i] = Nested(z[i]);
      zn[k].v[0] = Dual<double, 1>(1.0);
      EXPECT_NEAR(gradient[k], f(zn).v[0].a,
                  1e-12 * (1.0 + std::abs(gradient[k])));
    }
  }
}

TEST(TapedDualTest, ElementaryFunctionsMatchForwardOverForward) {
  ExpectExactSecondDerivatives([](const auto* z) { return Elementary(z); });
}

TEST(TapedDualTest, CholeskySolveMatchesForwardOverForward) {
  ExpectExactSecondDerivatives(
      [](const auto* z) { return QuadraticFormOfInverse(z); });
}

TEST(TapedDualTest, ConstantsAreNotRecorded) {
  HessianTape<kDirections> tape;
  const Taped x = Taped::Leaf(Tangent(2.0, 0), &tape);
  const Taped constant = sin(Taped(1.0)) * Taped(3.0) + Taped(2.0);
  EXPECT_EQ(constant.index, -1);
  EXPECT_EQ(tape.size(), 1);  // the leaf only
  const Taped y = x * constant;
  EXPECT_EQ(tape.size(), 2);
  EXPECT_DOUBLE_EQ(ToDouble(y), 2.0 * (std::sin(1.0) * 3.0 + 2.0));
  std::vector<Tangent>& adjoints = tape.ResetAdjoints();
  adjoints[y.index].a = 1.0;
  tape.Reverse();
  EXPECT_DOUBLE_EQ(adjoints[x.index].a, std::sin(1.0) * 3.0 + 2.0);
  EXPECT_DOUBLE_EQ(adjoints[x.index].v[0], 0.0);  // y is linear in x
}

// Only some directions seeded (the nonlinear inputs of a block): the seeded
// columns of the Hessian, including their rows on the unseeded inputs.
TEST(TapedDualTest, SeededColumnsIncludeUnseededRows) {
  const Eigen::Vector4d z(0.3, -0.4, 0.8, 0.1);
  HessianTape<kDirections> tape;
  Taped zt[kDirections];
  for (int i = 0; i < kDirections; ++i)
    zt[i] = Taped::Leaf(Tangent(z[i]), &tape);
  zt[1].value.v[0] = 1.0;  // only input 1 seeded, as direction 0
  const Taped value = Elementary(zt);
  std::vector<Tangent>& adjoints = tape.ResetAdjoints();
  adjoints[value.index].a = 1.0;
  tape.Reverse();
  const Eigen::Matrix4d reference =
      ForwardOverForward([](const auto* v) { return Elementary(v); }, z);
  for (int i = 0; i < kDirections; ++i) {
    EXPECT_NEAR(adjoints[zt[i].index].v[0], reference(i, 1),
                1e-12 * (1.0 + std::abs(reference(i, 1))));
  }
}

}  // namespace
}  // namespace workbench
