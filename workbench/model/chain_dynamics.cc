#include "workbench/model/chain_dynamics.h"

#include <array>

#include "workbench/model/chain_kinematics.h"

namespace workbench {
namespace {

using Chain = std::array<double, kMaxChainCoordinates>;

// x on the chain of a body: x[chain[k]].
Chain Gather(const Eigen::VectorXd& x, const std::vector<int>& chain) {
  Chain local{};
  for (size_t k = 0; k < chain.size(); ++k) local[k] = x[chain[k]];
  return local;
}

Eigen::Vector2d P3(const Eigen::Vector2d& v) { return PerpPower(v, 3); }

}  // namespace

bool ChainDynamicsSupported(const MultibodyModel& model) {
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    if (!ChainKinematicsSupported(model, static_cast<int>(b))) return false;
  }
  return true;
}

void ComputeInverseDynamicsJacobian(const MultibodyModel& model,
                                    const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd,
                                    const Eigen::VectorXd& qdd,
                                    InverseDynamicsJacobian* out) {
  const int n = model.dof();
  out->tau.setZero(n);
  out->d_q.setZero(n, n);
  out->d_qd.setZero(n, n);
  out->d_qdd.setZero(n, n);
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    const MultibodyModel::Body& body = model.bodies()[b];
    const std::vector<int>& chain = model.chain_coordinates(b);
    const ChainPoint c(model, static_cast<int>(b), body.com,
                       [&](int k) { return q[chain[k]]; });
    const int m = c.size();
    const Chain v = Gather(qd, chain), a = Gather(qdd, chain);
    // A_b + g e_y (D.2) and the angular acceleration rho_b qdd.
    Eigen::Vector2d acc(0.0, model.gravity());
    double alpha = 0.0;
    for (int k = 0; k < m; ++k) {
      acc += c.First(k) * a[k];
      if (c.rotates(k)) alpha += a[k];
    }
    acc -= c.MaxArmSum2(v.data(), -1);
    for (int k = 0; k < m; ++k) {
      const double rho_k = c.rotates(k) ? 1.0 : 0.0;
      out->tau[chain[k]] +=
          body.mass * c.First(k).dot(acc) + body.inertia * rho_k * alpha;
      for (int l = 0; l < m; ++l) {
        const double rho_l = c.rotates(l) ? 1.0 : 0.0;
        out->d_qdd(chain[k], chain[l]) +=
            body.mass * c.First(k).dot(c.First(l)) +
            body.inertia * rho_k * rho_l;
      }
    }
    for (int l = 0; l < m; ++l) {
      if (!c.rotates(l)) continue;
      // D.3.
      const Eigen::Vector2d acc_v = -2.0 * c.MaxArmSum(v.data(), l);
      const Eigen::Vector2d acc_q =
          -c.MaxArmSum(a.data(), l) + P3(c.MaxArmSum2(v.data(), l));
      for (int k = 0; k < m; ++k) {
        out->d_qd(chain[k], chain[l]) += body.mass * c.First(k).dot(acc_v);
        out->d_q(chain[k], chain[l]) +=
            body.mass * (c.Derivative({k, l}).dot(acc) + c.First(k).dot(acc_q));
      }
    }
  }
}

void ComputeInverseDynamicsHessian(const MultibodyModel& model,
                                   const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd,
                                   const Eigen::VectorXd& qdd,
                                   const Eigen::VectorXd& w,
                                   InverseDynamicsHessian* out) {
  const int n = model.dof();
  out->qq.setZero(n, n);
  out->q_qd.setZero(n, n);
  out->qd_qd.setZero(n, n);
  out->q_qdd.setZero(n, n);
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    const MultibodyModel::Body& body = model.bodies()[b];
    if (body.mass == 0.0) continue;
    const std::vector<int>& chain = model.chain_coordinates(b);
    const ChainPoint c(model, static_cast<int>(b), body.com,
                       [&](int k) { return q[chain[k]]; });
    const int m = c.size();
    const Chain v = Gather(qd, chain), a = Gather(qdd, chain),
                wc = Gather(w, chain);
    Eigen::Vector2d acc(0.0, model.gravity()), u = Eigen::Vector2d::Zero();
    for (int k = 0; k < m; ++k) {
      acc += c.First(k) * a[k];
      u += c.First(k) * wc[k];
    }
    acc -= c.MaxArmSum2(v.data(), -1);
    // Per rotating l: the sums S1(w, l), S1(qdd, l), S1(qd, l), S2(qd, l),
    // and u_l, A_l, V_l of D.4 from them.
    std::array<Eigen::Vector2d, kMaxChainCoordinates> s1_w, s1_a, s1_v, s2_v;
    std::array<Eigen::Vector2d, kMaxChainCoordinates> u_l, acc_l, vel_l;
    for (int l = 0; l < m; ++l) {
      if (!c.rotates(l)) continue;
      s1_w[l] = c.MaxArmSum(wc.data(), l);
      s1_a[l] = c.MaxArmSum(a.data(), l);
      s1_v[l] = c.MaxArmSum(v.data(), l);
      s2_v[l] = c.MaxArmSum2(v.data(), l);
      u_l[l] = -s1_w[l];
      acc_l[l] = -s1_a[l] + P3(s2_v[l]);
      vel_l[l] = -s1_v[l];
    }
    const double mass = body.mass;
    for (int l = 0; l < m; ++l) {
      if (!c.rotates(l)) continue;
      for (int j = 0; j < m; ++j) {
        if (!c.rotates(j)) {
          // Only the qdd column of a translation: u_l . J_b,j.
          out->q_qdd(chain[l], chain[j]) += mass * u_l[l].dot(c.First(j));
          continue;
        }
        const int last = std::max(l, j);
        const Eigen::Vector2d u_lj = P3(s1_w[last]);
        const Eigen::Vector2d acc_lj = P3(s1_a[last]) + s2_v[last];
        const Eigen::Vector2d vel_lj = P3(s1_v[last]);
        const Eigen::Vector2d d_lj = -c.arm(last);
        out->qq(chain[l], chain[j]) +=
            mass * (u_lj.dot(acc) + u_l[l].dot(acc_l[j]) +
                    u_l[j].dot(acc_l[l]) + u.dot(acc_lj));
        out->q_qd(chain[l], chain[j]) +=
            2.0 * mass * (u_l[l].dot(vel_l[j]) + u.dot(vel_lj));
        out->qd_qd(chain[l], chain[j]) += 2.0 * mass * u.dot(d_lj);
        out->q_qdd(chain[l], chain[j]) +=
            mass * (u_l[l].dot(c.First(j)) + u.dot(d_lj));
      }
    }
  }
}

}  // namespace workbench
