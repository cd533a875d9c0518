#ifndef WORKBENCH_CONTACT_CONTACT_CONSTRAINTS_H_
#define WORKBENCH_CONTACT_CONTACT_CONSTRAINTS_H_

// Implicit contact constraints of thesis eqs. 4.3.1g-k (Posa, Cantu,
// Tedrake, "A direct method for trajectory optimization of rigid bodies
// through contact", IJRR 2014), per contact point c at one point of the
// mesh, with the tangential force split as eqs. 4.2.2-4.2.4:
//   lambda_par = lambda_par+ - lambda_par-,  lambda_par+-, lambda_perp >= 0.
//
//   0 <= phi_c(q')                       _|_  lambda_perp_c >= 0   (4.3.1g/h)
//   0 <= mu lambda_perp_c - lambda_par+_c - lambda_par-_c  _|_  gamma_c >= 0
//                                                                  (4.3.1i)
//   0 <= gamma_c + v_t,c                 _|_  lambda_par+_c >= 0
//   0 <= gamma_c - v_t,c                 _|_  lambda_par-_c >= 0
//
// with v_t = J_par(q) qd the slip velocity along the floor tangent and q'
// the configuration of the next point (gap shift, 4.3.1g) or of the same
// point. The slip pairs put gamma + v_t against the force pushing in +t:
// when the point slips forward (v_t > 0) only lambda_par- (backwards) may
// act and gamma = |v_t|, so friction opposes slip. Printed eqs. 4.3.1j-k
// pair gamma - J_par qd with lambda_par+, which lets friction push along
// the slip (the behaviour the thesis reports in Fig. 5.7); the pairing here
// is Posa et al.'s (gamma e + D^T v _|_ beta, with D = [t, -t]).
//
// Without slip (§6.4) the variables are lambda_perp and lambda_par, and the
// constraints are the gap pair, the cone mu lambda_perp +- lambda_par >= 0
// and the sticking condition lambda_perp_c v_t,c = 0.

#include <array>
#include <utility>
#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/chain_kinematics.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/model/multibody_model.h"
#include "workbench/nlp/feature_chain_rule.h"

namespace workbench {

// The complementarity pairs (a_i, b_i) of one contact point at one mesh
// point, in two blocks so that each block's derivatives stay small: the
// normal pair (its kinematics is the point's position at q') and the
// friction pairs (its kinematics is the point's velocity at (q, v)).
// Configurations and velocities are given on the coordinates that move the
// contact point's body only (MultibodyModel::chain_coordinates).
enum class PairOutput {
  kFactors,     // the non-variable factors a_i (>= 0); sticking extras
  kProducts,    // a_i * b_i (<= epsilon)
  kProductSum,  // sum_i a_i * b_i (penalty objective)
  // [a_1..a_k, a_1 b_1..a_k b_k]: factors and products from one evaluation
  // of the kinematics (one block where the NLP imposes both).
  kFactorsAndProducts,
};

namespace internal {
// A chain-restricted vector expanded to all n coordinates (zeros elsewhere:
// they do not move the point).
template <typename T>
VectorX<T> ExpandChain(const std::vector<int>& chain, int n, const T* values) {
  VectorX<T> full = VectorX<T>::Constant(n, FromDouble<T>(0.0));
  for (size_t k = 0; k < chain.size(); ++k) full[chain[k]] = values[k];
  return full;
}

// d(t . p_c)/dt = t . J_c(q) v [m/s] of contact point `contact` along
// `direction` (the floor's tangent: the slip; its normal: the gap rate),
// from [q (chain), v (chain)] at z.
template <typename T>
T PointVelocityAlong(const MultibodyModel& model, int contact,
                     const std::vector<int>& chain,
                     const Eigen::Vector2d& direction, const T* z) {
  const int n = model.dof();
  const int m = static_cast<int>(chain.size());
  const MultibodyModel::ContactPoint& point = model.contacts()[contact];
  const Vector2<T> velocity = PointJacobian<T>(model, ExpandChain(chain, n, z),
                                               point.body, point.position) *
                              ExpandChain(chain, n, z + m);
  return FromDouble<T>(direction.x()) * velocity.x() +
         FromDouble<T>(direction.y()) * velocity.y();
}

// Chain inputs a point velocity depends on nonlinearly: every coordinate
// but the root translations (J_c(q) v is linear in v and independent of
// them).
inline std::vector<int> RotationInputs(const MultibodyModel& model,
                                       const std::vector<int>& chain) {
  std::vector<int> nonlinear;
  for (size_t i = 0; i < chain.size(); ++i) {
    if (!model.coordinate_translates_root(chain[i])) {
      nonlinear.push_back(static_cast<int>(i));
    }
  }
  return nonlinear;
}
}  // namespace internal

// Normal pair: (phi_c(q'), lambda_perp). Inputs [q' (chain), lambda_perp].
// Closed-form derivatives (feature_chain_rule.h with s = phi_c, whose
// gradient and Hessian are n^T of eqs. K.1-K.3 of chain_kinematics.h) when
// the chain has no prismatic joint.
class NormalPair {
 public:
  NormalPair(const MultibodyModel* model, int contact, PairOutput output)
      : model_(model),
        contact_(contact),
        output_(output),
        chain_(&model->chain_coordinates(model->contacts()[contact].body)),
        analytic_(ChainKinematicsSupported(*model,
                                           model->contacts()[contact].body)) {}
  const std::vector<int>& chain() const { return *chain_; }
  int input_size() const { return static_cast<int>(chain_->size()) + 1; }
  int pair_count() const { return 1; }
  int output_size() const {
    return output_ == PairOutput::kFactorsAndProducts ? 2 : 1;
  }
  std::vector<int> NonlinearInputs() const {
    std::vector<int> nonlinear(chain_->size());
    for (size_t i = 0; i < nonlinear.size(); ++i)
      nonlinear[i] = static_cast<int>(i);
    return nonlinear;
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    const MultibodyModel::ContactPoint& point = model_->contacts()[contact_];
    const Vector2<T> p = PointPosition<T>(
        *model_, internal::ExpandChain(*chain_, model_->dof(), z), point.body,
        point.position);
    const Eigen::Vector2d normal = FloorNormal(model_->floor());
    const T gap = FromDouble<T>(normal.x()) * p.x() +
                  FromDouble<T>(normal.y()) *
                      (p.y() - FromDouble<T>(model_->floor().height));
    Outputs(gap, z[chain_->size()], out);
  }

