#ifndef WORKBENCH_NLP_FEATURE_CHAIN_RULE_H_
#define WORKBENCH_NLP_FEATURE_CHAIN_RULE_H_

// Closed-form derivatives of a block c(z) = g(y(z)) whose n inputs reach
// its outputs through F features: y_0 = s(z_0..z_{k-1}), a scalar with a
// known gradient and Hessian (a gap, a slip velocity), and
// y_f = z_{k+f-1} (f = 1..F-1, n = k + F - 1). The outer g, a few products
// of features, is evaluated once in nested duals over the F features; with
// G = sum_r w_r g_r and subscripts for derivatives along features:
//
//   dc_r/dz_i = g_r,0 ds/dz_i  (i < k),   dc_r/dz_{k+f-1} = g_r,f     (F.1)
//   H = G_0 d2s/dz2 + G_00 ds ds^T                 on (i < k, j < k)
//     + G_0f ds/dz_i                               on (i < k, k+f-1)
//     + G_fh                                       on (k+f-1, k+h-1)  (F.2)

#include <array>
#include <stdexcept>

#include "workbench/autodiff/dual.h"

namespace workbench {

template <int F>
using FeatureDual = Dual<Dual<double, F>, F>;

// s at z: its value, gradient (k) and Hessian (k x k, column major).
struct ScalarFeature {
  int size;  // k
  double value;
  const double* gradient;
  const double* hessian;
};

namespace internal {
inline constexpr int kMaxFeatureOutputs = 8;

inline void CheckFeatureOutputs(int outputs) {
  if (outputs > kMaxFeatureOutputs) {
    throw std::logic_error("feature chain rule: too many outputs");
  }
}

// g and its second feature derivatives: out[r].a.a = g_r, out[r].a.v[f] =
// g_r,f, out[r].v[f].v[h] = g_r,fh.
template <int F, typename Outer>
std::array<FeatureDual<F>, kMaxFeatureOutputs> EvaluateOuter(
    const ScalarFeature& s, const double* rest, int outputs,
    const Outer& outer) {
  CheckFeatureOutputs(outputs);
  std::array<FeatureDual<F>, F> y;
  for (int f = 0; f < F; ++f) {
    const double value = f == 0 ? s.value : rest[f - 1];
    y[f] = FeatureDual<F>(Dual<double, F>(value, f));
    y[f].v[f] = Dual<double, F>(1.0);
  }
  std::array<FeatureDual<F>, kMaxFeatureOutputs> out;
  outer(y.data(), out.data());
  return out;
}
}  // namespace internal

// c (outputs) and the Jacobian (outputs x n, column major) by eq. F.1, g's
// first derivatives by one first-order dual evaluation.
template <int F, typename Outer>
void FeatureJacobian(const ScalarFeature& s, const double* rest, int outputs,
                     const Outer& outer, double* c, double* jacobian) {
  internal::CheckFeatureOutputs(outputs);
  std::array<Dual<double, F>, F> y;
  for (int f = 0; f < F; ++f) {
    y[f] = Dual<double, F>(f == 0 ? s.value : rest[f - 1], f);
  }
  std::array<Dual<double, F>, internal::kMaxFeatureOutputs> out;
  outer(y.data(), out.data());
  const int k = s.size;
  for (int r = 0; r < outputs; ++r) {
    c[r] = out[r].a;
    for (int i = 0; i < k; ++i) {
      jacobian[i * outputs + r] = out[r].v[0] * s.gradient[i];
    }
    for (int f = 1; f < F; ++f) {
      jacobian[(k + f - 1) * outputs + r] = out[r].v[f];
    }
  }
}

// The Hessian (n x n, column major) of sum_r w_r c_r by eq. F.2.
template <int F, typename Outer>
void FeatureHessian(const ScalarFeature& s, const double* rest, int outputs,
                    const Outer& outer, const double* w, double* hessian) {
  const auto out = internal::EvaluateOuter<F>(s, rest, outputs, outer);
  std::array<double, F> g{};
  std::array<std::array<double, F>, F> gg{};
  for (int r = 0; r < outputs; ++r) {
    for (int f = 0; f < F; ++f) {
      g[f] += w[r] * out[r].a.v[f];
      for (int h = 0; h < F; ++h) gg[f][h] += w[r] * out[r].v[f].v[h];
    }
  }
  const int k = s.size;
  const int n = k + F - 1;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) {
      hessian[j * n + i] = g[0] * s.hessian[j * k + i] +
                           gg[0][0] * s.gradient[i] * s.gradient[j];
    }
  }
  for (int f = 1; f < F; ++f) {
    for (int i = 0; i < k; ++i) {
      hessian[(k + f - 1) * n + i] = gg[0][f] * s.gradient[i];
      hessian[i * n + k + f - 1] = gg[0][f] * s.gradient[i];
    }
    for (int h = 1; h < F; ++h) {
      hessian[(k + h - 1) * n + k + f - 1] = gg[f][h];
    }
  }
}

}  // namespace workbench

#endif  // WORKBENCH_NLP_FEATURE_CHAIN_RULE_H_
