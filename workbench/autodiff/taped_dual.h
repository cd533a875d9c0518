#ifndef WORKBENCH_AUTODIFF_TAPED_DUAL_H_
#define WORKBENCH_AUTODIFF_TAPED_DUAL_H_

// Forward-over-reverse second derivatives (Griewank & Walther, "Evaluating
// Derivatives", 2nd ed., SIAM 2008, ch. 5.2-5.3 and 9: "second-order
// adjoints"): a reverse-mode scalar whose values, recorded partials and
// adjoints are forward duals Dual<double, N>.
//
// Evaluating c(z) with TapedDual records one node per elementary operation
// v_k = phi_k(v_j, v_l) on a HessianTape: its parents and the partials
// d phi_k / d v_j, each evaluated in Dual<double, N>, i.e. carrying its own
// derivative along the N seeded directions d_1..d_N (the inputs' tangents).
// The reverse sweep from the seeds  vbar_out_r = w_r
//
//   vbar_j += (d phi_k / d v_j) * vbar_k      (products of duals)
//
// propagates, in the value parts, the adjoint vector g = sum_r w_r dc_r/dz
// and, in the tangent parts, its directional derivatives (d/dt) g(z + t d_k)
// = H d_k with H = sum_r w_r d2c_r/dz2. One recording and one sweep with the
// N directions seeded on N inputs therefore give N whole columns of H, at a
// cost of a small multiple of N + 1 function evaluations, instead of the
// O(n N) of forward over forward.
//
// Operations with constant operands only are not recorded (index -1); the
// tape is the one of the first active operand, so no global state is read
// per operation. Thread safety: one tape per thread (see Local()).

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "workbench/autodiff/dual.h"

namespace workbench {

template <int N>
class HessianTape {
 public:
  using Value = Dual<double, N>;
  struct Node {
    int parent[2];
    Value partial[2];
  };

  // The calling thread's tape (reused: no allocation once it has grown).
  static HessianTape& Local() {
    thread_local HessianTape tape;
    return tape;
  }

  void Clear() { nodes_.clear(); }
  int size() const { return static_cast<int>(nodes_.size()); }

  // A node without parents: an independent variable.
  int PushLeaf() {
    nodes_.push_back(Node{{-1, -1}, {}});
    return size() - 1;
  }
  int Push(int parent0, const Value& partial0, int parent1,
           const Value& partial1) {
    nodes_.push_back(Node{{parent0, parent1}, {partial0, partial1}});
    return size() - 1;
  }

  // Adjoints of every node, zeroed; the caller seeds the outputs' entries
  // and then calls Reverse().
  std::vector<Value>& ResetAdjoints() {
    adjoints_.assign(nodes_.size(), Value(0.0));
    return adjoints_;
  }
  const std::vector<Value>& adjoints() const { return adjoints_; }

  // vbar_parent += partial * vbar_node, from the last node to the first.
  void Reverse() {
    for (int k = size() - 1; k >= 0; --k) {
      const Node& node = nodes_[k];
      const Value& adjoint = adjoints_[k];
      for (int j = 0; j < 2; ++j) {
        const int p = node.parent[j];
        if (p < 0) continue;
        const Value& d = node.partial[j];
        Value& target = adjoints_[p];
        target.a += d.a * adjoint.a;
        for (int i = 0; i < N; ++i) {
          target.v[i] += d.a * adjoint.v[i] + d.v[i] * adjoint.a;
        }
      }
    }
  }

 private:
  std::vector<Node> nodes_;
  std::vector<Value> adjoints_;
};

template <int N>
struct TapedDual {
  using Value = Dual<double, N>;
  Value value{};   // value and tangents along N directions
  int index = -1;  // node on `tape`, -1 for a constant
  HessianTape<N>* tape = nullptr;

  TapedDual() = default;
  TapedDual(double constant) : value(constant) {}  // NOLINT
  TapedDual(const Value& v, int node, HessianTape<N>* t)
      : value(v), index(node), tape(t) {}

  // An independent variable recorded on `t` with the given value/tangents.
  static TapedDual Leaf(const Value& v, HessianTape<N>* t) {
    return TapedDual(v, t->PushLeaf(), t);
  }

  // Result of a unary operation with partial d (d phi / d x).
  WORKBENCH_DUAL_INLINE static TapedDual Unary(const Value& result,
                                               const TapedDual& x,
                                               const Value& d) {
    if (x.tape == nullptr) return TapedDual(result, -1, nullptr);
    return TapedDual(result, x.tape->Push(x.index, d, -1, Value()), x.tape);
  }
  // Result of a binary operation with partials dx, dy.
  WORKBENCH_DUAL_INLINE static TapedDual Binary(const Value& result,
                                                const TapedDual& x,
                                                const Value& dx,
                                                const TapedDual& y,
                                                const Value& dy) {
    if (x.tape == nullptr) return Unary(result, y, dy);
    if (y.tape == nullptr) return Unary(result, x, dx);
    return TapedDual(result, x.tape->Push(x.index, dx, y.index, dy), x.tape);
  }

