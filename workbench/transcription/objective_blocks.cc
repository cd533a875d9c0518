#include <algorithm>
#include <cmath>

#include "workbench/transcription/block_terms.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
using transcription_internal::Append;
using transcription_internal::Range;
using transcription_internal::SegmentLength;
using transcription_internal::Wrap;

namespace {

// Integrand of the objective at one point, times its weight:
//   weight * (w_u |u|^2 + sum_e w_lambda w_e s^2 (forces_e^2)) [* T].
struct PointEffortFunctor {
  int nu;
  std::vector<double> force_weights;  // per contact variable (0 for gamma)
  double control_weight;
  double weight;
  int t_local;  // -1: fixed horizon
  // Phase durations instead of T: weight * sum_j c_j T_pj (local inputs
  // from phase_local, coefficients phase_coefficients).
  int phase_local = -1;
  std::vector<double> phase_coefficients;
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
    if (phase_local >= 0) {
      T time = FromDouble<T>(0.0);
      for (size_t j = 0; j < phase_coefficients.size(); ++j) {
        time += FromDouble<T>(phase_coefficients[j]) * z[phase_local + j];
      }
      sum *= time;
    }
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

}  // namespace

void Transcription::AddObjective() {
  const ObjectiveOptions& obj = options_.objective;
  const int ne = static_cast<int>(enabled_.size());
  // Weight of each contact variable in |lambda|^2 (N^2): w_lambda w_e s^2.
  std::vector<double> force_weights(contact_width_, 0.0);
  const int force_vars = options_.contact.slip ? 3 : 2;
  for (int e = 0; e < ne; ++e) {
    const int c = enabled_[e];
    double we = 1.0;
    // One weight per contact point (checked up front).
    if (!obj.contact_weights.empty()) we = obj.contact_weights[c];
    for (int k = 0; k < force_vars; ++k) {
      force_weights[k * ne + e] =
          obj.force_weight * we * force_scale_ * force_scale_;
    }
  }
  // With phase durations, each point's quadrature weight per phase
  // duration: sum over its segments of w_i (f1 - f0) / (b_{p+1} - b_p).
  std::vector<Eigen::VectorXd> phase_weights(points_.size());
  for (size_t s = 0; s < segment_points_.size() && !phase_vars_.empty(); ++s) {
    const TimeScale scale = TimeScaleOf(mesh_[s], mesh_[s + 1]);
    const int phase = static_cast<int>(
        std::find(phase_vars_.begin(), phase_vars_.end(), scale.var) -
        phase_vars_.begin());
    const std::vector<double> w = scheme_->QuadratureWeights(degrees_[s]);
    const std::vector<int>& ids = segment_points_[s];
    for (size_t i = 0; i < ids.size(); ++i) {
      Eigen::VectorXd& row = phase_weights[ids[i]];
      if (row.size() == 0) row = Eigen::VectorXd::Zero(phase_vars_.size());
      row[phase] += w[i] * scale.fraction;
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
    if (obj.integral && !phase_vars_.empty() && pt.quadrature > 0.0) {
      f.weight = 1.0;
      f.phase_local = static_cast<int>(vars.size());
      Append(&vars, phase_vars_);
      f.phase_coefficients.assign(
          phase_weights[p].data(),
          phase_weights[p].data() + phase_weights[p].size());
    } else if (obj.integral && duration_var_ >= 0) {
      f.t_local = static_cast<int>(vars.size());
      vars.push_back(duration_var_);
    } else if (obj.integral) {
      f.weight *= options_.duration;
    }
    const int inputs = static_cast<int>(vars.size());
    // A sum of squares: separable and quadratic unless a free horizon or
    // phase durations multiply it.
    const bool fixed_horizon = f.t_local < 0 && f.phase_local < 0;
    nlp_.AddObjectiveTerm(
        Wrap("effort", inputs, 1, f, {}, false, fixed_horizon, fixed_horizon),
        vars, 1.0, "effort");
  }
  if (obj.control_rate_weight > 0.0 && nu_ > 0) {
    for (size_t p = 0; p + 1 < points_.size(); ++p) {
      // The two copies of a phase boundary knot: controls may jump there.
      if (points_[p + 1].side == BoundarySide::kAfter) continue;
      std::vector<int> vars = Range(points_[p].u, nu_);
      Append(&vars, Range(points_[p + 1].u, nu_));
      ControlRateFunctor f;
      f.nu = nu_;
      f.weight = obj.control_rate_weight;
      const TimeScale scale =
          TimeScaleOf(points_[p].fraction, points_[p + 1].fraction);
      f.dt.fixed = scale.fixed;
      f.dt.fraction = scale.fraction;
      if (scale.var >= 0) {
        f.dt.t_local = static_cast<int>(vars.size());
        vars.push_back(scale.var);
      }
      const int inputs = static_cast<int>(vars.size());
      // Quadratic at a fixed horizon (dt constant).
      const bool fixed_horizon = scale.var < 0;
      nlp_.AddObjectiveTerm(
          Wrap("control_rate", inputs, 1, f, {}, false, false, fixed_horizon),
          vars, 1.0, "control_rate");
    }
  }
  if (obj.final_state_weight > 0.0) {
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
      nlp_.AddObjectiveTerm(
          Wrap("final_state", inputs, 1, f, {}, false, true, true), vars, 1.0,
          "final_state");
    }
  }
}

}  // namespace workbench
