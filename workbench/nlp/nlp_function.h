#ifndef WORKBENCH_NLP_NLP_FUNCTION_H_
#define WORKBENCH_NLP_NLP_FUNCTION_H_

#include <concepts>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "workbench/autodiff/scalar_types.h"

namespace workbench {

// A small vector function c(z) of a few NLP variables, the unit from which
// SparseNlp assembles objective and constraints (the "components fill local
// blocks, the framework assembles" pattern). Its first and second
// derivatives come from forward-mode AD with the scalar types of
// WORKBENCH_FOR_EACH_SCALAR, or from its own closed form; its structure is
// declared, never read off numeric values.
class NlpFunction {
 public:
  virtual ~NlpFunction() = default;

  virtual int input_size() const = 0;
  virtual int output_size() const = 0;
  // A name for messages and profiles, e.g. "trapezoidal_defect".
  virtual const std::string& name() const = 0;

  // Inputs the function may depend on nonlinearly: d2c/dz_i dz_j = 0
  // whenever neither i nor j is listed. Empty means "all inputs" (the safe
  // default). Declaring the linear inputs (controls, contact forces,
  // accelerations in most blocks) makes the exact Hessian much cheaper.
  virtual std::vector<int> NonlinearInputs() const { return {}; }
  // True when c is affine in z: no second derivatives at all.
  virtual bool IsLinear() const { return false; }
  // True when c(z) = sum_i c_i(z_i): the Hessian is diagonal.
  virtual bool IsSeparable() const { return false; }
  // True when every output is at most quadratic in z (a weighted sum of
  // squares, a bilinear product): its Hessian is the same at every z, so
  // SparseNlp computes it once and only scales it by the multipliers.
  virtual bool IsQuadratic() const { return false; }

  // Structural dependence of output r on input i; the default is dense.
  // Entries declared false must have a zero derivative everywhere.
  virtual bool DependsOn(int /*output*/, int /*input*/) const { return true; }

  // Closed-form derivatives, which SparseNlp uses instead of AD when
  // HasAnalyticDerivatives() (AD stays the reference they are tested
  // against). AnalyticJacobian writes c(z) (m) and adds dc/dz (m x n,
  // column major) into `jacobian`; AnalyticHessian adds the Hessian (n x n,
  // column major) of sum_r w_r c_r at z into `hessian`, exact on every pair
  // with a nonlinear input. The caller zeroes both matrices.
  virtual bool HasAnalyticDerivatives() const { return false; }
  virtual void AnalyticJacobian(const double* /*z*/, double* /*c*/,
                                double* /*jacobian*/) const {}
  virtual void AnalyticHessian(const double* /*z*/, const double* /*w*/,
                               double* /*hessian*/) const {}

#define WORKBENCH_DECLARE_NLP_EVALUATE(T) \
  virtual void Evaluate(const T* z, T* c) const = 0;
  WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_DECLARE_NLP_EVALUATE)
#undef WORKBENCH_DECLARE_NLP_EVALUATE
};

// A functor that supplies its own derivatives (see
// NlpFunction::HasAnalyticDerivatives).
template <typename Functor>
concept AnalyticFunctor = requires(const Functor& f, const double* z,
                                   double* out) {
  { f.HasAnalyticDerivatives() } -> std::convertible_to<bool>;
  f.AnalyticJacobian(z, out, out);
  f.AnalyticHessian(z, z, out);
};

// Wraps a functor written once for every scalar type:
//
//   struct Defect {
//     template <typename T> void operator()(const T* z, T* c) const;
//   };
//
// and forwards its closed-form derivatives when it is an AnalyticFunctor.
template <typename Functor>
class FunctorNlpFunction final : public NlpFunction {
 public:
  FunctorNlpFunction(std::string name, int input_size, int output_size,
                     Functor functor, std::vector<int> nonlinear_inputs = {},
                     bool linear = false, bool separable = false,
                     bool quadratic = false)
      : name_(std::move(name)),
        input_size_(input_size),
        output_size_(output_size),
        functor_(std::move(functor)),
        nonlinear_inputs_(std::move(nonlinear_inputs)),
        linear_(linear),
        separable_(separable),
        quadratic_(quadratic) {}

  int input_size() const override { return input_size_; }
  int output_size() const override { return output_size_; }
  const std::string& name() const override { return name_; }
  std::vector<int> NonlinearInputs() const override {
    return nonlinear_inputs_;
  }
  bool IsLinear() const override { return linear_; }
  bool IsSeparable() const override { return separable_; }
  bool IsQuadratic() const override { return quadratic_; }
  bool HasAnalyticDerivatives() const override {
    if constexpr (AnalyticFunctor<Functor>) {
      return functor_.HasAnalyticDerivatives();
    }
    return false;
  }
  void AnalyticJacobian(const double* z, double* c,
                        double* jacobian) const override {
    if constexpr (AnalyticFunctor<Functor>) {
      functor_.AnalyticJacobian(z, c, jacobian);
    }
  }
  void AnalyticHessian(const double* z, const double* w,
                       double* hessian) const override {
    if constexpr (AnalyticFunctor<Functor>) {
      functor_.AnalyticHessian(z, w, hessian);
    }
  }

#define WORKBENCH_DEFINE_NLP_EVALUATE(T) \
  void Evaluate(const T* z, T* c) const override { functor_(z, c); }
  WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_DEFINE_NLP_EVALUATE)
#undef WORKBENCH_DEFINE_NLP_EVALUATE

 private:
  std::string name_;
  int input_size_;
  int output_size_;
  Functor functor_;
  std::vector<int> nonlinear_inputs_;
  bool linear_;
  bool separable_;
  bool quadratic_;
};

template <typename Functor>
std::shared_ptr<const NlpFunction> MakeNlpFunction(
    std::string name, int input_size, int output_size, Functor functor,
    std::vector<int> nonlinear_inputs = {}, bool linear = false,
    bool separable = false, bool quadratic = false) {
  return std::make_shared<const FunctorNlpFunction<Functor>>(
      std::move(name), input_size, output_size, std::move(functor),
      std::move(nonlinear_inputs), linear, separable, quadratic);
}

}  // namespace workbench

#endif  // WORKBENCH_NLP_NLP_FUNCTION_H_