  bool HasAnalyticDerivatives() const { return analytic_; }
  void AnalyticJacobian(const double* z, double* c, double* jacobian) const {
    const GapFeature gap(*this, z, false);
    FeatureJacobian<2>(gap.feature, z + gap.feature.size, output_size(),
                       Outer{this}, c, jacobian);
  }
  void AnalyticHessian(const double* z, const double* w,
                       double* hessian) const {
    const GapFeature gap(*this, z, true);
    FeatureHessian<2>(gap.feature, z + gap.feature.size, output_size(),
                      Outer{this}, w, hessian);
  }

 private:
  template <typename T>
  void Outputs(const T& gap, const T& force, T* out) const {
    if (output_ == PairOutput::kFactorsAndProducts) {
      out[0] = gap;
      out[1] = gap * force;
      return;
    }
    out[0] = output_ == PairOutput::kFactors ? gap : gap * force;
  }
  // g of feature_chain_rule.h: features [phi_c, lambda_perp].
  struct Outer {
    const NormalPair* pair;
    template <typename T>
    void operator()(const T* y, T* out) const {
      pair->Outputs(y[0], y[1], out);
    }
  };
  // phi_c and its derivatives on the chain at z.
  struct GapFeature {
    GapFeature(const NormalPair& pair, const double* z, bool with_hessian);
    std::array<double, kMaxChainCoordinates> gradient;
    std::array<double, kMaxChainCoordinates * kMaxChainCoordinates> hessian;
    ScalarFeature feature;
  };

