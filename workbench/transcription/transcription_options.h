#ifndef WORKBENCH_TRANSCRIPTION_TRANSCRIPTION_OPTIONS_H_
#define WORKBENCH_TRANSCRIPTION_TRANSCRIPTION_OPTIONS_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "workbench/contact/contact_schedule.h"

namespace workbench {

// How the dynamics are imposed at each collocation point, with the
// accelerations a as NLP variables in both cases:
//   explicit: a - M(q)^-1 (B u + J^T lambda - C qd - g) = 0 (thesis eq. 3.3.2)
//   implicit: M(q) a + C qd + g - B u - J^T lambda = 0 (no M^-1)
enum class DynamicsForm { kExplicit, kImplicit };

// Complementarity 0 <= a _|_ b >= 0 (thesis §3.2.2) is imposed by a
// contact strategy chosen by name (contact/contact_strategy.h: strict,
// relaxed, penalty, elastic), with one homotopy value whose meaning the
// strategy gives (relaxed: epsilon; penalty and elastic: a weight rho).
struct ContactOptions {
  std::string strategy = "strict";  // a registered ContactStrategy name
  // The strategy's homotopy value; none selects its DefaultValue().
  std::optional<double> homotopy_value;
  // Largest product (NLP units: m or m/s times body weights) a strategy
  // with a variable relaxation (elastic) must reach before its homotopy may
  // stop early: the relaxed schedule's usual last epsilon.
  double complementarity_tolerance = 1e-6;
  // The closing NLP of a strategy with an elastic slack (elastic,
  // scheduled_elastic): the slack fixed at complementarity_tolerance, so
  // every relaxed row holds at the target and the objective is the task's
  // own (the relaxed NLP at epsilon = tol), where a larger weight rho would
  // leave Ipopt's scaled objective a pure feasibility problem.
  bool close_slack = false;
  // Slipping contacts (eqs. 4.3.1i-k with gamma); false keeps sticking
  // contacts only (§6.4): lambda_par free in the cone, slip velocity zero
  // while the normal force acts.
  bool slip = true;
  // Complementarity at every point carrying contact forces (collocation
  // points, Patel et al. 2019) or only at knots, interior forces then being
  // the linear interpolation of the knot forces.
  bool at_collocation_points = true;
  // Thesis eq. 4.3.1g: the force at a point is complementary to the gap at
  // the next point (one step of force before impact), plus 4.3.1h at the
  // final knot. False pairs force and gap at the same point (Posa et al.).
  bool gap_shift = true;
  // Contact points switched off by name.
  std::vector<std::string> disabled;
  // Newtons per unit of a contact-force variable; 0 selects the model's
  // weight m g (forces in body weights, for conditioning).
  double force_scale = 0.0;
  // The phases and modes the "scheduled" strategy imposes instead of the
  // complementarity pairs (contact/contact_schedule.h); empty for every
  // other strategy.
  ContactSchedule schedule;
};

struct ObjectiveOptions {
  // Thesis eq. 4.3.1a: w_u u^T u + w_lambda lambda^T lambda, either as the
  // plain sum over knots (as the thesis) or as the time integral with the
  // scheme's quadrature (mesh-independent; the default).
  double control_weight = 1.0;  // w_u, per (N m)^2
  double force_weight = 1.0;    // w_lambda, per N^2
  bool integral = true;
  // Multiplier of w_lambda per contact point (empty = all 1).
  std::vector<double> contact_weights;
  // Control-rate regularization w_du sum ((u_{i+1} - u_i) / dt)^2 dt.
  double control_rate_weight = 0.0;
  // Final-state cost w_f |x_N - x_target|^2 (entries with NaN target skip).
  double final_state_weight = 0.0;
  Eigen::VectorXd final_state_target;
};

// An external force on a body point over a time window, not a contact
// force (thesis §6.2.5.2).
struct Perturbation {
  std::string body;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // m, body frame
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  // N, world frame
  double start = 0.0;                               // s
  double end = 0.0;                                 // s
};

class DynamicsModel;
class CollocationScheme;

struct TranscriptionOptions {
  std::string scheme = "trapezoidal";
  DynamicsForm form = DynamicsForm::kExplicit;
  double duration = 1.0;  // s, the horizon T (initial value if free)
  bool free_final_time = false;
  double min_duration = 0.0;  // s, bounds of a free T
  double max_duration = 0.0;
  // Knot times as fractions of T, increasing from 0 to 1 (non-uniform
  // meshes allowed); empty means `knots` uniform knots.
  std::vector<double> mesh;
  int knots = 10;
  // Degree of each segment (Radau); empty means `degree` everywhere.
  std::vector<int> degrees;
  int degree = 3;
  ContactOptions contact;
  ObjectiveOptions objective;
  // Boxes on the first and last state (size state_size, +-inf = free).
  Eigen::VectorXd initial_lower, initial_upper;
  Eigen::VectorXd final_lower, final_upper;
  // Overrides of the model's state and control bounds (empty = model's).
  Eigen::VectorXd state_lower, state_upper;
  Eigen::VectorXd control_lower, control_upper;
  std::vector<Perturbation> perturbations;

  // Checks every option against the model up front, Ceres-style: false,
  // with "key: what was expected" in `why`, for an unknown scheme or
  // strategy, a second-order scheme on a first-order model, a bad horizon,
  // mesh or degree list, boxes of the wrong size, unknown disabled contacts
  // or pushed bodies, contact weights or a final-state target of the wrong
  // size. Transcription's constructor throws InputError for the same.
  bool IsValid(const DynamicsModel& model, std::string* why) const;
};

// The first problem FindOptionsProblem finds: the option's key and what
// was expected.
struct OptionsProblem {
  std::string key;
  std::string message;
};
std::optional<OptionsProblem> FindOptionsProblem(
    const TranscriptionOptions& options, const DynamicsModel& model);

// Knot fractions of the options (`mesh`, or `knots` uniform ones) and the
// degree of each segment (`degrees`, or `degree` where the scheme has
// degrees, else 1).
std::vector<double> EffectiveMesh(const TranscriptionOptions& options);
std::vector<int> EffectiveDegrees(const TranscriptionOptions& options,
                                  const CollocationScheme& scheme);

}  // namespace workbench

#endif  // WORKBENCH_TRANSCRIPTION_TRANSCRIPTION_OPTIONS_H_
