#include "workbench/transcription/transcription.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "workbench/common/input_error.h"
#include "workbench/contact/contact_constraints.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/transcription/block_terms.h"

namespace workbench {
using transcription_internal::Append;
using transcription_internal::kOptions;
using transcription_internal::LinearCombinationFunctor;
using transcription_internal::Range;
using transcription_internal::Wrap;

namespace {

// sum_p T_p - T (T fixed, or the last input).
struct PhaseSum {
  int phases;
  bool free;
  double fixed;
  template <typename T>
  void operator()(const T* z, T* out) const {
    T sum = FromDouble<T>(-fixed);
    for (int p = 0; p < phases; ++p) sum += z[p];
    if (free) sum -= z[phases];
    out[0] = sum;
  }
};

// mu Lambda_perp -+ Lambda_par >= 0 (so Lambda_perp >= 0); the second row
// (first) is 0 for a point sliding forward (backward) after the impact.
struct ImpulseCone {
  double mu;
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = FromDouble<T>(mu) * z[0] - z[1];
    out[1] = FromDouble<T>(mu) * z[0] + z[1];
  }
};
}  // namespace

Transcription::Transcription(std::shared_ptr<const DynamicsModel> model,
                             const TranscriptionOptions& options)
    : model_(std::move(model)), options_(options) {
  if (const std::optional<OptionsProblem> problem =
          FindOptionsProblem(options_, *model_)) {
    ThrowInputError(kOptions, 0, problem->key, problem->message);
  }
  scheme_ = FindScheme(options_.scheme);
  strategy_ = FindContactStrategy(options_.contact.strategy);
  nx_ = model_->state_size();
  nq_ = model_->position_size();
  nu_ = model_->control_size();
  na_ = nq_ > 0 ? nq_ : nx_;
  if (options_.form == DynamicsForm::kImplicit &&
      model_->multibody() == nullptr) {
    // A functor model has no inverse dynamics: its implicit form is xdot - f.
    options_.form = DynamicsForm::kExplicit;
  }
  mesh_ = EffectiveMesh(options_);
  degrees_ = EffectiveDegrees(options_, *scheme_);
  // Contacts.
  if (const MultibodyModel* mb = model_->multibody()) {
    const std::set<std::string> disabled(options_.contact.disabled.begin(),
                                         options_.contact.disabled.end());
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
    if (s > 0 && IsInteriorBoundary(options_.contact.schedule, f0)) {
      // The later phase starts at a copy of the knot.
      points_[ids[0]].side = BoundarySide::kBefore;
      ids[0] = add_point(f0, true, true, pts.front().collocated, true);
      points_[ids[0]].side = BoundarySide::kAfter;
    }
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
  AddPhaseDurations();
}

std::vector<int> Transcription::ScheduleColumns() const {
  const ContactSchedule& schedule = options_.contact.schedule;
  const MultibodyModel* mb = model_->multibody();
  std::vector<int> columns(enabled_.size(), -1);
  for (size_t e = 0; e < enabled_.size() && mb != nullptr; ++e) {
    const auto at =
        std::find(schedule.contacts.begin(), schedule.contacts.end(),
                  mb->contacts()[enabled_[e]].name);
    if (at != schedule.contacts.end()) {
      columns[e] = static_cast<int>(at - schedule.contacts.begin());
    }
  }
  return columns;
}

void Transcription::AddBoundaryKnotRows(int after) {
  const PointLayout& pa = points_[after];
  const PointLayout& pb = points_[after - 1];
  const ContactSchedule& schedule = options_.contact.schedule;
  // At an impact knot, every point in contact after it takes an impulse.
  std::vector<int> touching;
  std::vector<ScheduledMode> touching_modes;  // their modes after the impact
  if (IsImpactKnot(schedule, pa.fraction)) {
    const std::vector<int> columns = ScheduleColumns();
    for (size_t e = 0; e < enabled_.size(); ++e) {
      if (columns[e] < 0) continue;
      const ScheduledMode mode =
          ModeAtFraction(schedule, columns[e], pa.fraction,
                         BoundarySide::kAfter)
              .mode;
      if (mode != ScheduledMode::kFlight) {
        touching.push_back(enabled_[e]);
        touching_modes.push_back(mode);
      }
    }
  }
  // x(after) - x(before) = 0, or only q with an impact.
  const int continuous = touching.empty() ? nx_ : nq_;
  std::vector<int> vars = Range(pb.x, continuous);
  Append(&vars, Range(pa.x, continuous));
  LinearCombinationFunctor difference;
  difference.terms = {{0, 0, -1.0}, {continuous, 0, 1.0}};
  difference.width = continuous;
  const int row =
      nlp_.AddConstraint(Wrap("phase_continuity", 2 * continuous, continuous,
                              difference, {}, true),
                         vars, Eigen::VectorXd::Zero(continuous),
                         Eigen::VectorXd::Zero(continuous), "phase_continuity");
  TagRows(row, continuous, "phase_continuity", pa.fraction, 1.0);
  if (touching.empty()) return;
  // The impact map on [q, v+, v-, impulses]; impulses in the cone.
  const MultibodyModel* mb = model_->multibody();
  const int k = static_cast<int>(touching.size());
  Impact impact{after, touching, -1};
  impact.impulses = nlp_.AddVariables(2 * k, -kInfinity, kInfinity, 0.0);
  std::vector<int> map_vars = Range(pa.x, nq_);
  Append(&map_vars, Range(pa.x + nq_, nq_));
  Append(&map_vars, Range(pb.x + nq_, nq_));
  Append(&map_vars, Range(impact.impulses, 2 * k));
  const PlasticImpact map(mb, touching, force_scale_);
  const int map_row = nlp_.AddConstraint(
      Wrap("impact", map.input_size(), nq_, map, map.NonlinearInputs()),
      map_vars, Eigen::VectorXd::Zero(nq_), Eigen::VectorXd::Zero(nq_),
      "impact");
  TagRows(map_row, nq_, "impact", pa.fraction, 1.0);

  for (int c = 0; c < k; ++c) {
    // A point that slides on after the impact slid through it: its impulse
    // on the cone's edge opposing the slip (Coulomb's law for impulses).
    Eigen::VectorXd upper = Eigen::VectorXd::Constant(2, kInfinity);
    if (touching_modes[c] == ScheduledMode::kSlidingForward) upper[1] = 0.0;
    if (touching_modes[c] == ScheduledMode::kSlidingBackward) upper[0] = 0.0;
    nlp_.AddConstraint(
        Wrap("impulse_cone", 2, 2, ImpulseCone{mb->friction()}, {}, true),
        Range(impact.impulses + 2 * c, 2), Eigen::VectorXd::Zero(2), upper,
        "impact");
  }
  impacts_.push_back(impact);
}

void Transcription::AddPhaseDurations() {
  for (size_t p = 1; p < points_.size(); ++p) {
    if (points_[p].side == BoundarySide::kAfter) {
      AddBoundaryKnotRows(static_cast<int>(p));
    }
  }
  const ContactSchedule& schedule = options_.contact.schedule;
  if (schedule.empty() || !schedule.free_durations) return;
  std::vector<int> vars;
  for (int p = 0; p < schedule.phases(); ++p) {
    const double nominal = options_.duration * (schedule.boundaries[p + 1] -
                                                schedule.boundaries[p]);
    phase_vars_.push_back(nlp_.AddVariables(1, kMinPhaseScale * nominal,
                                            kMaxPhaseScale * nominal, nominal));
    vars.push_back(phase_vars_.back());
  }
  // sum_p T_p - T = 0, T the horizon (fixed, or its variable).
  const int phases = schedule.phases();
  const bool free = duration_var_ >= 0;
  if (free) vars.push_back(duration_var_);
  const double fixed = free ? 0.0 : options_.duration;

  nlp_.AddConstraint(
      MakeNlpFunction("phase_durations", static_cast<int>(vars.size()), 1,
                      PhaseSum{phases, free, fixed}, {}, /*linear=*/true),
      vars, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1),
      "phase_durations");
}

