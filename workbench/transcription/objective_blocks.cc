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
    // A sum of squares: separable and quadratic unless the free horizon
    // multiplies it.
    const bool fixed_horizon = f.t_local < 0;
    nlp_.AddObjectiveTerm(
        Wrap("effort", inputs, 1, f, {}, false, fixed_horizon, fixed_horizon),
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
      // Quadratic at a fixed horizon (dt constant).
      const bool fixed_horizon = duration_var_ < 0;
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
