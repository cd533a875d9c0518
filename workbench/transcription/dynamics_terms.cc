#include "workbench/transcription/dynamics_terms.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "workbench/model/chain_dynamics.h"
#include "workbench/model/chain_kinematics.h"

namespace workbench {
namespace transcription_internal {
namespace {

// w^T (J_p^T F) of a point force F at a chain point: its Hessian in q on
// rotating (l, j) by eq. K.3 (w by chain position).
double PointForceHessian(const ChainPoint& p, const double* w, int l, int j,
                         const Eigen::Vector2d& force) {
  return PerpPower(p.MaxArmSum(w, std::max(l, j)), 3).dot(force);
}

// Per-thread work space of the inverse dynamics term.
struct InverseDynamicsScratch {
  Eigen::VectorXd q, v, a, w;
  InverseDynamicsJacobian jacobian;
  InverseDynamicsHessian hessian;
};
// The scratch with q, v (zeros on the root translations) and a from the
// term's inputs z.
InverseDynamicsScratch& LocalState(const InverseDynamicsTerm& term,
                                   const double* z) {
  thread_local InverseDynamicsScratch s;
  const int n = term.model->dof();
  const int r = static_cast<int>(term.coordinates.size());
  s.q.setZero(n);
  s.v.setZero(n);
  for (int k = 0; k < r; ++k) {
    s.q[term.coordinates[k]] = z[k];
    s.v[term.coordinates[k]] = z[r + k];
  }
  s.a = Eigen::Map<const Eigen::VectorXd>(z + 2 * r, n);
  return s;
}

}  // namespace

void InverseDynamicsTerm::AnalyticJacobian(const double* z, double* c,
                                           double* jacobian) const {
  const int n = model->dof();
  const int r = static_cast<int>(coordinates.size());
  InverseDynamicsScratch& s = LocalState(*this, z);
  InverseDynamicsJacobian& d = s.jacobian;
  ComputeInverseDynamicsJacobian(*model, s.q, s.v, s.a, &d);
  for (const auto& [body, point, force] : pushes) {
    const std::vector<int>& chain = model->chain_coordinates(body);
    const ChainPoint p(*model, body, point,
                       [&](int k) { return s.q[chain[k]]; });
    for (int k = 0; k < p.size(); ++k) {
      d.tau[chain[k]] -= p.First(k).dot(force);
      for (int l = 0; l < p.size(); ++l) {
        d.d_q(chain[k], chain[l]) -= p.Derivative({k, l}).dot(force);
      }
    }
  }
  for (int i = 0; i < n; ++i) c[i] = d.tau[i];
  for (int k = 0; k < r; ++k) {
    for (int i = 0; i < n; ++i) {
      jacobian[k * n + i] = d.d_q(i, coordinates[k]);
      jacobian[(r + k) * n + i] = d.d_qd(i, coordinates[k]);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) jacobian[(2 * r + j) * n + i] = d.d_qdd(i, j);
  }
}

void InverseDynamicsTerm::AnalyticHessian(const double* z, const double* w,
                                          double* hessian) const {
  const int n = model->dof();
  const int r = static_cast<int>(coordinates.size());
  const int inputs = 2 * r + n;
  InverseDynamicsScratch& s = LocalState(*this, z);
  s.w = Eigen::Map<const Eigen::VectorXd>(w, n);
  InverseDynamicsHessian& h = s.hessian;
  ComputeInverseDynamicsHessian(*model, s.q, s.v, s.a, s.w, &h);
  for (const auto& [body, point, force] : pushes) {
    const std::vector<int>& chain = model->chain_coordinates(body);
    const ChainPoint p(*model, body, point,
                       [&](int k) { return s.q[chain[k]]; });
    std::array<double, kMaxChainCoordinates> wc{};
    for (int k = 0; k < p.size(); ++k) wc[k] = w[chain[k]];
    for (int l = 0; l < p.size(); ++l) {
      for (int j = 0; j < p.size(); ++j) {
        if (!p.rotates(l) || !p.rotates(j)) continue;
        h.qq(chain[l], chain[j]) -=
            PointForceHessian(p, wc.data(), l, j, force);
      }
    }
  }
  auto set = [&](int i, int j, double value) {
    hessian[j * inputs + i] = value;
    hessian[i * inputs + j] = value;
  };
  for (int k = 0; k < r; ++k) {
    const int ck = coordinates[k];
    for (int l = 0; l < r; ++l) {
      const int cl = coordinates[l];
      set(k, l, h.qq(ck, cl));
      set(k, r + l, h.q_qd(ck, cl));
      set(r + k, r + l, h.qd_qd(ck, cl));
    }
    for (int j = 0; j < n; ++j) set(k, 2 * r + j, h.q_qdd(ck, j));
  }
}

namespace {

// The contact force f (N, world) of a ContactForceTerm and its derivative
// along each force variable (after the configuration inputs).
struct TermForce {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 6> d_var;
  int variables = 0;
};

TermForce ForceOf(const ContactForceTerm& term, const double* vars) {
  const Eigen::Vector2d nd = FloorNormal(term.model->floor());
  const Eigen::Vector2d td = FloorTangent(term.model->floor());
  const int width = term.slip ? 3 : 2;
  TermForce f;
  f.variables = width * static_cast<int>(term.weights.size());
  if (f.variables > static_cast<int>(f.d_var.size())) {
    throw std::logic_error("ContactForceTerm: more than two force sources");
  }
  for (size_t k = 0; k < term.weights.size(); ++k) {
    const double w = term.weights[k] * term.force_scale;
    const double* v = vars + width * k;
    const double tangential = term.slip ? v[1] - v[2] : v[1];
    f.force += w * (nd * v[0] + td * tangential);
    f.d_var[width * k] = w * nd;
    f.d_var[width * k + 1] = w * td;
    if (term.slip) f.d_var[width * k + 2] = -w * td;
  }
  return f;
}

// The contact point of a ContactForceTerm at its inputs z, and the input of
// each chain position (-1: a root translation, not an input).
struct ForceTermPoint {
  ForceTermPoint(const ContactForceTerm& term, const double* z)
      : input(ConfigurationInputs(term)),
        p(*term.model, term.model->contacts()[term.contact].body,
          term.model->contacts()[term.contact].position,
          [&](int k) { return input[k] >= 0 ? z[input[k]] : 0.0; }) {}
  static std::array<int, kMaxChainCoordinates> ConfigurationInputs(
      const ContactForceTerm& term) {
    const std::vector<int>& chain = term.model->chain_coordinates(
        term.model->contacts()[term.contact].body);
    std::array<int, kMaxChainCoordinates> input;
    input.fill(-1);
    for (size_t k = 0; k < chain.size(); ++k) {
      for (size_t i = 0; i < term.coordinates.size(); ++i) {
        if (term.coordinates[i] == chain[k]) input[k] = static_cast<int>(i);
      }
    }
    return input;
  }
  std::array<int, kMaxChainCoordinates> input;
  ChainPoint p;
};

}  // namespace

void ContactForceTerm::AnalyticJacobian(const double* z, double* c,
                                        double* jacobian) const {
  const ForceTermPoint point(*this, z);
  const ChainPoint& p = point.p;
  const std::array<int, kMaxChainCoordinates>& input = point.input;
  const int m = p.size();
  const int r = static_cast<int>(coordinates.size());
  const TermForce f = ForceOf(*this, z + r);
  for (int k = 0; k < m; ++k) {
    c[k] = -p.First(k).dot(f.force);
    for (int l = 0; l < m; ++l) {
      if (input[l] >= 0) {
        jacobian[input[l] * m + k] = -p.Derivative({k, l}).dot(f.force);
      }
    }
    for (int j = 0; j < f.variables; ++j) {
      jacobian[(r + j) * m + k] = -p.First(k).dot(f.d_var[j]);
    }
  }
}

void ContactForceTerm::AnalyticHessian(const double* z, const double* w,
                                       double* hessian) const {
  const ForceTermPoint point(*this, z);
  const ChainPoint& p = point.p;
  const std::array<int, kMaxChainCoordinates>& input = point.input;
  const int m = p.size();
  const int r = static_cast<int>(coordinates.size());
  const int inputs = r + static_cast<int>(weights.size()) * (slip ? 3 : 2);
  const TermForce f = ForceOf(*this, z + r);
  for (int l = 0; l < m; ++l) {
    if (input[l] < 0 || !p.rotates(l)) continue;
    for (int j = 0; j < m; ++j) {
      if (input[j] < 0 || !p.rotates(j)) continue;
      hessian[input[j] * inputs + input[l]] =
          -PointForceHessian(p, w, l, j, f.force);
    }
    const Eigen::Vector2d s1 = p.MaxArmSum(w, l);
    for (int v = 0; v < f.variables; ++v) {
      const double h = s1.dot(f.d_var[v]);
      hessian[(r + v) * inputs + input[l]] = h;
      hessian[input[l] * inputs + r + v] = h;
    }
  }
}

}  // namespace transcription_internal
}  // namespace workbench