Transcription::TimeScale Transcription::TimeScaleOf(double f0,
                                                    double f1) const {
  TimeScale scale;
  scale.fixed = options_.duration * (f1 - f0);
  if (!phase_vars_.empty()) {
    const ContactSchedule& schedule = options_.contact.schedule;
    const int p = PhaseAtFraction(schedule, 0.5 * (f0 + f1));
    scale.var = phase_vars_[p];
    scale.fraction =
        (f1 - f0) / (schedule.boundaries[p + 1] - schedule.boundaries[p]);
  } else if (duration_var_ >= 0) {
    scale.var = duration_var_;
    scale.fraction = f1 - f0;
  }
  return scale;
}

double Transcription::TimeAt(const Eigen::VectorXd& z, double fraction) const {
  if (phase_vars_.empty()) return fraction * Duration(z);
  const ContactSchedule& schedule = options_.contact.schedule;
  const int p = PhaseAtFraction(schedule, fraction);
  double start = 0.0;
  for (int q = 0; q < p; ++q) start += z[phase_vars_[q]];
  const double b0 = schedule.boundaries[p], b1 = schedule.boundaries[p + 1];
  return start + z[phase_vars_[p]] * (fraction - b0) / (b1 - b0);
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

double Transcription::Duration(const Eigen::VectorXd& z) const {
  return duration_var_ >= 0 ? z[duration_var_] : options_.duration;
}

Eigen::VectorXd Transcription::Pack(const CollocationTrajectory& trajectory,
                                    bool keep_slip_slack) const {
  const double t0 = trajectory.start_time();
  const double span = trajectory.end_time() - t0;
  return Pack(
      [&](double f) {
        TrajectorySample sample = trajectory.Evaluate(t0 + f * span);
        if (!keep_slip_slack) sample.gamma.resize(0);
        return sample;
      },
      span);
}

Eigen::VectorXd Transcription::Pack(const Sampler& sampler,
                                    double duration) const {
  Eigen::VectorXd z = nlp_.initial();
  if (duration_var_ >= 0) {
    z[duration_var_] =
        std::clamp(duration, options_.min_duration, options_.max_duration);
  }
  const ContactSchedule& schedule = options_.contact.schedule;
  for (size_t p = 0; p < phase_vars_.size(); ++p) {
    z[phase_vars_[p]] =
        duration * (schedule.boundaries[p + 1] - schedule.boundaries[p]);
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
          const double gamma = s.gamma.size() == nc ? s.gamma[c] : 0.0;
          z[p.contact + 3 * ne + e] = std::max(gamma, std::abs(slip[c]));
        } else {
          z[p.contact + ne + e] = tangent / force_scale_;
        }
      }
    }
  }
  // Keep the guess inside the variable bounds, and the strategy's shared
  // variables (an elastic bound) above its products.
  z = z.cwiseMax(nlp_.variable_lower()).cwiseMin(nlp_.variable_upper());
  strategy_->InitializeSharedVariables(strategy_variables_,
                                       strategy_->imposes_schedule()
                                           ? ContactRowViolation(z)
                                           : Complementarity(z).max_scaled,
                                       &z);
  return z;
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
    o.time = TimeAt(z, pt.fraction);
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
    const TimeScale scale = TimeScaleOf(mesh_[s], mesh_[s + 1]);
    const double h = scale.var >= 0 ? z[scale.var] * scale.fraction
                                    : duration * (mesh_[s + 1] - mesh_[s]);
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
  for (double f : mesh_) knot_times.push_back(TimeAt(z, f));
  return CollocationTrajectory(scheme_, knot_times, degrees_, segment_points_,
                               out, nq_);
}

}  // namespace workbench
