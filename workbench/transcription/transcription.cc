#include "workbench/transcription/transcription.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "workbench/common/input_error.h"
#include "workbench/contact/contact_constraints.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

constexpr const char* kOptions = "transcription";

// coef * h^hpow * z[var .. var + width) in a linear combination.
struct Term {
  int var;
  int hpow;
  double coef;
};

// Distinct variable blocks of a term list, in first-seen order.
std::vector<int> DistinctBlocks(const std::vector<Term>& terms) {
  std::vector<int> blocks;
  for (const Term& t : terms) {
    if (std::find(blocks.begin(), blocks.end(), t.var) == blocks.end()) {
      blocks.push_back(t.var);
    }
  }
  return blocks;
}

// Terms with their block replaced by the block's local offset.
struct LocalTerm {
  int offset;
  int hpow;
  double coef;
};

std::vector<LocalTerm> Localize(const std::vector<Term>& terms,
                                const std::vector<int>& blocks, int width,
                                int base) {
  std::vector<LocalTerm> local;
  for (const Term& t : terms) {
    const int b = static_cast<int>(
        std::find(blocks.begin(), blocks.end(), t.var) - blocks.begin());
    local.push_back({base + b * width, t.hpow, t.coef});
  }
  return local;
}

template <typename T>
T Power(const T& h, int p) {
  T result = FromDouble<T>(1.0);
  for (int i = 0; i < p; ++i) result *= h;
  return result;
}

// h of a segment: fixed (s), or the free horizon times the segment fraction.
struct SegmentLength {
  double fixed = 0.0;
  double fraction = 0.0;
  int t_local = -1;  // local input of T when free
  template <typename T>
  T Evaluate(const T* z) const {
    return t_local >= 0 ? z[t_local] * FromDouble<T>(fraction)
                        : FromDouble<T>(fixed);
  }
};

template <typename T>
void Accumulate(const std::vector<LocalTerm>& terms, const T* z, const T& h,
                int width, T* out) {
  for (const LocalTerm& t : terms) {
    const T scale = FromDouble<T>(t.coef) * Power(h, t.hpow);
    for (int r = 0; r < width; ++r) out[r] += scale * z[t.offset + r];
  }
}

// A scheme defect (or any linear combination) over blocks of `width` rows.
struct LinearCombinationFunctor {
  std::vector<LocalTerm> terms;
  int width;
  SegmentLength h;
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int r = 0; r < width; ++r) out[r] = FromDouble<T>(0.0);
    Accumulate(terms, z, h.Evaluate(z), width, out);
  }
};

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
};

// Integrand of the objective at one point, times its weight:
//   weight * (w_u |u|^2 + sum_e w_lambda w_e s^2 (forces_e^2)) [* T].
struct PointEffortFunctor {
  int nu;
  std::vector<double> force_weights;  // per contact variable (0 for gamma)
  double control_weight;
  double weight;
  int t_local;  // -1: fixed horizon
  template <typename T>
  void operator()(const T* z, T* out) const {
    T sum = FromDouble<T>(0.0);
    for (int i = 0; i < nu; ++i)
      sum += FromDouble<T>(control_weight) * z[i] * z[i];
    for (size_t i = 0; i < force_weights.size(); ++i) {
      if (force_weights[i] != 0.0) {
        sum += FromDouble<T>(force_weights[i]) * z[nu + i] * z[nu + i];
      }
    }
    sum *= FromDouble<T>(weight);
    if (t_local >= 0) sum *= z[t_local];
    out[0] = sum;
  }
};

// w |u_b - u_a|^2 / dt, dt = fraction * T (or fixed).
struct ControlRateFunctor {
  int nu;
  double weight;
  SegmentLength dt;
  template <typename T>
  void operator()(const T* z, T* out) const {
    T sum = FromDouble<T>(0.0);
    for (int i = 0; i < nu; ++i) {
      const T d = z[nu + i] - z[i];
      sum += d * d;
    }
    out[0] = FromDouble<T>(weight) * sum / dt.Evaluate(z);
  }
};

// w sum_i (x_i - target_i)^2 over the listed entries.
struct FinalStateFunctor {
  std::vector<double> target;
  double weight;
  template <typename T>
  void operator()(const T* z, T* out) const {
    T sum = FromDouble<T>(0.0);
    for (size_t i = 0; i < target.size(); ++i) {
      const T d = z[i] - FromDouble<T>(target[i]);
      sum += d * d;
    }
    out[0] = FromDouble<T>(weight) * sum;
  }
};

template <typename Functor>
std::shared_ptr<const NlpFunction> Wrap(const std::string& name, int inputs,
                                        int outputs, Functor f,
                                        std::vector<int> nonlinear = {},
                                        bool linear = false,
                                        bool separable = false) {
  return MakeNlpFunction(name, inputs, outputs, std::move(f),
                         std::move(nonlinear), linear, separable);
}

std::vector<int> Range(int first, int count) {
  std::vector<int> r(count);
  for (int i = 0; i < count; ++i) r[i] = first + i;
  return r;
}

void Append(std::vector<int>* to, const std::vector<int>& from) {
  to->insert(to->end(), from.begin(), from.end());
}

}  // namespace

