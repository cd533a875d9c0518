#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <tuple>

#include "workbench/common/time_window.h"
#include "workbench/contact/contact_constraints.h"
#include "workbench/model/chain_dynamics.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/transcription/block_terms.h"
#include "workbench/transcription/dynamics_terms.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
using transcription_internal::Append;
using transcription_internal::ContactForceTerm;
using transcription_internal::DistinctBlocks;
using transcription_internal::InverseDynamicsTerm;
using transcription_internal::Localize;
using transcription_internal::LocalTerm;
using transcription_internal::Range;
using transcription_internal::SegmentLength;
using transcription_internal::Term;
using transcription_internal::Wrap;

namespace {

// Dynamics at one collocated point (see DynamicsForm), with the state
// possibly derived from neighbouring points (compressed forms) and the
// contact forces possibly interpolated from the knots.
struct PointDynamicsFunctor {
  const DynamicsModel* model;
  const MultibodyModel* multibody;  // null for functor models
  bool implicit;
  int nq, nx, nu, na;
  // State: first-order x rows (nq == 0), or q rows and v rows.
  std::vector<LocalTerm> x_terms, q_terms, v_terms;
  SegmentLength h;
  int u_offset;
  // Contact variables: sum_k weight_k * vars[offset_k ..].
  std::vector<std::pair<int, double>> contact_terms;
  std::vector<int> enabled;
  bool slip;
  double force_scale;
  int a_offset;
  // External generalized force at this point's time: sum of J_p^T F.
  std::vector<std::tuple<int, Eigen::Vector2d, Eigen::Vector2d>> pushes;

  template <typename T>
  void operator()(const T* z, T* out) const {
    const T step = h.Evaluate(z);
    VectorX<T> x = VectorX<T>::Constant(nx, FromDouble<T>(0.0));
    if (nq > 0) {
      Accumulate(q_terms, z, step, nq, x.data());
      Accumulate(v_terms, z, step, nq, x.data() + nq);
    } else {
      Accumulate(x_terms, z, step, nx, x.data());
    }
    const Eigen::Map<const VectorX<T>> u(z + u_offset, nu);
    const Eigen::Map<const VectorX<T>> a(z + a_offset, na);
    const int nc = model->contact_count();
    VectorX<T> lambda = VectorX<T>::Constant(2 * nc, FromDouble<T>(0.0));
    const int ne = static_cast<int>(enabled.size());
    for (const auto& [offset, weight] : contact_terms) {
      const T w = FromDouble<T>(weight * force_scale);
      for (int e = 0; e < ne; ++e) {
        const int c = enabled[e];
        lambda[c] += w * z[offset + e];
        lambda[nc + c] +=
            slip ? w * (z[offset + ne + e] - z[offset + 2 * ne + e])
                 : w * z[offset + ne + e];
      }
    }
    if (multibody == nullptr) {
      VectorX<T> xdot;
      model->StateDerivative(x, u, lambda, &xdot);
      const int skip = nx - na;
      for (int i = 0; i < na; ++i) out[i] = a[i] - xdot[skip + i];
      return;
    }
    const auto q = x.head(nq);
    const auto v = x.tail(nq);
    VectorX<T> external = VectorX<T>::Constant(nq, FromDouble<T>(0.0));
    for (const auto& [body, point, force] : pushes) {
      external +=
          PointJacobian<T>(*multibody, q, body, point).transpose() *
          Vector2<T>(FromDouble<T>(force.x()), FromDouble<T>(force.y()));
    }
    if (implicit) {
      const VectorX<T> r =
          InverseDynamicsResidual<T>(*multibody, q, v, a, u, lambda) - external;
      for (int i = 0; i < nq; ++i) out[i] = r[i];
    } else {
      const VectorX<T> forces =
          GeneralizedForces<T>(*multibody, q, v, u, lambda) + external;
      const VectorX<T> qdd = MassMatrix<T>(*multibody, q).llt().solve(forces);
      for (int i = 0; i < nq; ++i) out[i] = a[i] - qdd[i];
    }
  }
};

// -B u: the actuated coordinates' rows of eq. 3.3.1, affine (no Hessian,
// a constant Jacobian). Inputs u.
struct ActuationTerm {
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int j = 0; j < size; ++j) out[j] = -z[j];
  }
  int size;
};

}  // namespace