  const MultibodyModel* model_;
  int contact_;
  PairOutput output_;
  const std::vector<int>* chain_;
  bool analytic_;
};

// The Hessian only when `with_hessian`.
inline NormalPair::GapFeature::GapFeature(const NormalPair& pair,
                                          const double* z, bool with_hessian) {
  const MultibodyModel& model = *pair.model_;
  const MultibodyModel::ContactPoint& point = model.contacts()[pair.contact_];
  const ChainPoint p(model, point.body, point.position,
                     [z](int k) { return z[k]; });
  const Eigen::Vector2d normal = FloorNormal(model.floor());
  const int m = p.size();
  for (int i = 0; i < m; ++i) {
    gradient[i] = normal.dot(p.First(i));
    if (!with_hessian) continue;
    for (int j = 0; j < m; ++j) {
      hessian[j * m + i] = normal.dot(p.Derivative({i, j}));
    }
  }
  feature = {m, normal.dot(p.position()) - normal.y() * model.floor().height,
             gradient.data(), hessian.data()};
}

// Friction pairs. Inputs [q (chain), v (chain), variables]:
//   slip:    [lambda_perp, lambda_par+, lambda_par-, gamma], pairs
//            (mu lambda_perp - lambda_par+ - lambda_par-, gamma),
//            (gamma + v_t, lambda_par+), (gamma - v_t, lambda_par-);
//   no slip: [lambda_perp, lambda_par], no pairs, factors
//            mu lambda_perp - lambda_par >= 0, mu lambda_perp + lambda_par
//            >= 0 and the sticking product lambda_perp v_t (= 0).
class FrictionPairs {
 public:
  FrictionPairs(const MultibodyModel* model, int contact, bool slip,
                PairOutput output)
      : model_(model),
        contact_(contact),
        slip_(slip),
        output_(output),
        chain_(&model->chain_coordinates(model->contacts()[contact].body)),
        analytic_(ChainKinematicsSupported(*model,
                                           model->contacts()[contact].body)) {}
  const std::vector<int>& chain() const { return *chain_; }
  int variables() const { return slip_ ? 4 : 2; }
  int input_size() const {
    return 2 * static_cast<int>(chain_->size()) + variables();
  }
  int pair_count() const { return slip_ ? 3 : 0; }
  int output_size() const {
    if (output_ == PairOutput::kProductSum) return 1;
    if (slip_) return output_ == PairOutput::kFactorsAndProducts ? 6 : 3;
    return output_ == PairOutput::kProducts ? 0 : 3;
  }
  // The slip velocity J_par(q) v is linear in v and independent of the root
  // translations (MultibodyModel::coordinate_translates_root), so the
  // second derivatives pair the other chain coordinates with anything, and
  // the pair variables with each other and with v: listing those
  // coordinates and the force/slack variables that multiply v or gamma
  // (slip: lambda_par+, lambda_par-, gamma; no slip: lambda_perp) covers
  // every nonzero second derivative.
  std::vector<int> NonlinearInputs() const {
    const int m = static_cast<int>(chain_->size());
    std::vector<int> nonlinear = internal::RotationInputs(*model_, *chain_);
    if (slip_) {
      for (int j = 1; j < 4; ++j) nonlinear.push_back(2 * m + j);
    } else {
      nonlinear.push_back(2 * m);  // lambda_perp
    }
    return nonlinear;
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    const int m = static_cast<int>(chain_->size());
    const T slip = internal::PointVelocityAlong(
        *model_, contact_, *chain_, FloorTangent(model_->floor()), z);
    Outputs(slip, z + 2 * m, out);
  }

  // Closed form (feature_chain_rule.h with s = v_t = t^T sum_j dp/dq_j v_j,
  // differentiated by eqs. K.1-K.3) when the chain has no prismatic joint.
  bool HasAnalyticDerivatives() const { return analytic_; }
  void AnalyticJacobian(const double* z, double* c, double* jacobian) const {
    const SlipFeature slip(*this, z, false);
    const double* vars = z + slip.feature.size;
    if (slip_) {
      FeatureJacobian<5>(slip.feature, vars, output_size(), Outer{this}, c,
                         jacobian);
    } else {
      FeatureJacobian<3>(slip.feature, vars, output_size(), Outer{this}, c,
                         jacobian);
    }
  }
  void AnalyticHessian(const double* z, const double* w,
                       double* hessian) const {
    const SlipFeature slip(*this, z, true);
    const double* vars = z + slip.feature.size;
    if (slip_) {
      FeatureHessian<5>(slip.feature, vars, output_size(), Outer{this}, w,
                        hessian);
    } else {
      FeatureHessian<3>(slip.feature, vars, output_size(), Outer{this}, w,
                        hessian);
    }
  }

