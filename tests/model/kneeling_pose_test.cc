// Geometry of the walker's shipped poses: "kneeling", the start of the
// getting-up task (thesis §4.6.4), and "standing", its end.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

constexpr double kContactTolerance = 1e-9;  // m, |gap| of a touching point
constexpr double kClearance = 0.01;         // m, gap of every other point
constexpr double kLimitMargin = 0.02;       // rad, distance to joint limits

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  for (const std::string& n : names) {
    if (n == name) return true;
  }
  return false;
}

class WalkerPoseTest : public ::testing::Test {
 protected:
  void SetUp() override { model_ = LoadModel("walker"); }

  const MultibodyModel::Pose& GetPose(const std::string& name) const {
    const MultibodyModel::Pose* pose = model_->FindPose(name);
    if (pose == nullptr) {
      ADD_FAILURE() << "no pose " << name;
      return model_->poses().front();
    }
    return *pose;
  }

  // Points in `touching` have |gap| <= kContactTolerance, every other point
  // has gap >= `clearance` (m).
  void ExpectGaps(const Eigen::VectorXd& q,
                  const std::vector<std::string>& touching,
                  double clearance) const {
    for (const std::string& name : touching) {
      ASSERT_GE(model_->FindContact(name), 0) << name;
    }
    const Eigen::VectorXd gap = Gap<double>(*model_, q);
    for (int i = 0; i < model_->contact_count(); ++i) {
      const std::string& name = model_->contacts()[i].name;
      if (Contains(touching, name)) {
        EXPECT_LE(std::abs(gap[i]), kContactTolerance) << name;
      } else {
        EXPECT_GE(gap[i], clearance) << name;
      }
    }
  }

  // Every revolute joint at least `margin` (rad) inside its limits.
  void ExpectJointsInside(const Eigen::VectorXd& q, double margin) const {
    const Eigen::VectorXd lower = model_->PositionLower();
    const Eigen::VectorXd upper = model_->PositionUpper();
    int joints = 0;
    for (int i = 0; i < model_->dof(); ++i) {
      const int body = model_->coordinate_body(i);
      if (model_->bodies()[body].joint_type != JointType::kRevolute) continue;
      ++joints;
      const std::string& name = model_->coordinates()[i].name;
      EXPECT_GE(q[i] - lower[i], margin) << name;
      EXPECT_GE(upper[i] - q[i], margin) << name;
    }
    EXPECT_EQ(joints, 6);
  }

  double ContactX(const Eigen::VectorXd& q, const std::string& name) const {
    const int index = model_->FindContact(name);
    EXPECT_GE(index, 0) << name;
    return ContactPositions<double>(*model_, q)(0, index);
  }

  std::shared_ptr<const MultibodyModel> model_;
};

TEST_F(WalkerPoseTest, KneelingTouchesWithRightKneeAndToeAndFlatLeftFoot) {
  const MultibodyModel::Pose& pose = GetPose("kneeling");
  ASSERT_EQ(pose.q.size(), model_->dof());
  EXPECT_TRUE(pose.qd.isZero());
  ExpectGaps(pose.q, {"knee_r", "toe_r", "heel_l", "toe_l"}, kClearance);
  ExpectJointsInside(pose.q, kLimitMargin);
  // Upper body upright to within 0.001 rad.
  EXPECT_LE(std::abs(pose.q[model_->FindCoordinate("theta")]), 1e-3);
}

TEST_F(WalkerPoseTest, KneelingCenterOfMassIsSupported) {
  const Eigen::VectorXd q = GetPose("kneeling").q;
  const double com_x = CenterOfMass<double>(*model_, q).x();  // m
  const double knee_r = ContactX(q, "knee_r");                // m
  const double toe_r = ContactX(q, "toe_r");
  const double heel_l = ContactX(q, "heel_l");
  const double toe_l = ContactX(q, "toe_l");
  // The right shin points backwards, the left foot forwards.
  EXPECT_LT(toe_r, knee_r);
  EXPECT_LT(knee_r, heel_l);
  EXPECT_LT(heel_l, toe_l);
  // Between the right knee and the left foot, hence inside the support
  // polygon [toe_r, toe_l] along x.
  EXPECT_GT(com_x, knee_r);
  EXPECT_LT(com_x, heel_l);
  EXPECT_GT(com_x, std::min({knee_r, toe_r, heel_l, toe_l}));
  EXPECT_LT(com_x, std::max({knee_r, toe_r, heel_l, toe_l}));
}

TEST_F(WalkerPoseTest, StandingHasHeelsAndToesOnTheFloor) {
  const MultibodyModel::Pose& pose = GetPose("standing");
  ASSERT_EQ(pose.q.size(), model_->dof());
  EXPECT_TRUE(pose.qd.isZero());
  ExpectGaps(pose.q, {"heel_r", "toe_r", "heel_l", "toe_l"}, 0.0);
  // Limits respected; the knees sit on their upper limit (0 rad).
  ExpectJointsInside(pose.q, 0.0);
  const double com_x = CenterOfMass<double>(*model_, pose.q).x();  // m
  EXPECT_GT(com_x, ContactX(pose.q, "heel_r"));
  EXPECT_LT(com_x, ContactX(pose.q, "toe_r"));
}

}  // namespace
}  // namespace workbench