Transcription::Transcription(std::shared_ptr<const DynamicsModel> model,
                             const TranscriptionOptions& options)
    : model_(std::move(model)), options_(options) {
  scheme_ = FindScheme(options_.scheme);
  if (scheme_ == nullptr) {
    std::string names;
    for (const std::string& n : SchemeNames())
      names += (names.empty() ? "" : ", ") + n;
    ThrowInputError(
        kOptions, 0, "scheme",
        "unknown scheme '" + options_.scheme + "', expected one of: " + names);
  }
  nx_ = model_->state_size();
  nq_ = model_->position_size();
  nu_ = model_->control_size();
  na_ = nq_ > 0 ? nq_ : nx_;
  if (scheme_->second_order() && nq_ == 0) {
    ThrowInputError(kOptions, 0, "scheme",
                    "scheme '" + scheme_->name() +
                        "' needs a second-order model x = (q, v)");
  }
  if (!(options_.duration > 0.0) || !std::isfinite(options_.duration)) {
    ThrowInputError(kOptions, 0, "duration",
                    "expected a positive horizon in s");
  }
  if (options_.free_final_time &&
      !(options_.min_duration > 0.0 &&
        options_.min_duration <= options_.duration &&
        options_.duration <= options_.max_duration)) {
    ThrowInputError(kOptions, 0, "free_final_time",
                    "expected 0 < min_duration <= duration <= max_duration");
  }
  if (options_.form == DynamicsForm::kImplicit &&
      model_->multibody() == nullptr) {
    // A functor model has no inverse dynamics: its implicit form is xdot - f.
    options_.form = DynamicsForm::kExplicit;
  }
  // Mesh.
  mesh_ = options_.mesh;
  if (mesh_.empty()) {
    if (options_.knots < 2) {
      ThrowInputError(kOptions, 0, "knots", "expected at least 2 knots");
    }
    for (int k = 0; k < options_.knots; ++k) {
      mesh_.push_back(static_cast<double>(k) / (options_.knots - 1));
    }
  }
  if (mesh_.size() < 2 || mesh_.front() != 0.0 || mesh_.back() != 1.0) {
    ThrowInputError(kOptions, 0, "mesh",
                    "expected at least 2 knot fractions from 0 to 1");
  }
  for (size_t k = 1; k < mesh_.size(); ++k) {
    if (!(mesh_[k] > mesh_[k - 1])) {
      ThrowInputError(kOptions, 0, "mesh",
                      "expected increasing knot fractions");
    }
  }
  const int segments = static_cast<int>(mesh_.size()) - 1;
  degrees_ = options_.degrees;
  if (degrees_.empty()) {
    const int d = scheme_->max_degree() > 1 ? options_.degree : 1;
    degrees_.assign(segments, d);
  }
  if (static_cast<int>(degrees_.size()) != segments) {
    ThrowInputError(kOptions, 0, "degrees", "expected one degree per segment");
  }
  for (int d : degrees_) {
    if (d < scheme_->min_degree() || d > scheme_->max_degree()) {
      ThrowInputError(kOptions, 0, "degree",
                      "degree " + std::to_string(d) + " outside " +
                          std::to_string(scheme_->min_degree()) + ".." +
                          std::to_string(scheme_->max_degree()) +
                          " of scheme '" + scheme_->name() + "'");
    }
  }
  // Contacts.
  if (const MultibodyModel* mb = model_->multibody()) {
    std::set<std::string> disabled(options_.contact.disabled.begin(),
                                   options_.contact.disabled.end());
    for (const std::string& name : disabled) {
      if (mb->FindContact(name) < 0) {
        ThrowInputError(kOptions, 0, "contact.disabled",
                        "unknown contact point '" + name + "'");
      }
    }
    for (int c = 0; c < mb->contact_count(); ++c) {
      if (!disabled.count(mb->contacts()[c].name)) enabled_.push_back(c);
    }
    force_scale_ = options_.contact.force_scale > 0.0
                       ? options_.contact.force_scale
                       : mb->total_mass() * std::max(mb->gravity(), 1.0);
  }
  const int ne = static_cast<int>(enabled_.size());
  contact_width_ = ne == 0 ? 0 : (options_.contact.slip ? 4 : 2) * ne;

  BuildPoints();
  ApplyBoundsAndBoxes();
  AddDynamics();
  AddDefects();
  AddContacts();
  AddObjective();
  nlp_.Finalize();
}

void Transcription::BuildPoints() {
  const int segments = static_cast<int>(degrees_.size());
  const bool interpolate_forces = !options_.contact.at_collocation_points;
  auto add_point = [&](double fraction, bool is_knot, bool has_state,
                       bool collocated, bool own_forces) {
    PointLayout p;
    p.fraction = fraction;
    p.is_knot = is_knot;
    p.collocated = collocated;
    if (has_state) p.x = nlp_.AddVariables(nx_, -kInfinity, kInfinity, 0.0);
    p.u = nlp_.AddVariables(nu_, -kInfinity, kInfinity, 0.0);
    if (own_forces && contact_width_ > 0) {
      p.contact = nlp_.AddVariables(contact_width_, 0.0, kInfinity, 0.0);
      if (!options_.contact.slip) {
        // lambda_par is free in sign; the cone bounds it.
        const int ne = static_cast<int>(enabled_.size());
        for (int e = 0; e < ne; ++e) {
          nlp_.SetBounds(p.contact + ne + e, -kInfinity, kInfinity);
        }
      }
    }
    if (collocated) p.a = nlp_.AddVariables(na_, -kInfinity, kInfinity, 0.0);
    points_.push_back(p);
    return static_cast<int>(points_.size()) - 1;
  };
  // Knot 0, then per segment its interior points and its end knot. Knot 0
  // is collocated if the first segment's scheme collocates at tau = 0.
  const std::vector<CollocationPoint> first = scheme_->Points(degrees_[0]);
  knot_points_.push_back(
      add_point(0.0, true, true, first.front().collocated, true));
  for (int s = 0; s < segments; ++s) {
    const std::vector<CollocationPoint> pts = scheme_->Points(degrees_[s]);
    const double f0 = mesh_[s], f1 = mesh_[s + 1];
    std::vector<int> ids = {knot_points_.back()};
    if (pts.front().collocated && points_[ids[0]].a < 0) {
      // A mixed mesh may need the shared knot collocated after the fact.
      points_[ids[0]].collocated = true;
      points_[ids[0]].a = nlp_.AddVariables(na_, -kInfinity, kInfinity, 0.0);
    }
    for (size_t i = 1; i + 1 < pts.size(); ++i) {
      const bool own_forces = pts[i].has_state && !interpolate_forces;
      ids.push_back(add_point(f0 + pts[i].tau * (f1 - f0), false,
                              pts[i].has_state, pts[i].collocated, own_forces));
    }
    knot_points_.push_back(
        add_point(f1, true, true, pts.back().collocated, true));
    ids.push_back(knot_points_.back());
    segment_points_.push_back(ids);
    // Quadrature weights (times T): integral over the segment.
    const std::vector<double> w = scheme_->QuadratureWeights(degrees_[s]);
    for (size_t i = 0; i < ids.size(); ++i) {
      points_[ids[i]].quadrature += w[i] * (f1 - f0);
    }
  }
  if (options_.free_final_time) {
    duration_var_ = nlp_.AddVariables(1, options_.min_duration,
                                      options_.max_duration, options_.duration);
  }
}

