#ifndef WORKBENCH_AUTODIFF_SCALAR_TYPES_H_
#define WORKBENCH_AUTODIFF_SCALAR_TYPES_H_

#include <ceres/jet.h>

#include <Eigen/Core>

#include "workbench/autodiff/dual.h"
#include "workbench/autodiff/taped_dual.h"

namespace workbench {

// Scalar types every model evaluates with. Forward-mode automatic
// differentiation seeds kJetChunk directions per pass (the chunking of Ceres'
// DynamicAutoDiffCostFunction). Jet1 gives first derivatives and is the type
// Ceres cost functors see; TapedJet2 gives second derivatives by forward
// over reverse (taped_dual.h), kJetChunk Hessian columns per taped
// evaluation. Forward over forward (Dual<Dual1, N>, dual.h) computes the
// same columns in n / kJetChunk times more passes; it is not instantiated for
// the models and blocks, and the tests use it as an independent reference on
// elementary functions (taped_dual_test).
inline constexpr int kJetChunk = 8;
using Jet1 = ceres::Jet<double, kJetChunk>;
using Dual1 = Dual<double, kJetChunk>;
using TapedJet2 = TapedDual<kJetChunk>;

template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Vector2 = Eigen::Matrix<T, 2, 1>;

// Converts a double to any scalar type, nested Jets included (a nested
// Jet's constructor from its inner scalar is explicit, so T(1.0) fails).
template <typename T>
struct ScalarFromDouble {
  static T Convert(double value) { return T(value); }
};
template <typename T, int N>
struct ScalarFromDouble<ceres::Jet<T, N>> {
  static ceres::Jet<T, N> Convert(double value) {
    return ceres::Jet<T, N>(ScalarFromDouble<T>::Convert(value));
  }
};
template <typename T>
T FromDouble(double value) {
  return ScalarFromDouble<T>::Convert(value);
}

// The double value of any scalar (the innermost Jet's value part).
inline double ToDouble(double value) { return value; }
template <typename T, int N>
double ToDouble(const ceres::Jet<T, N>& value) {
  return ToDouble(value.a);
}
template <typename T, int N>
double ToDouble(const Dual<T, N>& value) {
  return ToDouble(value.a);
}

// Calls MACRO(T) for each scalar type the library instantiates.
#define WORKBENCH_FOR_EACH_SCALAR(MACRO) \
  MACRO(double)                          \
  MACRO(::workbench::Jet1)               \
  MACRO(::workbench::TapedJet2)

}  // namespace workbench

#endif  // WORKBENCH_AUTODIFF_SCALAR_TYPES_H_
