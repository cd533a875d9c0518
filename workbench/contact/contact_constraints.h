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

#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/model/multibody_model.h"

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
}  // namespace internal

// Normal pair: (phi_c(q'), lambda_perp). Inputs [q' (chain), lambda_perp].
class NormalPair {
 public:
  NormalPair(const MultibodyModel* model, int contact, PairOutput output)
      : model_(model),
        contact_(contact),
        output_(output),
        chain_(&model->chain_coordinates(model->contacts()[contact].body)) {}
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
    const T& force = z[chain_->size()];
    if (output_ == PairOutput::kFactorsAndProducts) {
      out[0] = gap;
      out[1] = gap * force;
      return;
    }
    out[0] = output_ == PairOutput::kFactors ? gap : gap * force;
  }

 private:
  const MultibodyModel* model_;
  int contact_;
  PairOutput output_;
  const std::vector<int>* chain_;
};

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
        chain_(&model->chain_coordinates(model->contacts()[contact].body)) {}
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
    std::vector<int> nonlinear;
    for (int i = 0; i < m; ++i) {
      if (!model_->coordinate_translates_root((*chain_)[i])) {
        nonlinear.push_back(i);
      }
    }
    if (slip_) {
      for (int j = 1; j < 4; ++j) nonlinear.push_back(2 * m + j);
    } else {
      nonlinear.push_back(2 * m);  // lambda_perp
    }
    return nonlinear;
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    const int n = model_->dof();
    const int m = static_cast<int>(chain_->size());
    const MultibodyModel::ContactPoint& point = model_->contacts()[contact_];
    const Vector2<T> velocity =
        PointJacobian<T>(*model_, internal::ExpandChain(*chain_, n, z),
                         point.body, point.position) *
        internal::ExpandChain(*chain_, n, z + m);
    const Eigen::Vector2d tangent = FloorTangent(model_->floor());
    const T slip = FromDouble<T>(tangent.x()) * velocity.x() +
                   FromDouble<T>(tangent.y()) * velocity.y();
    const T* vars = z + 2 * m;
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

 private:
  const MultibodyModel* model_;
  int contact_;
  bool slip_;
  PairOutput output_;
  const std::vector<int>* chain_;
};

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
    std::vector<int> nonlinear;
    for (size_t i = 0; i < chain_->size(); ++i) {
      if (!model_->coordinate_translates_root((*chain_)[i])) {
        nonlinear.push_back(static_cast<int>(i));
      }
    }
    return nonlinear;
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    const int n = model_->dof();
    const int m = static_cast<int>(chain_->size());
    const MultibodyModel::ContactPoint& point = model_->contacts()[contact_];
    const Vector2<T> velocity =
        PointJacobian<T>(*model_, internal::ExpandChain(*chain_, n, z),
                         point.body, point.position) *
        internal::ExpandChain(*chain_, n, z + m);
    const Eigen::Vector2d normal = FloorNormal(model_->floor());
    out[0] = FromDouble<T>(normal.x()) * velocity.x() +
             FromDouble<T>(normal.y()) * velocity.y();
  }

 private:
  const MultibodyModel* model_;
  int contact_;
  const std::vector<int>* chain_;
};

}  // namespace workbench

#endif  // WORKBENCH_CONTACT_CONTACT_CONSTRAINTS_H_