void Transcription::AddDynamics() {
  const MultibodyModel* mb = model_->multibody();
  for (size_t s = 0; s < segment_points_.size(); ++s) {
    const std::vector<int>& ids = segment_points_[s];
    const double f0 = mesh_[s], f1 = mesh_[s + 1];
    const std::vector<CollocationPoint> pts = scheme_->Points(degrees_[s]);
    for (size_t i = 0; i < ids.size(); ++i) {
      const PointLayout& p = points_[ids[i]];
      // Knots are shared: the dynamics of a knot belong to the segment that
      // starts there (or, for the last knot, to the last segment; or to its
      // own segment, for the earlier copy of a phase boundary knot).
      if (!p.collocated) continue;
      if (p.is_knot && i + 1 == ids.size() && s + 1 < segment_points_.size() &&
          segment_points_[s + 1].front() == ids.back()) {
        continue;
      }
      if (mb != nullptr && options_.form == DynamicsForm::kImplicit &&
          p.x >= 0) {
        AddImplicitDynamics(ids, static_cast<int>(i), pts[i].tau);
        continue;
      }
      PointDynamicsFunctor f;
      f.model = model_.get();
      f.multibody = mb;
      f.implicit = options_.form == DynamicsForm::kImplicit;
      f.nq = nq_;
      f.nx = nx_;
      f.nu = nu_;
      f.na = na_;
      f.enabled = enabled_;
      f.slip = options_.contact.slip;
      f.force_scale = force_scale_;
      // State terms (own state, or the scheme's derived combination).
      std::vector<Term> q_terms, v_terms, x_terms;
      if (p.x >= 0) {
        if (nq_ > 0) {
          q_terms.push_back({p.x, 0, 1.0});
          v_terms.push_back({p.x + nq_, 0, 1.0});
        } else {
          x_terms.push_back({p.x, 0, 1.0});
        }
      } else {
        const PointCombination c = scheme_->DerivedState(i, degrees_[s]);
        for (size_t j = 0; j < ids.size(); ++j) {
          const PointLayout& pj = points_[ids[j]];
          const double val = j < c.value.size() ? c.value[j] : 0.0;
          const double der = j < c.derivative.size() ? c.derivative[j] : 0.0;
          if (nq_ > 0) {
            if (val != 0.0) {
              q_terms.push_back({pj.x, 0, val});
              v_terms.push_back({pj.x + nq_, 0, val});
            }
            if (der != 0.0) {
              q_terms.push_back({pj.x + nq_, 1, der});
              v_terms.push_back({pj.a, 1, der});
            }
          } else {
            if (val != 0.0) x_terms.push_back({pj.x, 0, val});
            if (der != 0.0) x_terms.push_back({pj.a, 1, der});
          }
        }
      }
      std::vector<Term> all_state = q_terms;
      all_state.insert(all_state.end(), v_terms.begin(), v_terms.end());
      all_state.insert(all_state.end(), x_terms.begin(), x_terms.end());
      const int width = nq_ > 0 ? nq_ : nx_;
      const std::vector<int> blocks = DistinctBlocks(all_state);
      std::vector<int> vars;
      for (int b : blocks) Append(&vars, Range(b, width));
      std::vector<int> nonlinear = Range(0, static_cast<int>(vars.size()));
      f.q_terms = Localize(q_terms, blocks, width, 0);
      f.v_terms = Localize(v_terms, blocks, width, 0);
      f.x_terms = Localize(x_terms, blocks, width, 0);
      const bool uses_h = std::any_of(all_state.begin(), all_state.end(),
                                      [](const Term& t) { return t.hpow > 0; });
      const TimeScale scale = TimeScaleOf(f0, f1);
      f.h.fixed = scale.fixed;
      f.h.fraction = scale.fraction;
      if (uses_h && scale.var >= 0) {
        f.h.t_local = static_cast<int>(vars.size());
        nonlinear.push_back(f.h.t_local);
        vars.push_back(scale.var);
      }
      f.u_offset = static_cast<int>(vars.size());
      Append(&vars, Range(p.u, nu_));
      // Contact forces: own variables or the knots' interpolation.
      if (contact_width_ > 0) {
        std::vector<std::pair<int, double>> sources;
        if (p.contact >= 0) {
          sources.push_back({p.contact, 1.0});
        } else {
          const double tau = pts[i].tau;
          sources.push_back({points_[ids.front()].contact, 1.0 - tau});
          sources.push_back({points_[ids.back()].contact, tau});
        }
        for (const auto& [var, weight] : sources) {
          f.contact_terms.push_back({static_cast<int>(vars.size()), weight});
          Append(&vars, Range(var, contact_width_));
        }
      }
      f.a_offset = static_cast<int>(vars.size());
      Append(&vars, Range(p.a, na_));
      // Perturbations active at this point's time (at the initial T).
      const double t = p.fraction * options_.duration;
      for (const Perturbation& push : options_.perturbations) {
        if (mb == nullptr) continue;
        const int body = mb->FindBody(push.body);  // checked up front
        if (InTimeWindow(t, push.start, push.end)) {
          f.pushes.push_back({body, push.point, push.force});
        }
      }
      const int inputs = static_cast<int>(vars.size());
      const int row = nlp_.AddConstraint(
          Wrap("dynamics", inputs, na_, std::move(f), nonlinear), vars,
          Eigen::VectorXd::Zero(na_), Eigen::VectorXd::Zero(na_), "dynamics");
      TagRows(row, na_, "dynamics", p.fraction, PointScale(p));
      dynamics_rows_.push_back({row, p.a});
    }
  }
}

