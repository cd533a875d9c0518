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

// Evaluates the factor pairs (a_i, b_i) of one contact point's
// complementarity constraints at one mesh point, and the sticking-mode
// extras. One block per contact point keeps each block's derivatives small
// (its kinematics is one point's).
//
// Inputs z: [q' (n) if separate] [q (n), v (n)] [contact variables]:
//   slip:    [lambda_perp, lambda_par+, lambda_par-, gamma]
//   no slip: [lambda_perp, lambda_par]
// forces in units of the transcription's force scale, gamma in m/s.
// Pairs (slip): (phi, lambda_perp), (mu lambda_perp - lambda_par+ -
// lambda_par-, gamma), (gamma + v_t, lambda_par+), (gamma - v_t,
// lambda_par-); no slip: (phi, lambda_perp) and the extras
// mu lambda_perp - lambda_par >= 0, mu lambda_perp + lambda_par >= 0,
// lambda_perp v_t = 0.
class ContactPointPairs {
 public:
  enum class Output {
    kFactors,     // the non-variable factors a_i (>= 0), then extras
    kProducts,    // a_i * b_i (<= epsilon)
    kProductSum,  // sum_i a_i * b_i (penalty objective)
  };

  ContactPointPairs(const MultibodyModel* model, int contact, bool slip,
                    bool separate_gap_configuration, Output output)
      : model_(model),
        contact_(contact),
        slip_(slip),
        separate_(separate_gap_configuration),
        output_(output) {}

  int variables() const { return slip_ ? 4 : 2; }
  int input_size() const {
    return (separate_ ? 1 : 0) * model_->dof() + 2 * model_->dof() +
           variables();
  }
  int pair_count() const { return slip_ ? 4 : 1; }
  int extra_count() const { return slip_ ? 0 : 3; }
  int output_size() const {
    switch (output_) {
      case Output::kFactors:
        return pair_count() + extra_count();
      case Output::kProducts:
        return pair_count();
      case Output::kProductSum:
        return 1;
    }
    return 0;
  }
  // Inputs entering nonlinearly (configurations, velocities, gamma); the
  // forces enter only bilinearly with them.
  std::vector<int> NonlinearInputs() const {
    std::vector<int> nonlinear;
    const int kinematic = (separate_ ? 3 : 2) * model_->dof();
    for (int i = 0; i < kinematic; ++i) nonlinear.push_back(i);
    if (slip_) nonlinear.push_back(kinematic + 3);  // gamma
    return nonlinear;
  }

  template <typename T>
  void operator()(const T* z, T* out) const {
    const int n = model_->dof();
    const int offset = separate_ ? n : 0;
    using ConstMap = Eigen::Map<const VectorX<T>>;
    const MultibodyModel::ContactPoint& point = model_->contacts()[contact_];
    const Eigen::Vector2d normal = FloorNormal(model_->floor());
    const Eigen::Vector2d tangent = FloorTangent(model_->floor());
    const Vector2<T> p =
        PointPosition<T>(*model_, ConstMap(z, n), point.body, point.position);
    const T gap = FromDouble<T>(normal.x()) * p.x() +
                  FromDouble<T>(normal.y()) *
                      (p.y() - FromDouble<T>(model_->floor().height));
    const Vector2<T> velocity =
        PointJacobian<T>(*model_, ConstMap(z + offset, n), point.body,
                         point.position) *
        ConstMap(z + offset + n, n);
    const T slip = FromDouble<T>(tangent.x()) * velocity.x() +
                   FromDouble<T>(tangent.y()) * velocity.y();
    const T* vars = z + offset + 2 * n;
    const T mu = FromDouble<T>(model_->friction());
    T a[4], b[4];
    a[0] = gap;
    b[0] = vars[0];
    if (slip_) {
      a[1] = mu * vars[0] - vars[1] - vars[2];
      b[1] = vars[3];
      a[2] = vars[3] + slip;
      b[2] = vars[1];
      a[3] = vars[3] - slip;
      b[3] = vars[2];
    }
    const int pairs = pair_count();
    switch (output_) {
      case Output::kFactors:
        for (int i = 0; i < pairs; ++i) out[i] = a[i];
        if (!slip_) {
          out[1] = mu * vars[0] - vars[1];
          out[2] = mu * vars[0] + vars[1];
          out[3] = vars[0] * slip;
        }
        break;
      case Output::kProducts:
        for (int i = 0; i < pairs; ++i) out[i] = a[i] * b[i];
        break;
      case Output::kProductSum: {
        T sum = FromDouble<T>(0.0);
        for (int i = 0; i < pairs; ++i) sum += a[i] * b[i];
        out[0] = sum;
        break;
      }
    }
  }

 private:
  const MultibodyModel* model_;
  int contact_;
  bool slip_;
  bool separate_;
  Output output_;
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

}  // namespace workbench

#endif  // WORKBENCH_CONTACT_CONTACT_CONSTRAINTS_H_