 private:
  template <typename T>
  void Outputs(const T& slip, const T* vars, T* out) const {
    const T mu = FromDouble<T>(model_->friction());
    if (!slip_) {
      if (output_ == PairOutput::kFactors ||
          output_ == PairOutput::kFactorsAndProducts) {
        out[0] = mu * vars[0] - vars[1];
        out[1] = mu * vars[0] + vars[1];
        out[2] = vars[0] * slip;
      } else if (output_ == PairOutput::kProductSum) {
        out[0] = FromDouble<T>(0.0);
      }
      return;
    }
    const T a[3] = {mu * vars[0] - vars[1] - vars[2], vars[3] + slip,
                    vars[3] - slip};
    const T b[3] = {vars[3], vars[1], vars[2]};
    switch (output_) {
      case PairOutput::kFactors:
        for (int i = 0; i < 3; ++i) out[i] = a[i];
        break;
      case PairOutput::kProducts:
        for (int i = 0; i < 3; ++i) out[i] = a[i] * b[i];
        break;
      case PairOutput::kProductSum:
        out[0] = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        break;
      case PairOutput::kFactorsAndProducts:
        for (int i = 0; i < 3; ++i) {
          out[i] = a[i];
          out[3 + i] = a[i] * b[i];
        }
        break;
    }
  }
  // g of feature_chain_rule.h: features [v_t, variables].
  struct Outer {
    const FrictionPairs* pairs;
    template <typename T>
    void operator()(const T* y, T* out) const {
      pairs->Outputs(y[0], y + 1, out);
    }
  };
  // v_t and its derivatives on [q (chain), v (chain)] at z.
  struct SlipFeature {
    SlipFeature(const FrictionPairs& pairs, const double* z, bool with_hessian);
    static constexpr int kMax = 2 * kMaxChainCoordinates;
    std::array<double, kMax> gradient;
    std::array<double, kMax * kMax> hessian;
    ScalarFeature feature;
  };

  const MultibodyModel* model_;
  int contact_;
  bool slip_;
  PairOutput output_;
  const std::vector<int>* chain_;
  bool analytic_;
};

// dv_t/dv_j = t^T dp/dq_j, dv_t/dq_i = sum_j t^T d2p/dq_i dq_j v_j
// = -t^T S1(v, i), d2v_t/dq_i dv_j = t^T d2p/dq_i dq_j,
// d2v_t/dq_i dq_l = sum_j t^T d3p/dq_i dq_l dq_j v_j = t^T P^3 S1(v, max(i,
// l)), d2v_t/dv2 = 0 (eq. K.3; S1 = ChainPoint::MaxArmSum, zero unless i and l
// rotate). The Hessian only when `with_hessian`.
inline FrictionPairs::SlipFeature::SlipFeature(const FrictionPairs& pairs,
                                               const double* z,
                                               bool with_hessian) {
  const MultibodyModel& model = *pairs.model_;
  const MultibodyModel::ContactPoint& point = model.contacts()[pairs.contact_];
  const ChainPoint p(model, point.body, point.position,
                     [z](int k) { return z[k]; });
  const Eigen::Vector2d tangent = FloorTangent(model.floor());
  const int m = p.size();
  const int k2 = 2 * m;
  const double* v = z + m;
  double slip = 0.0;
  // t^T S1(v, l) per rotating l, and t^T P^3 S1(v, l).
  std::array<double, kMaxChainCoordinates> s1, s3;
  for (int j = 0; j < m; ++j) {
    gradient[m + j] = tangent.dot(p.First(j));
    slip += gradient[m + j] * v[j];
    if (!p.rotates(j)) continue;
    const Eigen::Vector2d sum = p.MaxArmSum(v, j);
    s1[j] = tangent.dot(sum);
    s3[j] = tangent.dot(PerpPower(sum, 3));
  }
  for (int i = 0; i < m; ++i) gradient[i] = p.rotates(i) ? -s1[i] : 0.0;
  feature = {k2, slip, gradient.data(), hessian.data()};
  if (!with_hessian) return;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const double dij = tangent.dot(p.Derivative({i, j}));
      hessian[(m + j) * k2 + i] = dij;
      hessian[i * k2 + m + j] = dij;
      hessian[(m + j) * k2 + m + i] = 0.0;
      hessian[j * k2 + i] =
          p.rotates(i) && p.rotates(j) ? s3[std::max(i, j)] : 0.0;
    }
  }
}