void Transcription::ApplyBoundsAndBoxes() {
  Eigen::VectorXd x_lower = options_.state_lower.size() == nx_
                                ? options_.state_lower
                                : model_->StateLower();
  Eigen::VectorXd x_upper = options_.state_upper.size() == nx_
                                ? options_.state_upper
                                : model_->StateUpper();
  const Eigen::VectorXd u_lower = options_.control_lower.size() == nu_
                                      ? options_.control_lower
                                      : model_->ControlLower();
  const Eigen::VectorXd u_upper = options_.control_upper.size() == nu_
                                      ? options_.control_upper
                                      : model_->ControlUpper();
  auto check_box = [&](const Eigen::VectorXd& box, const char* key) {
    if (box.size() != 0 && box.size() != nx_) {
      ThrowInputError(kOptions, 0, key,
                      "expected " + std::to_string(nx_) + " entries");
    }
  };
  check_box(options_.initial_lower, "initial.lower");
  check_box(options_.initial_upper, "initial.upper");
  check_box(options_.final_lower, "final.lower");
  check_box(options_.final_upper, "final.upper");
  const std::vector<std::string> names = model_->StateNames();
  for (size_t p = 0; p < points_.size(); ++p) {
    const PointLayout& pt = points_[p];
    for (int i = 0; i < nu_; ++i)
      nlp_.SetBounds(pt.u + i, u_lower[i], u_upper[i]);
    if (pt.x < 0) continue;
    const bool first = p == 0;
    const bool last = p + 1 == points_.size();
    for (int i = 0; i < nx_; ++i) {
      double lo = x_lower[i], hi = x_upper[i];
      const char* key = "state bounds";
      if (first && options_.initial_lower.size() == nx_) {
        lo = std::max(lo, options_.initial_lower[i]);
        hi = std::min(hi, options_.initial_upper[i]);
        key = "initial";
      }
      if (last && options_.final_lower.size() == nx_) {
        lo = std::max(lo, options_.final_lower[i]);
        hi = std::min(hi, options_.final_upper[i]);
        key = "final";
      }
      if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
        ThrowInputError(kOptions, 0, std::string(key) + "." + names[i],
                        "infeasible bounds [" + std::to_string(lo) + ", " +
                            std::to_string(hi) +
                            "] after intersecting with the model's limits");
      }
      nlp_.SetBounds(pt.x + i, lo, hi);
      nlp_.SetInitial(pt.x + i, std::clamp(0.0, lo, hi));
    }
  }
}

