#include "workbench/model/dynamics_model.h"

#include <algorithm>

#include "workbench/model/multibody_algorithms.h"

namespace workbench {

std::vector<std::string> DistinctStateUnits(const DynamicsModel& model) {
  std::vector<std::string> units;
  for (const std::string& unit : model.StateUnits()) {
    if (std::find(units.begin(), units.end(), unit) == units.end()) {
      units.push_back(unit);
    }
  }
  return units;
}

MultibodyDynamics::MultibodyDynamics(
    std::shared_ptr<const MultibodyModel> model)
    : model_(std::move(model)) {}

std::vector<std::string> MultibodyDynamics::StateNames() const {
  std::vector<std::string> names;
  for (const CoordinateSpec& c : model_->coordinates()) {
    names.push_back("q." + c.name);
  }
  for (const CoordinateSpec& c : model_->coordinates()) {
    names.push_back("v." + c.name);
  }
  return names;
}

std::vector<std::string> MultibodyDynamics::StateUnits() const {
  std::vector<std::string> units;
  for (int i = 0; i < model_->dof(); ++i)
    units.push_back(model_->PositionUnit(i));
  for (int i = 0; i < model_->dof(); ++i)
    units.push_back(model_->VelocityUnit(i));
  return units;
}

std::vector<std::string> MultibodyDynamics::ControlNames() const {
  std::vector<std::string> names;
  for (int i : model_->actuated_coordinates()) {
    names.push_back("u." + model_->coordinates()[i].name);
  }
  return names;
}

std::vector<std::string> MultibodyDynamics::ControlUnits() const {
  std::vector<std::string> units;
  for (int j = 0; j < model_->actuated_count(); ++j) {
    units.push_back(model_->EffortUnit(j));
  }
  return units;
}

Eigen::VectorXd MultibodyDynamics::StateLower() const {
  Eigen::VectorXd lower(state_size());
  lower << model_->PositionLower(), -model_->VelocityLimit();
  return lower;
}

Eigen::VectorXd MultibodyDynamics::StateUpper() const {
  Eigen::VectorXd upper(state_size());
  upper << model_->PositionUpper(), model_->VelocityLimit();
  return upper;
}

Eigen::VectorXd MultibodyDynamics::ControlLower() const {
  return -model_->EffortLimit();
}

Eigen::VectorXd MultibodyDynamics::ControlUpper() const {
  return model_->EffortLimit();
}

#define WORKBENCH_DEFINE_STATE_DERIVATIVE(T)                                \
  void MultibodyDynamics::StateDerivative(                                  \
      const Eigen::Ref<const VectorX<T>>& x,                                \
      const Eigen::Ref<const VectorX<T>>& u,                                \
      const Eigen::Ref<const VectorX<T>>& lambda, VectorX<T>* xdot) const { \
    const int n = model_->dof();                                            \
    xdot->resize(2 * n);                                                    \
    xdot->head(n) = x.tail(n);                                              \
    xdot->tail(n) =                                                         \
        ForwardDynamics<T>(*model_, x.head(n), x.tail(n), u, lambda);       \
  }
WORKBENCH_FOR_EACH_SCALAR(WORKBENCH_DEFINE_STATE_DERIVATIVE)
#undef WORKBENCH_DEFINE_STATE_DERIVATIVE

}  // namespace workbench