// The gap phi(q) >= 0 of the enabled contacts at a point that carries no
// contact forces (C.0.1m). Input q (n), output ne.
class GapFunction {
 public:
  GapFunction(const MultibodyModel* model, std::vector<int> enabled)
      : model_(model), enabled_(std::move(enabled)) {}
  template <typename T>
  void operator()(const T* z, T* out) const {
    const VectorX<T> gap =
        Gap<T>(*model_, Eigen::Map<const VectorX<T>>(z, model_->dof()));
    for (size_t e = 0; e < enabled_.size(); ++e) out[e] = gap[enabled_[e]];
  }

 private:
  const MultibodyModel* model_;
  std::vector<int> enabled_;
};

// The normal velocity J_perp(q) v [m/s] of one contact point (the rate of
// its gap), the touchdown row of a contact schedule (contact_schedule.h).
// Inputs [q (chain), v (chain)], output 1; linear in v.
class NormalVelocity {
 public:
  NormalVelocity(const MultibodyModel* model, int contact)
      : model_(model),
        contact_(contact),
        chain_(&model->chain_coordinates(model->contacts()[contact].body)) {}
  int input_size() const { return 2 * static_cast<int>(chain_->size()); }
  // Second derivatives pair the chain's rotations with anything.
  std::vector<int> NonlinearInputs() const {
    return internal::RotationInputs(*model_, *chain_);
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = internal::PointVelocityAlong(*model_, contact_, *chain_,
                                          FloorNormal(model_->floor()), z);
  }

 private:
  const MultibodyModel* model_;
  int contact_;
  const std::vector<int>* chain_;
};

// Plastic impact at a touchdown knot of a contact schedule
// (contact_schedule.h; Hurmuzlu, Marghitu, IJRR 1994; DIRCON's impact map,
// Posa, Kuindersma, Tedrake, ICRA 2016):
//
//   M(q) (v+ - v-) - s sum_c J_c(q)^T (Lambda_perp,c n + Lambda_par,c t) = 0
//
// with q the knot's configuration, v- and v+ the velocities before and
// after, n and t the floor's normal and tangent, Lambda the impulses of the
// points touching down in units of s [N] times seconds (s = force_scale),
// and J_perp,c v+ = 0 (plastic: the touchdown row) imposed by the schedule.
// Inputs [q (n), v+ (n), v- (n), (Lambda_perp, Lambda_par) per point],
// outputs n; linear in the velocities and impulses.
class PlasticImpact {
 public:
  PlasticImpact(const MultibodyModel* model, std::vector<int> contacts,
                double impulse_scale)
      : model_(model),
        contacts_(std::move(contacts)),
        impulse_scale_(impulse_scale) {}
  int input_size() const {
    return 3 * model_->dof() + 2 * static_cast<int>(contacts_.size());
  }
  int output_size() const { return model_->dof(); }
  // Second derivatives pair q with anything.
  std::vector<int> NonlinearInputs() const {
    std::vector<int> nonlinear(model_->dof());
    for (int i = 0; i < model_->dof(); ++i) nonlinear[i] = i;
    return nonlinear;
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    const int n = model_->dof();
    const Eigen::Map<const VectorX<T>> q(z, n), after(z + n, n),
        before(z + 2 * n, n);
    VectorX<T> residual = MassMatrix<T>(*model_, q) * (after - before);
    const Eigen::Vector2d normal = FloorNormal(model_->floor());
    const Eigen::Vector2d tangent = FloorTangent(model_->floor());
    const T* impulses = z + 3 * n;
    for (size_t c = 0; c < contacts_.size(); ++c) {
      const MultibodyModel::ContactPoint& point =
          model_->contacts()[contacts_[c]];
      const Eigen::Matrix<T, 2, Eigen::Dynamic> jacobian =
          PointJacobian<T>(*model_, q, point.body, point.position);
      Vector2<T> impulse;
      for (int a = 0; a < 2; ++a) {
        impulse[a] = FromDouble<T>(impulse_scale_) *
                     (FromDouble<T>(normal[a]) * impulses[2 * c] +
                      FromDouble<T>(tangent[a]) * impulses[2 * c + 1]);
      }
      residual -= jacobian.transpose() * impulse;
    }
    for (int i = 0; i < n; ++i) out[i] = residual[i];
  }

 private:
  const MultibodyModel* model_;
  std::vector<int> contacts_;
  double impulse_scale_;
};

}  // namespace workbench

#endif  // WORKBENCH_CONTACT_CONTACT_CONSTRAINTS_H_
