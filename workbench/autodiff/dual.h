#ifndef WORKBENCH_AUTODIFF_DUAL_H_
#define WORKBENCH_AUTODIFF_DUAL_H_

// Forward-mode dual number a + sum_i v_i e_i (e_i e_j = 0), nestable:
// Dual<Dual<double, N>, M> carries second derivatives (forward over forward,
// as nested ceres::Jet). Unlike a nested ceres::Jet it converts implicitly
// from double, which Eigen's decompositions need (they write Scalar(0)), so
// M(q) can be factorized with nested derivatives.
//
// Each function f applies the chain rule f(a + v e) = f(a) + f'(a) v e, with
// f'(a) evaluated in the inner scalar type, so nesting differentiates f'.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

namespace workbench {

// Inlined everywhere: the nested type's arithmetic is the hot path of exact
// Hessians, and a call per scalar operation costs more than the operation.
#define WORKBENCH_DUAL_INLINE [[gnu::always_inline]] inline

template <typename T, int N>
struct Dual {
  T a{};                 // value
  std::array<T, N> v{};  // derivative along each of the N seeded directions

  Dual() = default;
  Dual(double value) : a(value) {}  // NOLINT(google-explicit-constructor)
  template <typename U = T,
            typename = std::enable_if_t<!std::is_same_v<U, double>>>
  Dual(const T& value) : a(value) {}  // NOLINT(google-explicit-constructor)
  // Value with derivative 1 along direction k.
  Dual(const T& value, int k) : a(value) { v[k] = T(1.0); }

  WORKBENCH_DUAL_INLINE Dual& operator+=(const Dual& o) {
    a += o.a;
    for (int i = 0; i < N; ++i) v[i] += o.v[i];
    return *this;
  }
  WORKBENCH_DUAL_INLINE Dual& operator-=(const Dual& o) {
    a -= o.a;
    for (int i = 0; i < N; ++i) v[i] -= o.v[i];
    return *this;
  }
  WORKBENCH_DUAL_INLINE Dual& operator*=(const Dual& o) {
    return *this = *this * o;
  }
  WORKBENCH_DUAL_INLINE Dual& operator/=(const Dual& o) {
    return *this = *this / o;
  }

  WORKBENCH_DUAL_INLINE friend Dual operator+(const Dual& x) { return x; }
  WORKBENCH_DUAL_INLINE friend Dual operator-(const Dual& x) {
    Dual r;
    r.a = -x.a;
    for (int i = 0; i < N; ++i) r.v[i] = -x.v[i];
    return r;
  }
  WORKBENCH_DUAL_INLINE friend Dual operator+(Dual x, const Dual& y) {
    return x += y;
  }
  WORKBENCH_DUAL_INLINE friend Dual operator-(Dual x, const Dual& y) {
    return x -= y;
  }
  WORKBENCH_DUAL_INLINE friend Dual operator*(const Dual& x, const Dual& y) {
    Dual r;
    r.a = x.a * y.a;
    for (int i = 0; i < N; ++i) r.v[i] = x.a * y.v[i] + y.a * x.v[i];
    return r;
  }
  WORKBENCH_DUAL_INLINE friend Dual operator/(const Dual& x, const Dual& y) {
    Dual r;
    const T inv = T(1.0) / y.a;
    r.a = x.a * inv;
    for (int i = 0; i < N; ++i) r.v[i] = (x.v[i] - r.a * y.v[i]) * inv;
    return r;
  }
  // Applies f(a + v e) = f(a) + df v e, given f(a) and df = f'(a).
  WORKBENCH_DUAL_INLINE static Dual Chain(const T& value, const T& df,
                                          const Dual& x) {
    Dual r;
    r.a = value;
    for (int i = 0; i < N; ++i) r.v[i] = df * x.v[i];
    return r;
  }

