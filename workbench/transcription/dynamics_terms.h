#ifndef WORKBENCH_TRANSCRIPTION_DYNAMICS_TERMS_H_
#define WORKBENCH_TRANSCRIPTION_DYNAMICS_TERMS_H_

// The terms of the implicit dynamics rows of a multibody model (internal to
// the transcription; tests use them directly): evaluated by AD for every
// scalar type, with closed-form derivatives where chain_kinematics.h
// applies (chain_dynamics.h for the inverse dynamics).

#include <Eigen/Core>
#include <tuple>
#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/model/multibody_model.h"

namespace workbench {
namespace transcription_internal {

// The implicit dynamics of one point split into terms (summed into the same
// rows): RNEA(q, v, a) - B u - J_push^T F_push here, and one
// ContactForceTerm per contact point, so the Hessian of each term costs only
// its own inputs.
// M(q) a + C(q, v) v + g(q) - J_p(q)^T f_push (eq. 3.3.1 without the
// actuation and contact terms, which are added to the same rows by their
// own terms). Inputs [q_r, v_r, a]: q and v without the root translations,
// on which none of these terms depends (translation and Galilean
// invariance, MultibodyModel::coordinate_translates_root); they are passed
// as zeros.
struct InverseDynamicsTerm {
  const MultibodyModel* model;
  std::vector<int> coordinates;  // q_r / v_r entries: model coordinates
  std::vector<std::tuple<int, Eigen::Vector2d, Eigen::Vector2d>> pushes;
  bool analytic = false;  // chain_dynamics.h applies (ChainDynamicsSupported)
  template <typename T>
  void operator()(const T* z, T* out) const {
    const int n = model->dof();
    const int r = static_cast<int>(coordinates.size());
    VectorX<T> q = VectorX<T>::Constant(n, FromDouble<T>(0.0));
    VectorX<T> v = q;
    for (int k = 0; k < r; ++k) {
      q[coordinates[k]] = z[k];
      v[coordinates[k]] = z[r + k];
    }
    const Eigen::Map<const VectorX<T>> a(z + 2 * r, n);
    VectorX<T> tau = InverseDynamics<T>(*model, q, v, a);
    for (const auto& [body, point, force] : pushes) {
      tau -= PointJacobian<T>(*model, q, body, point).transpose() *
             Vector2<T>(FromDouble<T>(force.x()), FromDouble<T>(force.y()));
    }
    for (int i = 0; i < n; ++i) out[i] = tau[i];
  }
  // Closed form: eqs. D.1-D.4 of chain_dynamics.h, the pushes by K.1-K.3.
  bool HasAnalyticDerivatives() const { return analytic; }
  void AnalyticJacobian(const double* z, double* c, double* jacobian) const;
  void AnalyticHessian(const double* z, const double* w, double* hessian) const;
};

// -J_c(q)^T s (n lambda_perp + t lambda_par) of one contact point, the
// forces a weighted sum of one or two points' variables. Outputs are the
// rows of the contact body's chain coordinates (J_c is zero on the others);
// inputs the chain coordinates that do not translate the root (J_c does not
// depend on those), then the force variables.
struct ContactForceTerm {
  const MultibodyModel* model;
  int contact;
  bool slip;
  double force_scale;
  std::vector<double> weights;   // per source, each `slip ? 3 : 2` inputs
  std::vector<int> coordinates;  // configuration inputs: model coordinates
  bool analytic = false;         // chain_kinematics.h applies
  template <typename T>
  void operator()(const T* z, T* out) const {
    const int n = model->dof();
    const MultibodyModel::ContactPoint& point = model->contacts()[contact];
    const std::vector<int>& chain = model->chain_coordinates(point.body);
    const int m = static_cast<int>(chain.size());
    const int r = static_cast<int>(coordinates.size());
    VectorX<T> q = VectorX<T>::Constant(n, FromDouble<T>(0.0));
    for (int k = 0; k < r; ++k) q[coordinates[k]] = z[k];
    const int width = slip ? 3 : 2;
    T normal = FromDouble<T>(0.0), tangential = FromDouble<T>(0.0);
    for (size_t k = 0; k < weights.size(); ++k) {
      const T* vars = z + r + width * k;
      const T w = FromDouble<T>(weights[k] * force_scale);
      normal += w * vars[0];
      tangential += slip ? w * (vars[1] - vars[2]) : w * vars[1];
    }
    const Eigen::Vector2d nd = FloorNormal(model->floor());
    const Eigen::Vector2d td = FloorTangent(model->floor());
    const Vector2<T> force(
        FromDouble<T>(nd.x()) * normal + FromDouble<T>(td.x()) * tangential,
        FromDouble<T>(nd.y()) * normal + FromDouble<T>(td.y()) * tangential);
    const VectorX<T> generalized =
        PointJacobian<T>(*model, q, point.body, point.position).transpose() *
        force;
    for (int k = 0; k < m; ++k) out[k] = -generalized[chain[k]];
  }
  // Closed form by eqs. K.1-K.3: d out_k/dq_l = -d2p/dq_k dq_l . f, and
  // the Hessian of w^T out: -P^3 S1(w, max(l, j)) . f on (q_l, q_j) and
  // S1(w, l) . df/dvar on (q_l, var) (S1: ChainPoint::MaxArmSum).
  bool HasAnalyticDerivatives() const { return analytic; }
  void AnalyticJacobian(const double* z, double* c, double* jacobian) const;
  void AnalyticHessian(const double* z, const double* w, double* hessian) const;
};

}  // namespace transcription_internal
}  // namespace workbench

#endif  // WORKBENCH_TRANSCRIPTION_DYNAMICS_TERMS_H_