void Transcription::AddImplicitDynamics(const std::vector<int>& ids, int i,
                                        double tau) {
  const MultibodyModel* mb = model_->multibody();
  const PointLayout& p = points_[ids[i]];
  const int n = nq_;
  InverseDynamicsTerm body{mb, {}, {}, ChainDynamicsSupported(*mb)};
  for (int k = 0; k < n; ++k) {
    if (!mb->coordinate_translates_root(k)) body.coordinates.push_back(k);
  }
  const int r = static_cast<int>(body.coordinates.size());
  const double t = p.fraction * options_.duration;
  for (const Perturbation& push : options_.perturbations) {
    const int b = mb->FindBody(push.body);  // checked up front
    if (InTimeWindow(t, push.start, push.end)) {
      body.pushes.push_back({b, push.point, push.force});
    }
  }
  std::vector<int> vars;
  for (int k : body.coordinates) vars.push_back(p.x + k);
  for (int k : body.coordinates) vars.push_back(p.x + n + k);
  Append(&vars, Range(p.a, n));
  const int row = nlp_.AddConstraint(
      Wrap("inverse_dynamics", static_cast<int>(vars.size()), n, body,
           Range(0, 2 * r)),
      vars, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), "dynamics");
  TagRows(row, n, "dynamics", p.fraction, PointScale(p));
  dynamics_rows_.push_back({row, p.a});
  if (nu_ > 0) {
    std::vector<int> rows;
    for (int k : mb->actuated_coordinates()) rows.push_back(row + k);
    nlp_.AddConstraintTerm(
        rows, Wrap("actuation", nu_, nu_, ActuationTerm{nu_}, {}, true),
        Range(p.u, nu_));
  }
  if (contact_width_ == 0) return;
  // Force sources: the point's own variables or the knots' interpolation.
  std::vector<std::pair<int, double>> sources;
  if (p.contact >= 0) {
    sources.push_back({p.contact, 1.0});
  } else {
    sources.push_back({points_[ids.front()].contact, 1.0 - tau});
    sources.push_back({points_[ids.back()].contact, tau});
  }
  const int ne = static_cast<int>(enabled_.size());
  const bool slip = options_.contact.slip;
  const int width = slip ? 3 : 2;
  for (int e = 0; e < ne; ++e) {
    const int c = enabled_[e];
    const std::vector<int>& chain =
        mb->chain_coordinates(mb->contacts()[c].body);
    const int m = static_cast<int>(chain.size());
    ContactForceTerm term{
        mb,
        c,
        slip,
        force_scale_,
        {},
        {},
        ChainKinematicsSupported(*mb, mb->contacts()[c].body)};
    std::vector<int> term_vars, rows;
    for (int k : chain) {
      rows.push_back(row + k);
      if (mb->coordinate_translates_root(k)) continue;
      term.coordinates.push_back(k);
      term_vars.push_back(p.x + k);
    }
    const int r_term = static_cast<int>(term.coordinates.size());
    for (const auto& [first, weight] : sources) {
      term.weights.push_back(weight);
      for (int j = 0; j < width; ++j) term_vars.push_back(first + j * ne + e);
    }
    nlp_.AddConstraintTerm(
        rows,
        Wrap("contact_force", static_cast<int>(term_vars.size()), m, term,
             Range(0, r_term)),
        term_vars);
  }
}

void Transcription::SettleAccelerations(Eigen::VectorXd* z) const {
  if (dynamics_rows_.empty() || na_ == 0) return;
  const int m = nlp_.num_constraints();
  std::vector<int> owner(m, -1);
  for (size_t i = 0; i < dynamics_rows_.size(); ++i) {
    for (int r = 0; r < na_; ++r) {
      owner[dynamics_rows_[i].first_row + r] = static_cast<int>(i);
    }
  }
  Eigen::VectorXd residual(m);
  nlp_.Constraints(z->data(), residual.data());
  const std::vector<int>& rows = nlp_.jacobian_rows();
  const std::vector<int>& cols = nlp_.jacobian_cols();
  std::vector<double> values(rows.size());
  nlp_.JacobianValues(z->data(), values.data());
  std::vector<Eigen::MatrixXd> d_rows_d_a(dynamics_rows_.size(),
                                          Eigen::MatrixXd::Zero(na_, na_));
  for (size_t k = 0; k < rows.size(); ++k) {
    const int i = owner[rows[k]];
    if (i < 0) continue;
    const DynamicsRows& block = dynamics_rows_[i];
    const int col = cols[k] - block.a;
    if (col < 0 || col >= na_) continue;
    d_rows_d_a[i](rows[k] - block.first_row, col) += values[k];
  }
  for (size_t i = 0; i < dynamics_rows_.size(); ++i) {
    const DynamicsRows& block = dynamics_rows_[i];
    // The rows are equalities: lower = upper (zero).
    const Eigen::VectorXd r =
        residual.segment(block.first_row, na_) -
        nlp_.constraint_lower().segment(block.first_row, na_);
    if (!r.allFinite()) continue;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(d_rows_d_a[i]);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd step = lu.solve(r);
    if (step.allFinite()) z->segment(block.a, na_) -= step;
  }
  *z = z->cwiseMax(nlp_.variable_lower()).cwiseMin(nlp_.variable_upper());
}

}  // namespace workbench
