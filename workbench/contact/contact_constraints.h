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

// Evaluates the factor pairs (a_i, b_i) of one mesh point's complementarity
// constraints, and the sticking-mode extras.
//
// Inputs z: [q' (n) if separate] [q (n), v (n)] [contact variables], where
// the contact variables are, per enabled contact e (ne of them):
//   slip:    [lambda_perp (ne), lambda_par+ (ne), lambda_par- (ne), gamma (ne)]
//   no slip: [lambda_perp (ne), lambda_par (ne)]
// in units of force_scale (N) for forces, m/s for gamma.
class ContactPairs {
 public:
  enum class Output {
    kFactors,     // the non-variable factors a_i (>= 0), then extras
    kProducts,    // a_i * b_i (<= epsilon)
    kProductSum,  // sum_i a_i * b_i (penalty objective)
  };

  ContactPairs(const MultibodyModel* model, std::vector<int> enabled,
               bool slip, bool separate_gap_configuration, double force_scale,
               Output output);

  int input_size() const;
  int output_size() const;
  int pair_count() const;   // pairs per point
  int extra_count() const;  // no-slip extras (cone x2, sticking) in kFactors

  template <typename T>
  void operator()(const T* z, T* out) const;

 private:
  const MultibodyModel* model_;
  std::vector<int> enabled_;
  bool slip_;
  bool separate_;
  double force_scale_;
  Output output_;
};

template <typename T>
void ContactPairs::operator()(const T* z, T* out) const {
  const int n = model_->dof();
  const int ne = static_cast<int>(enabled_.size());
  const int offset = separate_ ? n : 0;
  using ConstMap = Eigen::Map<const VectorX<T>>;
  const ConstMap q_gap(z, n);
  const ConstMap q(z + offset, n);
  const ConstMap v(z + offset + n, n);
  const T* vars = z + offset + 2 * n;
  const VectorX<T> gap = Gap<T>(*model_, q_gap);
  const VectorX<T> slip = SlipVelocity<T>(*model_, q, v);
  const T mu = FromDouble<T>(model_->friction());
  // Collect pairs (a_i, b_i).
  std::vector<T> a, b;
  a.reserve(4 * ne);
  b.reserve(4 * ne);
  for (int e = 0; e < ne; ++e) {
    const int c = enabled_[e];
    a.push_back(gap[c]);
    b.push_back(vars[e]);
    if (slip_) {
      const T& normal = vars[e];
      const T& plus = vars[ne + e];
      const T& minus = vars[2 * ne + e];
      const T& gamma = vars[3 * ne + e];
      // Forces in units of force_scale, slip speeds in m/s: the cone factor
      // is in force units, the slip factors in m/s.
      a.push_back(mu * normal - plus - minus);
      b.push_back(gamma);
      a.push_back(gamma + slip[c]);
      b.push_back(plus);
      a.push_back(gamma - slip[c]);
      b.push_back(minus);
    }
  }
  const int pairs = static_cast<int>(a.size());
  switch (output_) {
    case Output::kFactors: {
      for (int i = 0; i < pairs; ++i) out[i] = a[i];
      if (!slip_) {
        for (int e = 0; e < ne; ++e) {
          const T& normal = vars[e];
          const T& tangential = vars[ne + e];
          out[pairs + 3 * e] = mu * normal - tangential;
          out[pairs + 3 * e + 1] = mu * normal + tangential;
          out[pairs + 3 * e + 2] = normal * slip[enabled_[e]];
        }
      }
      break;
    }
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
