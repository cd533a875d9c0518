#include "workbench/transcription/transcription_options.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/multibody_model.h"

namespace workbench {
namespace {

std::optional<OptionsProblem> Problem(std::string key, std::string message) {
  return OptionsProblem{std::move(key), std::move(message)};
}

std::optional<OptionsProblem> MeshProblem(const TranscriptionOptions& o,
                                          const CollocationScheme& scheme) {
  if (o.mesh.empty() && o.knots < 2) {
    return Problem("knots", "expected at least 2 knots");
  }
  const std::vector<double> mesh = EffectiveMesh(o);
  if (mesh.size() < 2 || mesh.front() != 0.0 || mesh.back() != 1.0) {
    return Problem("mesh", "expected at least 2 knot fractions from 0 to 1");
  }
  for (size_t k = 1; k < mesh.size(); ++k) {
    if (!(mesh[k] > mesh[k - 1])) {
      return Problem("mesh", "expected increasing knot fractions");
    }
  }
  const std::vector<int> degrees = EffectiveDegrees(o, scheme);
  if (degrees.size() + 1 != mesh.size()) {
    return Problem("degrees", "expected one degree per segment");
  }
  for (int d : degrees) {
    if (d < scheme.min_degree() || d > scheme.max_degree()) {
      return Problem("degree", "degree " + std::to_string(d) + " outside " +
                                   std::to_string(scheme.min_degree()) + ".." +
                                   std::to_string(scheme.max_degree()) +
                                   " of scheme '" + scheme.name() + "'");
    }
  }
  return std::nullopt;
}

std::optional<OptionsProblem> BoxProblem(const TranscriptionOptions& o,
                                         int nx) {
  const std::pair<const Eigen::VectorXd*, const char*> boxes[] = {
      {&o.initial_lower, "initial.lower"},
      {&o.initial_upper, "initial.upper"},
      {&o.final_lower, "final.lower"},
      {&o.final_upper, "final.upper"}};
  for (const auto& [box, key] : boxes) {
    if (box->size() != 0 && box->size() != nx) {
      return Problem(key, "expected " + std::to_string(nx) + " entries");
    }
  }
  return std::nullopt;
}

std::optional<OptionsProblem> ContactProblem(const TranscriptionOptions& o,
                                             const MultibodyModel& mb) {
  for (const std::string& name : o.contact.disabled) {
    if (mb.FindContact(name) < 0) {
      return Problem("contact.disabled",
                     "unknown contact point '" + name + "'");
    }
  }
  for (const Perturbation& push : o.perturbations) {
    if (mb.FindBody(push.body) < 0) {
      return Problem("perturbation.body", "unknown body '" + push.body + "'");
    }
  }
  if (!o.objective.contact_weights.empty() &&
      static_cast<int>(o.objective.contact_weights.size()) !=
          mb.contact_count()) {
    return Problem("objective.contact_weights",
                   "expected one weight per contact point");
  }
  return std::nullopt;
}

// The scheduled strategy takes a schedule of every enabled contact point,
// with slip (its sliding modes), forces at every point with a state (the
// modes constrain them there) and the gap at the force's own point.
std::optional<OptionsProblem> ScheduleOptionsProblem(
    const TranscriptionOptions& o, const MultibodyModel* mb) {
  const ContactOptions& c = o.contact;
  const ContactStrategy* strategy = FindContactStrategy(c.strategy);
  const bool scheduled = strategy != nullptr && strategy->imposes_schedule();
  if (!scheduled) {
    if (c.schedule.empty()) return std::nullopt;
    return Problem("contact.schedule",
                   "a contact schedule is imposed by the '" +
                       std::string(kScheduledStrategyName) + "' and '" +
                       kScheduledElasticStrategyName +
                       "' strategies only, not '" + c.strategy + "'");
  }
  if (c.schedule.empty()) {
    return Problem("contact.schedule",
                   "the scheduled strategy needs a contact schedule (from a "
                   "solved result: workbench refine --polish)");
  }
  if (auto why = ScheduleProblem(c.schedule, EffectiveMesh(o))) {
    return Problem("contact.schedule", *why);
  }
  if (!c.slip || !c.at_collocation_points || c.gap_shift) {
    return Problem("contact.schedule",
                   "the scheduled strategy expects slip = true, forces at "
                   "collocation points and gap_shift = false");
  }
  if (mb == nullptr) return std::nullopt;
  const std::set<std::string> disabled(c.disabled.begin(), c.disabled.end());
  for (int k = 0; k < mb->contact_count(); ++k) {
    const std::string& name = mb->contacts()[k].name;
    if (disabled.count(name)) continue;
    if (std::find(c.schedule.contacts.begin(), c.schedule.contacts.end(),
                  name) == c.schedule.contacts.end()) {
      return Problem("contact.schedule",
                     "no modes for contact point '" + name + "'");
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<double> EffectiveMesh(const TranscriptionOptions& options) {
  if (!options.mesh.empty()) return options.mesh;
  std::vector<double> mesh;
  for (int k = 0; k < options.knots; ++k) {
    mesh.push_back(static_cast<double>(k) / (options.knots - 1));
  }
  return mesh;
}

std::vector<int> EffectiveDegrees(const TranscriptionOptions& options,
                                  const CollocationScheme& scheme) {
  if (!options.degrees.empty()) return options.degrees;
  const int segments = static_cast<int>(EffectiveMesh(options).size()) - 1;
  const int d = scheme.max_degree() > 1 ? options.degree : 1;
  return std::vector<int>(std::max(segments, 0), d);
}

std::optional<OptionsProblem> FindOptionsProblem(const TranscriptionOptions& o,
                                                 const DynamicsModel& model) {
  const std::shared_ptr<const CollocationScheme> scheme = FindScheme(o.scheme);
  if (scheme == nullptr) {
    std::string names;
    for (const std::string& n : SchemeNames()) {
      names += (names.empty() ? "" : ", ") + n;
    }
    return Problem("scheme", "unknown scheme '" + o.scheme +
                                 "', expected one of: " + names);
  }
  if (FindContactStrategy(o.contact.strategy) == nullptr) {
    return Problem("contact.strategy",
                   "unknown complementarity strategy '" + o.contact.strategy +
                       "', expected one of: " + ContactStrategyList());
  }
  if (!(o.contact.complementarity_tolerance > 0.0)) {
    return Problem("contact.tolerance", "expected a positive product bound");
  }
  if (scheme->second_order() && model.position_size() == 0) {
    return Problem("scheme", "scheme '" + scheme->name() +
                                 "' needs a second-order model x = (q, v)");
  }
  if (!(o.duration > 0.0) || !std::isfinite(o.duration)) {
    return Problem("duration", "expected a positive horizon in s");
  }
  if (o.free_final_time &&
      !(o.min_duration > 0.0 && o.min_duration <= o.duration &&
        o.duration <= o.max_duration)) {
    return Problem("free_final_time",
                   "expected 0 < min_duration <= duration <= max_duration");
  }
  if (auto problem = MeshProblem(o, *scheme)) return problem;
  if (auto problem = BoxProblem(o, model.state_size())) return problem;
  if (o.objective.final_state_weight > 0.0 &&
      o.objective.final_state_target.size() != model.state_size()) {
    return Problem(
        "objective.final_state_target",
        "expected " + std::to_string(model.state_size()) + " entries");
  }
  if (const MultibodyModel* mb = model.multibody()) {
    if (auto problem = ContactProblem(o, *mb)) return problem;
  }
  return ScheduleOptionsProblem(o, model.multibody());
}

bool TranscriptionOptions::IsValid(const DynamicsModel& model,
                                   std::string* why) const {
  const std::optional<OptionsProblem> problem =
      FindOptionsProblem(*this, model);
  if (problem.has_value() && why != nullptr) {
    *why = problem->key + ": " + problem->message;
  }
  return !problem.has_value();
}

}  // namespace workbench