  friend bool operator<(const Dual& x, const Dual& y) { return x.a < y.a; }
  friend bool operator>(const Dual& x, const Dual& y) { return x.a > y.a; }
  friend bool operator<=(const Dual& x, const Dual& y) { return x.a <= y.a; }
  friend bool operator>=(const Dual& x, const Dual& y) { return x.a >= y.a; }
  friend bool operator==(const Dual& x, const Dual& y) { return x.a == y.a; }
  friend bool operator!=(const Dual& x, const Dual& y) { return x.a != y.a; }
};

template <typename T, int N>
Dual<T, N> sin(const Dual<T, N>& x) {
  using std::cos;
  using std::sin;
  return Dual<T, N>::Chain(sin(x.a), cos(x.a), x);
}
template <typename T, int N>
Dual<T, N> cos(const Dual<T, N>& x) {
  using std::cos;
  using std::sin;
  return Dual<T, N>::Chain(cos(x.a), -sin(x.a), x);
}
template <typename T, int N>
Dual<T, N> tan(const Dual<T, N>& x) {
  using std::tan;
  const T t = tan(x.a);
  return Dual<T, N>::Chain(t, T(1.0) + t * t, x);
}
template <typename T, int N>
Dual<T, N> exp(const Dual<T, N>& x) {
  using std::exp;
  const T e = exp(x.a);
  return Dual<T, N>::Chain(e, e, x);
}
template <typename T, int N>
Dual<T, N> log(const Dual<T, N>& x) {
  using std::log;
  return Dual<T, N>::Chain(log(x.a), T(1.0) / x.a, x);
}
template <typename T, int N>
Dual<T, N> sqrt(const Dual<T, N>& x) {
  using std::sqrt;
  const T s = sqrt(x.a);
  return Dual<T, N>::Chain(s, T(0.5) / s, x);
}
template <typename T, int N>
Dual<T, N> tanh(const Dual<T, N>& x) {
  using std::tanh;
  const T t = tanh(x.a);
  return Dual<T, N>::Chain(t, T(1.0) - t * t, x);
}
template <typename T, int N>
Dual<T, N> abs(const Dual<T, N>& x) {
  return x.a < T(0.0) ? -x : x;
}
template <typename T, int N>
Dual<T, N> atan2(const Dual<T, N>& y, const Dual<T, N>& x) {
  using std::atan2;
  const T denominator = T(1.0) / (x.a * x.a + y.a * y.a);
  Dual<T, N> r;
  r.a = atan2(y.a, x.a);
  for (int i = 0; i < N; ++i) {
    r.v[i] = (x.a * y.v[i] - y.a * x.v[i]) * denominator;
  }
  return r;
}
template <typename T, int N>
Dual<T, N> pow(const Dual<T, N>& x, double p) {
  using std::pow;
  return Dual<T, N>::Chain(pow(x.a, p), T(p) * pow(x.a, p - 1.0), x);
}
template <typename T, int N>
bool isfinite(const Dual<T, N>& x) {
  using std::isfinite;
  if (!isfinite(x.a)) return false;
  for (int i = 0; i < N; ++i) {
    if (!isfinite(x.v[i])) return false;
  }
  return true;
}
template <typename T, int N>
bool isnan(const Dual<T, N>& x) {
  using std::isnan;
  return isnan(x.a);
}

// Eigen::NumTraits of a scalar that carries derivatives on a double value
// (Dual, TapedDual): real, signed, to be initialized, with double's limits;
// the read, add and multiply costs (Eigen's units) are the scalar's own.
template <typename Scalar, int kReadCost, int kAddCost, int kMulCost>
struct DerivativeScalarNumTraits {
  using Real = Scalar;
  using NonInteger = Scalar;
  using Nested = Scalar;
  using Literal = Scalar;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = kReadCost,
    AddCost = kAddCost,
    MulCost = kMulCost,
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static Real infinity() {
    return Real(std::numeric_limits<double>::infinity());
  }
  static Real quiet_NaN() {
    return Real(std::numeric_limits<double>::quiet_NaN());
  }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};

}  // namespace workbench

namespace Eigen {
template <typename T, int N>
struct NumTraits<workbench::Dual<T, N>>
    : workbench::DerivativeScalarNumTraits<
          workbench::Dual<T, N>, (N + 1) * NumTraits<T>::ReadCost,
          (N + 1) * NumTraits<T>::AddCost,
          (2 * N + 1) * NumTraits<T>::MulCost> {};
}  // namespace Eigen

#endif  // WORKBENCH_AUTODIFF_DUAL_H_