void Transcription::AddDynamics() {
  const MultibodyModel* mb = model_->multibody();
  for (size_t s = 0; s < segment_points_.size(); ++s) {
    const std::vector<int>& ids = segment_points_[s];
    const double f0 = mesh_[s], f1 = mesh_[s + 1];
    const std::vector<CollocationPoint> pts = scheme_->Points(degrees_[s]);
    for (size_t i = 0; i < ids.size(); ++i) {
      const PointLayout& p = points_[ids[i]];
      // Knots are shared: the dynamics of a knot belong to the segment that
      // starts there (or, for the last knot, to the last segment).
      if (!p.collocated) continue;
      if (p.is_knot && i + 1 == ids.size() && s + 1 < segment_points_.size()) {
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
      f.h.fixed = options_.duration * (f1 - f0);
      f.h.fraction = f1 - f0;
      if (uses_h && duration_var_ >= 0) {
        f.h.t_local = static_cast<int>(vars.size());
        nonlinear.push_back(f.h.t_local);
        vars.push_back(duration_var_);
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
        const int body = mb->FindBody(push.body);
        if (body < 0) {
          ThrowInputError(kOptions, 0, "perturbation.body",
                          "unknown body '" + push.body + "'");
        }
        if (t >= push.start && t <= push.end) {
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
  InverseDynamicsTerm body{mb, {}, {}};
  for (int k = 0; k < n; ++k) {
    if (!mb->coordinate_translates_root(k)) body.coordinates.push_back(k);
  }
  const int r = static_cast<int>(body.coordinates.size());
  const double t = p.fraction * options_.duration;
  for (const Perturbation& push : options_.perturbations) {
    const int b = mb->FindBody(push.body);
    if (b < 0) {
      ThrowInputError(kOptions, 0, "perturbation.body",
                      "unknown body '" + push.body + "'");
    }
    if (t >= push.start && t <= push.end) {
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
    ContactForceTerm term{mb, c, slip, force_scale_, {}, {}};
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

void Transcription::AddDefects() {
  for (size_t s = 0; s < segment_points_.size(); ++s) {
    const std::vector<int>& ids = segment_points_[s];
    const double fraction = mesh_[s + 1] - mesh_[s];
    // Expands point p's q (kind 0), v (1), x (2) or a (3) into terms,
    // substituting derived states.
    std::function<void(int, int, double, int, std::vector<Term>*)> expand =
        [&](int j, int kind, double coef, int hpow, std::vector<Term>* out) {
          const PointLayout& p = points_[ids[j]];
          if (kind == 3) {
            out->push_back({p.a, hpow, coef});
            return;
          }
          if (p.x >= 0) {
            const int offset = kind == 1 ? nq_ : 0;
            out->push_back({p.x + offset, hpow, coef});
            return;
          }
          const PointCombination c = scheme_->DerivedState(j, degrees_[s]);
          for (size_t i = 0; i < ids.size(); ++i) {
            const double val = i < c.value.size() ? c.value[i] : 0.0;
            const double der = i < c.derivative.size() ? c.derivative[i] : 0.0;
            if (val != 0.0) expand(i, kind, coef * val, hpow, out);
            if (der != 0.0) {
              // d/dt of q is v, of v (or x) is a.
              expand(i, kind == 0 ? 1 : 3, coef * der, hpow + 1, out);
            }
          }
        };
    const std::vector<DefectEquation> defects = scheme_->Defects(degrees_[s]);
    for (size_t eq = 0; eq < defects.size(); ++eq) {
      const DefectEquation& d = defects[eq];
      // Multiplier tracking: integral-form rows by equation, point-wise rows
      // at their point (any degree).
      std::string key = "defect.";
      double fraction_at = 0.5 * (mesh_[s] + mesh_[s + 1]), scale = 1.0;
      if (d.multiplier_scale == MultiplierScale::kCostate) {
        key += "span" + std::to_string(eq);
      } else {
        const int i = d.multiplier_point;
        const double w = scheme_->QuadratureWeights(degrees_[s])[i];
        key += "point";
        fraction_at = points_[ids[i]].fraction;
        scale = d.multiplier_scale == MultiplierScale::kPointWeight
                    ? w
                    : w * fraction;
      }
      // Rows: q rows and v rows for kState on a mechanical model.
      std::vector<std::pair<int, int>> row_kinds;  // (value kind, rate kind)
      if (nq_ == 0) {
        row_kinds = {{2, 3}};
      } else if (d.rows == DefectRows::kState) {
        row_kinds = {{0, 1}, {1, 3}};
      } else if (d.rows == DefectRows::kPosition) {
        row_kinds = {{0, 1}};
      } else {
        row_kinds = {{1, 3}};
      }
      for (const auto& [value_kind, rate_kind] : row_kinds) {
        std::vector<Term> terms;
        const PointCombination& c = d.combination;
        for (size_t i = 0; i < ids.size(); ++i) {
          if (i < c.value.size() && c.value[i] != 0.0) {
            expand(i, value_kind, c.value[i], 0, &terms);
          }
          if (i < c.derivative.size() && c.derivative[i] != 0.0) {
            expand(i, rate_kind, c.derivative[i], 1, &terms);
          }
          if (i < c.second.size() && c.second[i] != 0.0) {
            expand(i, 3, c.second[i], 2, &terms);
          }
        }
        const int width = nq_ > 0 ? nq_ : nx_;
        const std::vector<int> blocks = DistinctBlocks(terms);
        std::vector<int> vars;
        for (int b : blocks) Append(&vars, Range(b, width));
        LinearCombinationFunctor f;
        f.terms = Localize(terms, blocks, width, 0);
        f.width = width;
        f.h.fixed = options_.duration * fraction;
        f.h.fraction = fraction;
        std::vector<int> nonlinear;
        bool linear = true;
        if (duration_var_ >= 0) {
          f.h.t_local = static_cast<int>(vars.size());
          nonlinear.push_back(f.h.t_local);
          vars.push_back(duration_var_);
          linear = false;
        }
        const int inputs = static_cast<int>(vars.size());
        const int row = nlp_.AddConstraint(
            Wrap("defect", inputs, width, std::move(f), nonlinear, linear),
            vars, Eigen::VectorXd::Zero(width), Eigen::VectorXd::Zero(width),
            "defect");
        TagRows(row, width, key + "." + std::to_string(value_kind), fraction_at,
                scale);
      }
    }
  }
}

namespace {

// Adds one pair block: factors a_i >= 0 (sticking extras within
// +-epsilon) and either the products a_i b_i <= epsilon or, for the
// penalty strategy, their sum in the objective. Returns the block's first
// row and row count.
template <typename Pair>
std::pair<int, int> AddPairBlocks(SparseNlp* nlp, const ContactOptions& opt,
                                  const Pair& factors, const Pair& both,
                                  const Pair& sum, const std::vector<int>& vars,
                                  double epsilon, bool sticking_extras) {
  const int inputs = factors.input_size();
  const int outputs = factors.output_size();
  const int pairs = factors.pair_count();
  if (pairs > 0 && opt.strategy != ComplementarityStrategy::kPenalty) {
    // 0 <= a_i and a_i b_i <= epsilon in one block: the kinematics behind
    // a_i is evaluated once for values, Jacobian and Hessian.
    Eigen::VectorXd lo(outputs + pairs), hi(outputs + pairs);
    lo << Eigen::VectorXd::Zero(outputs),
        Eigen::VectorXd::Constant(pairs, -kInfinity);
    hi << Eigen::VectorXd::Constant(outputs, kInfinity),
        Eigen::VectorXd::Constant(pairs, epsilon);
    const int row =
        nlp->AddConstraint(Wrap("complementarity", inputs, outputs + pairs,
                                both, both.NonlinearInputs()),
                           vars, lo, hi, "complementarity");
    return {row, outputs + pairs};
  }
  Eigen::VectorXd lo = Eigen::VectorXd::Zero(outputs);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(outputs, kInfinity);
  if (sticking_extras) {
    lo[2] = -epsilon;  // -eps <= lambda_perp v_t <= eps
    hi[2] = epsilon;
  }
  const int row = nlp->AddConstraint(Wrap("contact_factors", inputs, outputs,
                                          factors, factors.NonlinearInputs()),
                                     vars, lo, hi, "contact");
  if (pairs > 0) {
    nlp->AddObjectiveTerm(
        Wrap("complementarity_penalty", inputs, 1, sum, sum.NonlinearInputs()),
        vars, opt.penalty_weight, "penalty");
  }
  return {row, outputs};
}

}  // namespace

void Transcription::AddContacts() {
  const MultibodyModel* mb = model_->multibody();
  if (mb == nullptr || enabled_.empty()) return;
  const int n = mb->dof();
  const int ne = static_cast<int>(enabled_.size());
  const ContactOptions& opt = options_.contact;
  const double epsilon =
      opt.strategy == ComplementarityStrategy::kRelaxed ? opt.relaxation : 0.0;
  // Points with a state, in time order, for the gap shift.
  std::vector<int> state_points;
  for (size_t p = 0; p < points_.size(); ++p) {
    if (points_[p].x >= 0) state_points.push_back(static_cast<int>(p));
  }
  std::vector<bool> gap_covered(points_.size(), false);
  for (size_t k = 0; k < state_points.size(); ++k) {
    const int p = state_points[k];
    const PointLayout& pt = points_[p];
    if (pt.contact < 0) continue;
    const bool shifted = opt.gap_shift && k + 1 < state_points.size();
    const int gap_point = shifted ? state_points[k + 1] : p;
    gap_covered[gap_point] = true;
    for (int e = 0; e < ne; ++e) {
      const int c = enabled_[e];
      const std::vector<int>& chain =
          mb->chain_coordinates(mb->contacts()[c].body);
      auto chain_vars = [&](int first) {
        std::vector<int> v;
        for (int i : chain) v.push_back(first + i);
        return v;
      };
      // Normal pair: phi(q') _|_ lambda_perp.
      std::vector<int> normal_vars = chain_vars(points_[gap_point].x);
      normal_vars.push_back(pt.contact + e);
      const auto [normal_row, normal_rows] =
          AddPairBlocks(&nlp_, opt, NormalPair(mb, c, PairOutput::kFactors),
                        NormalPair(mb, c, PairOutput::kFactorsAndProducts),
                        NormalPair(mb, c, PairOutput::kProductSum), normal_vars,
                        epsilon, false);
      TagRows(normal_row, normal_rows, "normal." + std::to_string(c),
              pt.fraction, PointScale(pt));
      contact_blocks_.push_back({normal_vars, c, true});
      // Friction pairs at (q, v).
      std::vector<int> friction_vars = chain_vars(pt.x);
      Append(&friction_vars, chain_vars(pt.x + n));
      const int per_contact = opt.slip ? 4 : 2;
      for (int j = 0; j < per_contact; ++j) {
        friction_vars.push_back(pt.contact + j * ne + e);
      }
      const auto [friction_row, friction_rows] = AddPairBlocks(
          &nlp_, opt, FrictionPairs(mb, c, opt.slip, PairOutput::kFactors),
          FrictionPairs(mb, c, opt.slip, PairOutput::kFactorsAndProducts),
          FrictionPairs(mb, c, opt.slip, PairOutput::kProductSum),
          friction_vars, epsilon, !opt.slip);
      TagRows(friction_row, friction_rows, "friction." + std::to_string(c),
              pt.fraction, PointScale(pt));
      contact_blocks_.push_back({friction_vars, c, false});
    }
  }
  // phi(q) >= 0 wherever no complementarity block covers the gap.
  for (int p : state_points) {
    if (gap_covered[p]) continue;
    const int row =
        nlp_.AddConstraint(Wrap("gap", n, ne, GapFunction(mb, enabled_)),
                           Range(points_[p].x, n), Eigen::VectorXd::Zero(ne),
                           Eigen::VectorXd::Constant(ne, kInfinity), "gap");
    TagRows(row, ne, "gap", points_[p].fraction, PointScale(points_[p]));
  }
}

void Transcription::AddObjective() {
  const ObjectiveOptions& obj = options_.objective;
  const int ne = static_cast<int>(enabled_.size());
  // Weight of each contact variable in |lambda|^2 (N^2): w_lambda w_e s^2.
  std::vector<double> force_weights(contact_width_, 0.0);
  const int force_vars = options_.contact.slip ? 3 : 2;
  for (int e = 0; e < ne; ++e) {
    const int c = enabled_[e];
    double we = 1.0;
    if (!obj.contact_weights.empty()) {
      if (static_cast<int>(obj.contact_weights.size()) !=
          model_->contact_count()) {
        ThrowInputError(kOptions, 0, "objective.contact_weights",
                        "expected one weight per contact point");
      }
      we = obj.contact_weights[c];
    }
    for (int k = 0; k < force_vars; ++k) {
      force_weights[k * ne + e] =
          obj.force_weight * we * force_scale_ * force_scale_;
    }
  }
  for (size_t p = 0; p < points_.size(); ++p) {
    const PointLayout& pt = points_[p];
    double weight = obj.integral ? PointScale(pt) : (pt.is_knot ? 1.0 : 0.0);
    std::vector<int> vars = Range(pt.u, nu_);
    PointEffortFunctor f;
    f.nu = nu_;
    f.control_weight = obj.control_weight;
    f.weight = weight;
    f.t_local = -1;
    if (pt.contact >= 0) {
      Append(&vars, Range(pt.contact, contact_width_));
      f.force_weights = force_weights;
    }
    if (obj.integral && duration_var_ >= 0) {
      f.t_local = static_cast<int>(vars.size());
      vars.push_back(duration_var_);
    } else if (obj.integral) {
      f.weight *= options_.duration;
    }
    const int inputs = static_cast<int>(vars.size());
    // A sum of squares: separable unless the free horizon multiplies it.
    const bool separable = f.t_local < 0;
    nlp_.AddObjectiveTerm(Wrap("effort", inputs, 1, f, {}, false, separable),
                          vars, 1.0, "effort");
  }
  if (obj.control_rate_weight > 0.0 && nu_ > 0) {
    for (size_t p = 0; p + 1 < points_.size(); ++p) {
      std::vector<int> vars = Range(points_[p].u, nu_);
      Append(&vars, Range(points_[p + 1].u, nu_));
      ControlRateFunctor f;
      f.nu = nu_;
      f.weight = obj.control_rate_weight;
      const double fraction = points_[p + 1].fraction - points_[p].fraction;
      f.dt.fixed = options_.duration * fraction;
      f.dt.fraction = fraction;
      if (duration_var_ >= 0) {
        f.dt.t_local = static_cast<int>(vars.size());
        vars.push_back(duration_var_);
      }
      const int inputs = static_cast<int>(vars.size());
      nlp_.AddObjectiveTerm(Wrap("control_rate", inputs, 1, f), vars, 1.0,
                            "control_rate");
    }
  }
  if (obj.final_state_weight > 0.0) {
    if (obj.final_state_target.size() != nx_) {
      ThrowInputError(kOptions, 0, "objective.final_state_target",
                      "expected " + std::to_string(nx_) + " entries");
    }
    FinalStateFunctor f;
    f.weight = obj.final_state_weight;
    std::vector<int> vars;
    for (int i = 0; i < nx_; ++i) {
      if (std::isnan(obj.final_state_target[i])) continue;
      vars.push_back(points_.back().x + i);
      f.target.push_back(obj.final_state_target[i]);
    }
    const int inputs = static_cast<int>(vars.size());
    if (inputs > 0) {
      nlp_.AddObjectiveTerm(Wrap("final_state", inputs, 1, f), vars, 1.0,
                            "final_state");
    }
  }
}

void Transcription::TagRows(int first_row, int count, std::string key,
                            double fraction, double scale) {
  row_tags_.push_back({first_row, count, std::move(key), fraction, scale});
}

double Transcription::PointScale(const PointLayout& point) const {
  if (point.quadrature > 0.0) return point.quadrature;
  // A point outside the quadrature (knot 0 of backward Euler / Radau) would
  // leave its u and lambda undetermined: a vanishing weight fixes them
  // without changing the optimum measurably.
  return 1e-6 / static_cast<double>(degrees_.size());
}

// Variables of point `index` by component block: x, u, contact and a, the
// first and last points apart (their bounds are the initial and final
// boxes). (key, (first variable, count)) per block.
std::vector<std::pair<std::string, std::pair<int, int>>>
Transcription::VariableBlocks(size_t index) const {
  const PointLayout& p = points_[index];
  const std::string where = index == 0                    ? "first."
                            : index + 1 == points_.size() ? "last."
                                                          : "";
  std::vector<std::pair<std::string, std::pair<int, int>>> blocks;
  if (p.x >= 0) blocks.push_back({where + "x", {p.x, nx_}});
  if (nu_ > 0) blocks.push_back({where + "u", {p.u, nu_}});
  if (p.contact >= 0) {
    blocks.push_back({where + "contact", {p.contact, contact_width_}});
  }
  if (p.a >= 0) blocks.push_back({where + "a", {p.a, na_}});
  return blocks;
}

MultiplierTracks Transcription::ExportMultipliers(
    const Multipliers& duals) const {
  const int n = nlp_.num_variables();
  if (duals.z_lower.size() != n || duals.z_upper.size() != n ||
      duals.constraints.size() != nlp_.num_constraints()) {
    throw std::invalid_argument(
        "Transcription::ExportMultipliers: multipliers of another NLP");
  }
  MultiplierTracks tracks;
  for (size_t i = 0; i < points_.size(); ++i) {
    const PointLayout& p = points_[i];
    const double scale = PointScale(p);
    for (const auto& [key, block] : VariableBlocks(i)) {
      const auto& [first, count] = block;
      Eigen::VectorXd density(2 * count);
      density << duals.z_lower.segment(first, count),
          duals.z_upper.segment(first, count);
      tracks.Add(key, p.fraction, density / scale);
    }
  }
  if (duration_var_ >= 0) {
    tracks.Add("duration", 0.0,
               Eigen::Vector2d(duals.z_lower[duration_var_],
                               duals.z_upper[duration_var_]));
  }
  for (const RowTag& tag : row_tags_) {
    tracks.Add("row." + tag.key, tag.fraction,
               duals.constraints.segment(tag.first_row, tag.count) / tag.scale);
  }
  tracks.Sort();
  return tracks;
}

Transcription::Multipliers Transcription::ImportMultipliers(
    const MultiplierTracks& tracks) const {
  const int n = nlp_.num_variables();
  Multipliers out{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n),
                  Eigen::VectorXd::Zero(nlp_.num_constraints())};
  for (size_t i = 0; i < points_.size(); ++i) {
    const PointLayout& p = points_[i];
    const double scale = PointScale(p);
    for (const auto& [key, block] : VariableBlocks(i)) {
      const auto& [first, count] = block;
      const Eigen::VectorXd z = scale * tracks.At(key, p.fraction, 2 * count);
      out.z_lower.segment(first, count) = z.head(count);
      out.z_upper.segment(first, count) = z.tail(count);
    }
  }
  if (duration_var_ >= 0) {
    const Eigen::VectorXd z = tracks.At("duration", 0.0, 2);
    out.z_lower[duration_var_] = z[0];
    out.z_upper[duration_var_] = z[1];
  }
  for (const RowTag& tag : row_tags_) {
    out.constraints.segment(tag.first_row, tag.count) =
        tag.scale * tracks.At("row." + tag.key, tag.fraction, tag.count);
  }
  return out;
}

Transcription::Multipliers Transcription::TransferMultipliers(
    const Transcription& from, const Multipliers& duals) const {
  return ImportMultipliers(from.ExportMultipliers(duals));
}

double Transcription::Duration(const Eigen::VectorXd& z) const {
  return duration_var_ >= 0 ? z[duration_var_] : options_.duration;
}

Eigen::VectorXd Transcription::Pack(
    const CollocationTrajectory& trajectory) const {
  const double t0 = trajectory.start_time();
  const double span = trajectory.end_time() - t0;
  return Pack([&](double f) { return trajectory.Evaluate(t0 + f * span); },
              span);
}

Eigen::VectorXd Transcription::Pack(const Sampler& sampler,
                                    double duration) const {
  Eigen::VectorXd z = nlp_.initial();
  if (duration_var_ >= 0) {
    z[duration_var_] =
        std::clamp(duration, options_.min_duration, options_.max_duration);
  }
  const MultibodyModel* mb = model_->multibody();
  const int ne = static_cast<int>(enabled_.size());
  for (const PointLayout& p : points_) {
    const TrajectorySample s = sampler(p.fraction);
    if (s.x.size() != nx_ || s.xdot.size() != nx_) {
      throw std::invalid_argument("Transcription::Pack: sample of wrong size");
    }
    if (p.x >= 0) z.segment(p.x, nx_) = s.x;
    if (nu_ > 0 && s.u.size() == nu_) z.segment(p.u, nu_) = s.u;
    if (p.a >= 0) z.segment(p.a, na_) = s.xdot.tail(na_);
    if (p.contact >= 0 && mb != nullptr) {
      const int nc = mb->contact_count();
      const Eigen::VectorXd slip =
          SlipVelocity<double>(*mb, s.x.head(nq_), s.x.tail(nq_));
      for (int e = 0; e < ne; ++e) {
        const int c = enabled_[e];
        const double normal = s.lambda.size() == 2 * nc ? s.lambda[c] : 0.0;
        const double tangent =
            s.lambda.size() == 2 * nc ? s.lambda[nc + c] : 0.0;
        z[p.contact + e] = std::max(normal, 0.0) / force_scale_;
        if (options_.contact.slip) {
          z[p.contact + ne + e] = std::max(tangent, 0.0) / force_scale_;
          z[p.contact + 2 * ne + e] = std::max(-tangent, 0.0) / force_scale_;
          z[p.contact + 3 * ne + e] = std::abs(slip[c]);
        } else {
          z[p.contact + ne + e] = tangent / force_scale_;
        }
      }
    }
  }
  // Keep the guess inside the variable bounds.
  return z.cwiseMax(nlp_.variable_lower()).cwiseMin(nlp_.variable_upper());
}

void Transcription::ProjectContacts(Eigen::VectorXd* z,
                                    double tolerance) const {
  const MultibodyModel* mb = model_->multibody();
  const ContactOptions& opt = options_.contact;
  if (mb == nullptr || enabled_.empty() || !opt.slip ||
      opt.strategy != ComplementarityStrategy::kRelaxed ||
      !(opt.relaxation > 0.0)) {
    return;
  }
  const double eps = opt.relaxation;
  const double mu = mb->friction();
  const int ne = static_cast<int>(enabled_.size());
  std::vector<int> state_points;
  for (size_t p = 0; p < points_.size(); ++p) {
    if (points_[p].x >= 0) state_points.push_back(static_cast<int>(p));
  }
  for (size_t k = 0; k < state_points.size(); ++k) {
    const PointLayout& pt = points_[state_points[k]];
    if (pt.contact < 0) continue;
    // The gap point as in AddContacts (gap shift: the next state point).
    const bool shifted = opt.gap_shift && k + 1 < state_points.size();
    const PointLayout& gap_point = shifted ? points_[state_points[k + 1]] : pt;
    const Eigen::VectorXd phi = Gap<double>(*mb, z->segment(gap_point.x, nq_));
    const Eigen::VectorXd slip = SlipVelocity<double>(
        *mb, z->segment(pt.x, nq_), z->segment(pt.x + nq_, nq_));
    for (int e = 0; e < ne; ++e) {
      const int c = enabled_[e];
      double& normal = (*z)[pt.contact + e];
      double& plus = (*z)[pt.contact + ne + e];
      double& minus = (*z)[pt.contact + 2 * ne + e];
      double& gamma = (*z)[pt.contact + 3 * ne + e];
      const double vt = slip[c];
      if (phi[c] > 0.0 && phi[c] * normal > eps + tolerance) {
        normal = 0.5 * eps / phi[c];
      }
      gamma = std::max(gamma, std::abs(vt));
      if ((gamma + vt) * plus > eps + tolerance) {
        plus = 0.5 * eps / (gamma + vt);
      }
      if ((gamma - vt) * minus > eps + tolerance) {
        minus = 0.5 * eps / (gamma - vt);
      }
      const double cone = mu * normal;
      if (plus + minus > cone + tolerance) {
        const double shrink = cone / (plus + minus);
        plus *= shrink;
        minus *= shrink;
      }
      if (gamma * (cone - plus - minus) > eps + tolerance) {
        // Slipping: the force against the slip at the Coulomb limit.
        double& against = vt > 0.0 ? minus : plus;
        const double other = vt > 0.0 ? plus : minus;
        against = std::max(0.0, cone - other - 0.5 * eps / gamma);
      }
    }
  }
  *z = z->cwiseMax(nlp_.variable_lower()).cwiseMin(nlp_.variable_upper());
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

CollocationTrajectory Transcription::Unpack(const Eigen::VectorXd& z) const {
  const double duration = Duration(z);
  const int nc = model_->contact_count();
  const int ne = static_cast<int>(enabled_.size());
  std::vector<TrajectoryPoint> out(points_.size());
  auto forces = [&](int contact_var, Eigen::VectorXd* lambda,
                    Eigen::VectorXd* gamma, double weight) {
    for (int e = 0; e < ne; ++e) {
      const int c = enabled_[e];
      (*lambda)[c] += weight * force_scale_ * z[contact_var + e];
      if (options_.contact.slip) {
        (*lambda)[nc + c] +=
            weight * force_scale_ *
            (z[contact_var + ne + e] - z[contact_var + 2 * ne + e]);
        (*gamma)[c] += weight * z[contact_var + 3 * ne + e];
      } else {
        (*lambda)[nc + c] += weight * force_scale_ * z[contact_var + ne + e];
      }
    }
  };
  // Own values first.
  for (size_t p = 0; p < points_.size(); ++p) {
    const PointLayout& pt = points_[p];
    TrajectoryPoint& o = out[p];
    o.time = pt.fraction * duration;
    o.is_knot = pt.is_knot;
    o.collocated = pt.collocated;
    o.u = z.segment(pt.u, nu_);
    o.lambda = Eigen::VectorXd::Zero(2 * nc);
    o.gamma = Eigen::VectorXd::Zero(nc);
    if (pt.x >= 0) o.x = z.segment(pt.x, nx_);
    if (pt.contact >= 0) forces(pt.contact, &o.lambda, &o.gamma, 1.0);
  }
  // Derived states and interpolated forces, then state derivatives.
  for (size_t s = 0; s < segment_points_.size(); ++s) {
    const std::vector<int>& ids = segment_points_[s];
    const double h = duration * (mesh_[s + 1] - mesh_[s]);
    const std::vector<CollocationPoint> pts = scheme_->Points(degrees_[s]);
    for (size_t i = 0; i < ids.size(); ++i) {
      const PointLayout& pt = points_[ids[i]];
      TrajectoryPoint& o = out[ids[i]];
      if (pt.contact < 0 && contact_width_ > 0) {
        forces(points_[ids.front()].contact, &o.lambda, &o.gamma,
               1.0 - pts[i].tau);
        forces(points_[ids.back()].contact, &o.lambda, &o.gamma, pts[i].tau);
      }
      if (pt.x >= 0) continue;
      const PointCombination c = scheme_->DerivedState(i, degrees_[s]);
      o.x = Eigen::VectorXd::Zero(nx_);
      for (size_t j = 0; j < ids.size(); ++j) {
        const PointLayout& pj = points_[ids[j]];
        const double val = j < c.value.size() ? c.value[j] : 0.0;
        const double der = j < c.derivative.size() ? c.derivative[j] : 0.0;
        if (val != 0.0) o.x += val * z.segment(pj.x, nx_);
        if (der == 0.0) continue;
        if (nq_ > 0) {
          o.x.head(nq_) += h * der * z.segment(pj.x + nq_, nq_);
          o.x.tail(nq_) += h * der * z.segment(pj.a, na_);
        } else {
          o.x += h * der * z.segment(pj.a, na_);
        }
      }
    }
  }
  for (size_t p = 0; p < points_.size(); ++p) {
    const PointLayout& pt = points_[p];
    TrajectoryPoint& o = out[p];
    if (pt.a >= 0) {
      o.xdot.resize(nx_);
      if (nq_ > 0) {
        o.xdot.head(nq_) = o.x.tail(nq_);
        o.xdot.tail(nq_) = z.segment(pt.a, na_);
      } else {
        o.xdot = z.segment(pt.a, na_);
      }
    } else {
      model_->StateDerivative(o.x, o.u, o.lambda, &o.xdot);
    }
  }
  std::vector<double> knot_times;
  for (double f : mesh_) knot_times.push_back(f * duration);
  return CollocationTrajectory(scheme_, knot_times, degrees_, segment_points_,
                               out, nq_);
}

}  // namespace workbench

namespace workbench {

Transcription::ComplementarityReport Transcription::Complementarity(
    const Eigen::VectorXd& z) const {
  ComplementarityReport report;
  const MultibodyModel* mb = model_->multibody();
  if (mb == nullptr) return report;
  const bool slip = options_.contact.slip;
  for (const ContactBlock& block : contact_blocks_) {
    Eigen::VectorXd zl(block.vars.size());
    for (size_t i = 0; i < block.vars.size(); ++i) zl[i] = z[block.vars[i]];
    Eigen::VectorXd out(3);
    if (block.normal) {
      NormalPair(mb, block.contact, PairOutput::kProducts)(zl.data(),
                                                           out.data());
      const double scaled = std::abs(out[0]);
      report.max_scaled = std::max(report.max_scaled, scaled);
      report.normal = std::max(report.normal, scaled * force_scale_);
      continue;
    }
    // Friction: the products (slip) or the sticking product (no slip).
    const FrictionPairs pairs(
        mb, block.contact, slip,
        slip ? PairOutput::kProducts : PairOutput::kFactors);
    pairs(zl.data(), out.data());
    for (int i = slip ? 0 : 2; i < 3; ++i) {
      const double scaled = std::abs(out[i]);
      report.max_scaled = std::max(report.max_scaled, scaled);
      report.friction = std::max(report.friction, scaled * force_scale_);
    }
  }
  return report;
}

}  // namespace workbench
