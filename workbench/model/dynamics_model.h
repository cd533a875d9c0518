#ifndef WORKBENCH_MODEL_DYNAMICS_MODEL_H_
#define WORKBENCH_MODEL_DYNAMICS_MODEL_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/multibody_model.h"

namespace workbench {

// What the rest of the workbench (transcription, integrators, analysis)
// needs of a model: the state equation xdot = f(x, u, lambda) (thesis eq.
// 3.3.5) evaluated with every scalar type of WORKBENCH_FOR_EACH_SCALAR, the
// sizes, names, units and bounds. Multibody trees and user functors (below)
// both implement it.
class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  virtual const std::string& name() const = 0;
  virtual int state_size() const = 0;
  virtual int control_size() const = 0;
  // n when x = (q, v) with qdot = v, q and v of size n (a mechanical second-
  // order system, required by 2nd-order collocation); 0 for a first-order
  // system without that structure.
  virtual int position_size() const = 0;
  // Contact points; lambda has 2 * contact_count() entries
  // [lambda_perp; lambda_par] (eq. 3.3.7). Zero for models without contact.
  virtual int contact_count() const = 0;

  // Names and units of each state and control entry, e.g. "q.x" [m].
  virtual std::vector<std::string> StateNames() const = 0;
  virtual std::vector<std::string> StateUnits() const = 0;
  virtual std::vector<std::string> ControlNames() const = 0;
  virtual std::vector<std::string> ControlUnits() const = 0;
  // Box bounds on x and u (inf where unbounded).
  virtual Eigen::VectorXd StateLower() const = 0;
  virtual Eigen::VectorXd StateUpper() const = 0;
  virtual Eigen::VectorXd ControlLower() const = 0;
  virtual Eigen::VectorXd ControlUpper() const = 0;

  // The multibody model behind this one, or nullptr.
  virtual const MultibodyModel* multibody() const { return nullptr; }

#define WORKBENCH_DECLARE_STATE_DERIVATIVE(T)                              \
  virtual void StateDerivative(const Eigen::Ref<const VectorX<T>>& x,      \
                               const Eigen::Ref<const VectorX<T>>& u,      \
                               const Eigen::Ref<const VectorX<T>>& lambda, \
                               VectorX<T>* xdot) const = 0;
  WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_DECLARE_STATE_DERIVATIVE)
#undef WORKBENCH_DECLARE_STATE_DERIVATIVE
};

// The units of `model`'s state rows, each once, in row order ("m", "rad",
// "m/s", "rad/s" for a walker).
std::vector<std::string> DistinctStateUnits(const DynamicsModel& model);

// The multibody tree as a DynamicsModel: x = (q, qd), u the actuated
// torques/forces, f = (qd, M^-1 (B u + J^T lambda - C qd - g)) (eq. 3.3.2).
class MultibodyDynamics final : public DynamicsModel {
 public:
  explicit MultibodyDynamics(std::shared_ptr<const MultibodyModel> model);

  const std::string& name() const override { return model_->name(); }
  int state_size() const override { return model_->state_size(); }
  int control_size() const override { return model_->actuated_count(); }
  int position_size() const override { return model_->dof(); }
  int contact_count() const override { return model_->contact_count(); }
  std::vector<std::string> StateNames() const override;
  std::vector<std::string> StateUnits() const override;
  std::vector<std::string> ControlNames() const override;
  std::vector<std::string> ControlUnits() const override;
  Eigen::VectorXd StateLower() const override;
  Eigen::VectorXd StateUpper() const override;
  Eigen::VectorXd ControlLower() const override;
  Eigen::VectorXd ControlUpper() const override;
  const MultibodyModel* multibody() const override { return model_.get(); }

#define WORKBENCH_DECLARE_STATE_DERIVATIVE(T)                      \
  void StateDerivative(const Eigen::Ref<const VectorX<T>>& x,      \
                       const Eigen::Ref<const VectorX<T>>& u,      \
                       const Eigen::Ref<const VectorX<T>>& lambda, \
                       VectorX<T>* xdot) const override;
  WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_DECLARE_STATE_DERIVATIVE)
