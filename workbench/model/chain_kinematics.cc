#include "workbench/model/chain_kinematics.h"

namespace workbench {

bool ChainKinematicsSupported(const MultibodyModel& model, int body) {
  if (model.chain_coordinates(body).size() >
      static_cast<size_t>(kMaxChainCoordinates)) {
    return false;
  }
  for (int b : model.chain(body)) {
    const MultibodyModel::Body& link = model.bodies()[b];
    if (link.joint_type == JointType::kPrismatic) return false;
    // A floating joint below the root translates in the world frame, not
    // rigidly with its parent: eqs. K.2-K.3 assume rigid rotation.
    if (link.joint_type == JointType::kFloating && link.parent >= 0) {
      return false;
    }
  }
  return true;
}

}  // namespace workbench