  WORKBENCH_DUAL_INLINE TapedDual& operator+=(const TapedDual& o) {
    return *this = *this + o;
  }
  WORKBENCH_DUAL_INLINE TapedDual& operator-=(const TapedDual& o) {
    return *this = *this - o;
  }
  WORKBENCH_DUAL_INLINE TapedDual& operator*=(const TapedDual& o) {
    return *this = *this * o;
  }
  WORKBENCH_DUAL_INLINE TapedDual& operator/=(const TapedDual& o) {
    return *this = *this / o;
  }

  WORKBENCH_DUAL_INLINE friend TapedDual operator+(const TapedDual& x) {
    return x;
  }
  WORKBENCH_DUAL_INLINE friend TapedDual operator-(const TapedDual& x) {
    return Unary(-x.value, x, Value(-1.0));
  }
  WORKBENCH_DUAL_INLINE friend TapedDual operator+(const TapedDual& x,
                                                   const TapedDual& y) {
    return Binary(x.value + y.value, x, Value(1.0), y, Value(1.0));
  }
  WORKBENCH_DUAL_INLINE friend TapedDual operator-(const TapedDual& x,
                                                   const TapedDual& y) {
    return Binary(x.value - y.value, x, Value(1.0), y, Value(-1.0));
  }
  WORKBENCH_DUAL_INLINE friend TapedDual operator*(const TapedDual& x,
                                                   const TapedDual& y) {
    return Binary(x.value * y.value, x, y.value, y, x.value);
  }
  WORKBENCH_DUAL_INLINE friend TapedDual operator/(const TapedDual& x,
                                                   const TapedDual& y) {
    const Value inverse = Value(1.0) / y.value;
    const Value r = x.value * inverse;
    return Binary(r, x, inverse, y, -r * inverse);
  }

  friend bool operator<(const TapedDual& x, const TapedDual& y) {
    return x.value.a < y.value.a;
  }
  friend bool operator>(const TapedDual& x, const TapedDual& y) {
    return x.value.a > y.value.a;
  }
  friend bool operator<=(const TapedDual& x, const TapedDual& y) {
    return x.value.a <= y.value.a;
  }
  friend bool operator>=(const TapedDual& x, const TapedDual& y) {
    return x.value.a >= y.value.a;
  }
  friend bool operator==(const TapedDual& x, const TapedDual& y) {
    return x.value.a == y.value.a;
  }
  friend bool operator!=(const TapedDual& x, const TapedDual& y) {
    return x.value.a != y.value.a;
  }
};

// Elementary functions: the value and partial in Dual<double, N> (whose own
// chain rule supplies the partial's tangent).
template <int N>
TapedDual<N> sin(const TapedDual<N>& x) {
  return TapedDual<N>::Unary(sin(x.value), x, cos(x.value));
}
template <int N>
TapedDual<N> cos(const TapedDual<N>& x) {
  return TapedDual<N>::Unary(cos(x.value), x, -sin(x.value));
}
template <int N>
TapedDual<N> tan(const TapedDual<N>& x) {
  const Dual<double, N> t = tan(x.value);
  return TapedDual<N>::Unary(t, x, Dual<double, N>(1.0) + t * t);
}
template <int N>
TapedDual<N> exp(const TapedDual<N>& x) {
  const Dual<double, N> e = exp(x.value);
  return TapedDual<N>::Unary(e, x, e);
}
template <int N>
TapedDual<N> log(const TapedDual<N>& x) {
  return TapedDual<N>::Unary(log(x.value), x, Dual<double, N>(1.0) / x.value);
}
template <int N>
TapedDual<N> sqrt(const TapedDual<N>& x) {
  const Dual<double, N> s = sqrt(x.value);
  return TapedDual<N>::Unary(s, x, Dual<double, N>(0.5) / s);
}
template <int N>
TapedDual<N> tanh(const TapedDual<N>& x) {
  const Dual<double, N> t = tanh(x.value);
  return TapedDual<N>::Unary(t, x, Dual<double, N>(1.0) - t * t);
}
template <int N>
TapedDual<N> abs(const TapedDual<N>& x) {
  return x.value.a < 0.0 ? -x : x;
}
template <int N>
TapedDual<N> atan2(const TapedDual<N>& y, const TapedDual<N>& x) {
  const Dual<double, N> inverse =
      Dual<double, N>(1.0) / (x.value * x.value + y.value * y.value);
  return TapedDual<N>::Binary(atan2(y.value, x.value), y, x.value * inverse, x,
                              -y.value * inverse);
}
template <int N>
TapedDual<N> pow(const TapedDual<N>& x, double p) {
  return TapedDual<N>::Unary(pow(x.value, p), x,
                             Dual<double, N>(p) * pow(x.value, p - 1.0));
}
template <int N>
bool isfinite(const TapedDual<N>& x) {
  return isfinite(x.value);
}
template <int N>
bool isnan(const TapedDual<N>& x) {
  return std::isnan(x.value.a);
}

template <int N>
double ToDouble(const TapedDual<N>& x) {
  return x.value.a;
}

}  // namespace workbench

namespace Eigen {
template <int N>
struct NumTraits<workbench::TapedDual<N>>
    : workbench::DerivativeScalarNumTraits<workbench::TapedDual<N>, 2 * (N + 1),
                                           4 * (N + 1), 8 * (N + 1)> {};
}  // namespace Eigen

#endif  // WORKBENCH_AUTODIFF_TAPED_DUAL_H_