#undef WORKBENCH_DECLARE_STATE_DERIVATIVE

 private:
  std::shared_ptr<const MultibodyModel> model_;
};

// Sizes, names, units and bounds of a functor model.
struct FunctorModelInfo {
  std::string name;
  std::vector<std::string> state_names;
  std::vector<std::string> state_units;
  std::vector<std::string> control_names;
  std::vector<std::string> control_units;
  Eigen::VectorXd state_lower, state_upper;      // empty = unbounded
  Eigen::VectorXd control_lower, control_upper;  // empty = unbounded
  int position_size = 0;  // see DynamicsModel::position_size()
};

// A model that is not a multibody tree, written once as a Ceres-style
// functor templated on the scalar:
//
//   struct MyDynamics {
//     template <typename T>
//     void operator()(const T* x, const T* u, T* xdot) const;
//   };
//
// FunctorModel evaluates it with every scalar type the workbench uses.
// Such models have no contact points.
template <typename Functor>
class FunctorModel final : public DynamicsModel {
 public:
  FunctorModel(Functor functor, FunctorModelInfo info)
      : functor_(std::move(functor)), info_(std::move(info)) {
    const Eigen::Index nx = info_.state_names.size();
    const Eigen::Index nu = info_.control_names.size();
    auto fill = [](Eigen::VectorXd* v, Eigen::Index n, double value) {
      if (v->size() == 0) *v = Eigen::VectorXd::Constant(n, value);
    };
    fill(&info_.state_lower, nx, -kInfinity);
    fill(&info_.state_upper, nx, kInfinity);
    fill(&info_.control_lower, nu, -kInfinity);
    fill(&info_.control_upper, nu, kInfinity);
  }

  const std::string& name() const override { return info_.name; }
  int state_size() const override {
    return static_cast<int>(info_.state_names.size());
  }
  int control_size() const override {
    return static_cast<int>(info_.control_names.size());
  }
  int position_size() const override { return info_.position_size; }
  int contact_count() const override { return 0; }
  std::vector<std::string> StateNames() const override {
    return info_.state_names;
  }
  std::vector<std::string> StateUnits() const override {
    return info_.state_units;
  }
  std::vector<std::string> ControlNames() const override {
    return info_.control_names;
  }
  std::vector<std::string> ControlUnits() const override {
    return info_.control_units;
  }
  Eigen::VectorXd StateLower() const override { return info_.state_lower; }
  Eigen::VectorXd StateUpper() const override { return info_.state_upper; }
  Eigen::VectorXd ControlLower() const override { return info_.control_lower; }
  Eigen::VectorXd ControlUpper() const override { return info_.control_upper; }

#define WORKBENCH_DEFINE_STATE_DERIVATIVE(T)                           \
  void StateDerivative(const Eigen::Ref<const VectorX<T>>& x,          \
                       const Eigen::Ref<const VectorX<T>>& u,          \
                       const Eigen::Ref<const VectorX<T>>& /*lambda*/, \
                       VectorX<T>* xdot) const override {              \
    Evaluate<T>(x, u, xdot);                                           \
  }
  WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_DEFINE_STATE_DERIVATIVE)
#undef WORKBENCH_DEFINE_STATE_DERIVATIVE

  const Functor& functor() const { return functor_; }

 private:
  template <typename T>
  void Evaluate(const Eigen::Ref<const VectorX<T>>& x,
                const Eigen::Ref<const VectorX<T>>& u, VectorX<T>* xdot) const {
    // Contiguous copies so the functor sees plain arrays.
    const VectorX<T> x_copy = x;
    const VectorX<T> u_copy = u;
    xdot->resize(state_size());
    functor_(x_copy.data(), u_copy.data(), xdot->data());
  }

  Functor functor_;
  FunctorModelInfo info_;
};

template <typename Functor>
std::shared_ptr<const DynamicsModel> MakeFunctorModel(Functor functor,
                                                      FunctorModelInfo info) {
  return std::make_shared<const FunctorModel<Functor>>(std::move(functor),
                                                       std::move(info));
}

}  // namespace workbench

#endif  // WORKBENCH_MODEL_DYNAMICS_MODEL_H_
