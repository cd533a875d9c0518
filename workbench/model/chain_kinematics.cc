#include "workbench/model/chain_kinematics.h"

namespace workbench {

bool ChainKinematicsSupported(const MultibodyModel& model, int body) {
  if (model.chain_coordinates(body).size() >
      static_cast<size_t>(kMaxChainCoordinates)) {
    return false;
  }
  for (int b : model.chain(body)) {
    if (model.bodies()[b].joint_type == JointType::kPrismatic) return false;
  }
  return true;
}

}  // namespace workbench
