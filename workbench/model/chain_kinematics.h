#ifndef WORKBENCH_MODEL_CHAIN_KINEMATICS_H_
#define WORKBENCH_MODEL_CHAIN_KINEMATICS_H_

// Closed-form derivatives of every order of a point p fixed in a body of a
// planar chain of revolute and fixed joints below a floating or revolute
// root (no prismatic joint), in double, without allocation. With the chain
// coordinates q_1..q_m in root-to-body order, o_k the world position of the
// frame origin of the body that coordinate k rotates, and P(x, y) = (-y, x)
// the rotation by pi/2:
//
//   dp/dq_k = e_x, e_y               (k translates the root)      (K.1)
//   dp/dq_k = P (p - o_k)            (k rotates)                  (K.2)
//   d^n p / dq_k1..dq_kn = P^n (p - o_max(k1..kn))   (n >= 2, all rotate;
//                                   zero if any k_i translates)   (K.3)
//
// since rotating about joint k moves p and every o_j downstream of k
// rigidly about o_k (Featherstone, "Rigid Body Dynamics Algorithms", 2008,
// ch. 2, in the plane). P^2 = -I, P^3 = -P, P^4 = I.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <initializer_list>

#include "workbench/model/multibody_model.h"

namespace workbench {

inline constexpr int kMaxChainCoordinates = 16;

// True when ChainPoint covers the chain of `body`: no prismatic joint, a
// floating joint only at the root, at most kMaxChainCoordinates
// coordinates.
bool ChainKinematicsSupported(const MultibodyModel& model, int body);

// P^n v.
inline Eigen::Vector2d PerpPower(const Eigen::Vector2d& v, int n) {
  switch (n % 4) {
    case 0:
      return v;
    case 1:
      return Eigen::Vector2d(-v.y(), v.x());
    case 2:
      return -v;
    default:
      return Eigen::Vector2d(v.y(), -v.x());
  }
}

// A point of body `body` at one configuration, with eqs. K.1-K.3 indexed by
// position k in model.chain_coordinates(body).
class ChainPoint {
 public:
  // q(k) is the value of chain coordinate k (k < size()); the root's
  // translations may be anything when only derivatives are used.
  template <typename ChainValue>
  ChainPoint(const MultibodyModel& model, int body,
             const Eigen::Vector2d& local, const ChainValue& q);

  int size() const { return size_; }
  const Eigen::Vector2d& position() const { return p_; }
  bool rotates(int k) const { return kind_[k] == kRotates; }
  // p - o_k of a rotating coordinate k (m).
  const Eigen::Vector2d& arm(int k) const { return arm_[k]; }
  // dp/dq_k (eqs. K.1-K.2).
  Eigen::Vector2d First(int k) const {
    if (kind_[k] == kTranslatesX) return Eigen::Vector2d::UnitX();
    if (kind_[k] == kTranslatesY) return Eigen::Vector2d::UnitY();
    return PerpPower(arm_[k], 1);
  }
  // The derivative along the listed coordinates (eqs. K.1-K.3).
  Eigen::Vector2d Derivative(std::initializer_list<int> ks) const {
    if (ks.size() == 1) return First(*ks.begin());
    int last = -1;
    for (int k : ks) {
      if (kind_[k] != kRotates) return Eigen::Vector2d::Zero();
      if (k > last) last = k;
    }
    return PerpPower(arm_[last], static_cast<int>(ks.size()));
  }
  // Sums over rotating coordinates i, j (x by chain position; l = -1 for
  // none) from which eq. K.3 contracts with rates:
  //   sum_i x_i d^{n+1}p/dq_i dq_l.. = P^{n+1} MaxArmSum(x, max(l, ..)),
  //   MaxArmSum(x, l) = sum_i x_i (p - o_max(i, l)),
  //   MaxArmSum2(x, l) = sum_ij x_i x_j (p - o_max(i, j, l)).
  Eigen::Vector2d MaxArmSum(const double* x, int l) const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int i = 0; i < size_; ++i) {
      if (kind_[i] == kRotates) sum += x[i] * arm_[std::max(i, l)];
    }
    return sum;
  }
  Eigen::Vector2d MaxArmSum2(const double* x, int l) const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int i = 0; i < size_; ++i) {
      if (kind_[i] != kRotates) continue;
      for (int j = 0; j < size_; ++j) {
        if (kind_[j] == kRotates) {
          sum += x[i] * x[j] * arm_[std::max(std::max(i, j), l)];
        }
      }
    }
    return sum;
  }

 private:
  enum Kind : signed char { kTranslatesX, kTranslatesY, kRotates };
  int size_ = 0;
  Eigen::Vector2d p_;
  std::array<Kind, kMaxChainCoordinates> kind_;
  std::array<Eigen::Vector2d, kMaxChainCoordinates> arm_;
};

template <typename ChainValue>
ChainPoint::ChainPoint(const MultibodyModel& model, int body,
                       const Eigen::Vector2d& local, const ChainValue& q) {
  // Forward pass along the chain: frame origins o_k and world angles.
  std::array<Eigen::Vector2d, kMaxChainCoordinates> origin;
  Eigen::Vector2d o = Eigen::Vector2d::Zero();
  double angle = 0.0;
  for (int b : model.chain(body)) {
    const MultibodyModel::Body& link = model.bodies()[b];
    o += Eigen::Rotation2Dd(angle) * link.joint_offset;
    angle += link.angle_offset;
    if (link.joint_type == JointType::kFloating) {
      o += Eigen::Vector2d(q(size_), q(size_ + 1));
      angle += q(size_ + 2);
      kind_[size_] = kTranslatesX;
      kind_[size_ + 1] = kTranslatesY;
      kind_[size_ + 2] = kRotates;
      origin[size_ + 2] = o;
      size_ += 3;
    } else if (link.joint_type == JointType::kRevolute) {
      angle += q(size_);
      kind_[size_] = kRotates;
      origin[size_] = o;
      size_ += 1;
    }
  }
  p_ = o + Eigen::Rotation2Dd(angle) * local;
  for (int k = 0; k < size_; ++k) {
    if (kind_[k] == kRotates) arm_[k] = p_ - origin[k];
  }
}

}  // namespace workbench

#endif  // WORKBENCH_MODEL_CHAIN_KINEMATICS_H_
