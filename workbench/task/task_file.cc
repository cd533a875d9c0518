#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <system_error>
#include <tuple>
#include <utility>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"
#include "workbench/common/name_table.h"
#include "workbench/common/toml_reader.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/model/double_integrator.h"
#include "workbench/model/model_file.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/task.h"
#include "workbench/task/task_file_parser.h"

// Task files: the top level, horizon, mesh, contact, objective and the
// state boxes (format: workbench/task/task_file_parser.h).

namespace workbench {
namespace task_file {

namespace fs = std::filesystem;

TaskSpec TaskFileParser::Parse() {
  const toml::table root = ParseDocument();
  TaskSpec spec;
  spec.source = source();
  CheckKeys(root, "", 1,
            {"name", "description", "model", "horizon", "mesh", "contact",
             "objective", "initial", "final", "bounds", "controls", "guess",
             "ipopt", "refine", "perturbation"});
  spec.name = RequireString(root, "name", "", 1, "the task name");
  if (const toml::node* n = root.get("description")) {
    spec.description = String(*n, "description", "a description");
  }
  spec.model_name = RequireString(
      root, "model", "", 1,
      "a shipped model name, a model file path or a built-in model name");
  spec.model = ResolveModel(*root.get("model"), spec.model_name);
  model_ = spec.model.get();
  state_names_ = model_->StateNames();
  state_units_ = model_->StateUnits();

  TranscriptionOptions& tr = spec.transcription;
  ParseHorizon(root, &tr);
  const toml::table* mesh = Section(root, "mesh");
  ParseMesh(mesh, &spec);
  ParseContact(Section(root, "contact"), &spec);
  // Before anything allocates by the knot count.
  const toml::node* knots = mesh != nullptr ? mesh->get("knots") : nullptr;
  CheckTaskFitsInMemory(spec, source(), knots != nullptr ? LineOf(*knots) : 0,
                        "mesh.knots");
  ParseObjective(Section(root, "objective"), &tr.objective);
  spec.initial = ParseBox(Section(root, "initial"), "initial");
  spec.final = ParseBox(Section(root, "final"), "final");
  tr.initial_lower = spec.initial.lower;
  tr.initial_upper = spec.initial.upper;
  tr.final_lower = spec.final.lower;
  tr.final_upper = spec.final.upper;
  ParseBounds(Section(root, "bounds"), spec, &tr);
  ParseControls(Section(root, "controls"), &tr);
  ParseGuess(Section(root, "guess"), &spec.guess);
  ParseIpopt(Section(root, "ipopt"), &spec.ipopt);
  ParseRefine(Section(root, "refine"), spec.homotopy, &spec.refine);
  ParsePerturbations(root, &tr.perturbations);
  return spec;
}

const toml::table& TaskFileParser::Table(const toml::node& node,
                                         const std::string& key,
                                         const std::string& what) const {
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    Fail(LineOf(node), key,
         "expected an inline table " + what + ", got " + TypeName(node));
  }
  return *table;
}

// The index of the string at `node` in `choices`.
int TaskFileParser::Choice(const toml::node& node, const std::string& key,
                           const std::vector<std::string>& choices) const {
  const std::string value = String(node, key, "one of: " + JoinOrNone(choices));
  for (size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == value) return static_cast<int>(i);
  }
  Fail(
      LineOf(node), key,
      "unknown value '" + value + "', expected one of: " + JoinOrNone(choices));
}

double TaskFileParser::NonNegative(const toml::node& node,
                                   const std::string& key,
                                   const std::string& unit) const {
  const double value = Real(node, key, {unit});
  if (value < 0.0) {
    Fail(LineOf(node), key,
         "expected a non-negative number (" + unit + "), got " +
             FormatValue(value));
  }
  return value;
}

double TaskFileParser::Positive(const toml::node& node, const std::string& key,
                                const std::string& unit) const {
  const double value = Real(node, key, {unit});
  if (!(value > 0.0)) {
    Fail(
        LineOf(node), key,
        "expected a positive number (" + unit + "), got " + FormatValue(value));
  }
  return value;
}

int64_t TaskFileParser::Integer(const toml::node& node, const std::string& key,
                                int64_t lowest, int64_t highest,
                                const std::string& what) const {
  const auto* i = node.as_integer();
  const std::string range =
      std::to_string(lowest) + ".." + std::to_string(highest);
  if (i == nullptr) {
    Fail(LineOf(node), key,
         "expected an integer in " + range + " (" + what + "), got " +
             TypeName(node));
  }
  if (i->get() < lowest || i->get() > highest) {
    Fail(LineOf(node), key,
         "expected an integer in " + range + " (" + what + "), got " +
             std::to_string(i->get()));
  }
  return i->get();
}

// A path from the task file: tried from the task file's directory, then
// as given (the working directory).
std::string TaskFileParser::RelativeToTask(const std::string& path) const {
  const fs::path p(path);
  std::error_code error;
  if (p.is_relative() && !directory_.empty()) {
    const fs::path candidate = directory_ / p;
    if (fs::is_regular_file(candidate, error)) {
      return candidate.lexically_normal().string();
    }
  }
  return path;
}

std::shared_ptr<const DynamicsModel> TaskFileParser::ResolveModel(
    const toml::node& node, const std::string& value) {
  if (auto builtin = FindBuiltinModel(value)) return builtin;
  std::string path = RelativeToTask(value);
  std::error_code error;
  if (path == value) {
    try {
      path = ResolveShippedFile("models", value, ".toml");
    } catch (const InputError&) {
      Fail(LineOf(node), "model",
           "unknown model '" + value + "', expected a shipped model (" +
               JoinOrNone(ShippedModelNames()) +
               "), a model file path (from the task file's directory or "
               "the working directory) or a built-in model (" +
               JoinOrNone(BuiltinModelNames()) + ")");
    }
  }
  if (!fs::is_regular_file(path, error)) {
    Fail(LineOf(node), "model",
         "expected a model file, got '" + path + "' (not a regular file)");
  }
  // Errors inside the model file name that file and its line.
  return std::make_shared<const MultibodyDynamics>(LoadModel(path));
}

void TaskFileParser::ParseHorizon(const toml::table& root,
                                  TranscriptionOptions* tr) const {
  const toml::table* table = Section(root, "horizon");
  if (table == nullptr) {
    Fail(1, "horizon.duration",
         "missing required key, expected a [horizon] table with a duration "
         "in s");
  }
  const int line = LineOf(*table);
  CheckKeys(*table, "horizon", line, {"duration", "free", "min", "max"});
  const toml::node* duration = table->get("duration");
  if (duration == nullptr) {
    Fail(line, "horizon.duration",
         "missing required key, expected a duration in s > 0");
  }
  tr->duration = Positive(*duration, "horizon.duration", "s");
  if (const toml::node* n = table->get("free")) {
    tr->free_final_time = Bool(*n, "horizon.free");
  }
  const toml::node* min = table->get("min");
  const toml::node* max = table->get("max");
  if (tr->free_final_time && min == nullptr) {
    Fail(line, "horizon.min",
         "missing required key for free = true, expected a minimum "
         "duration in s > 0");
  }
  if (tr->free_final_time && max == nullptr) {
    Fail(line, "horizon.max",
         "missing required key for free = true, expected a maximum "
         "duration in s > 0");
  }
  if (min != nullptr) {
    tr->min_duration = Positive(*min, "horizon.min", "s");
    if (tr->min_duration > tr->duration) {
      Fail(LineOf(*min), "horizon.min",
           "expected min <= duration = " + FormatValue(tr->duration) +
               " s, got " + FormatValue(tr->min_duration) + " s");
    }
  }
  if (max != nullptr) {
    tr->max_duration = Positive(*max, "horizon.max", "s");
    if (tr->max_duration < tr->duration) {
      Fail(LineOf(*max), "horizon.max",
           "expected max >= duration = " + FormatValue(tr->duration) +
               " s, got " + FormatValue(tr->max_duration) + " s");
    }
  }
}

void TaskFileParser::ParseMesh(const toml::table* table, TaskSpec* spec) const {
  TranscriptionOptions& tr = spec->transcription;
  if (table != nullptr) {
    const int line = LineOf(*table);
    CheckKeys(*table, "mesh", line, {"knots", "scheme", "degree", "form"});
    if (const toml::node* n = table->get("knots")) {
      const std::string what = "knots per solve, >= 2";
      spec->knots.clear();
      if (const toml::array* array = n->as_array()) {
        if (array->empty()) {
          Fail(LineOf(*n), "mesh.knots",
               "expected a non-empty array of integers >= 2");
        }
        for (size_t i = 0; i < array->size(); ++i) {
          spec->knots.push_back(static_cast<int>(
              Integer((*array)[i], "mesh.knots[" + std::to_string(i) + "]", 2,
                      kMaxKnots, what)));
        }
      } else {
        spec->knots.push_back(
            static_cast<int>(Integer(*n, "mesh.knots", 2, kMaxKnots, what)));
      }
    }
    if (const toml::node* n = table->get("scheme")) {
      tr.scheme = String(*n, "mesh.scheme", "a collocation scheme name");
      if (FindScheme(tr.scheme) == nullptr) {
        Fail(LineOf(*n), "mesh.scheme",
             "unknown scheme '" + tr.scheme +
                 "', expected one of: " + JoinOrNone(SchemeNames()));
      }
    }
    if (const toml::node* n = table->get("degree")) {
      tr.degree =
          static_cast<int>(Integer(*n, "mesh.degree", 1, 9, "Radau degree"));
      const auto scheme = FindScheme(tr.scheme);
      if (scheme != nullptr && scheme->max_degree() > 1 &&
          (tr.degree < scheme->min_degree() ||
           tr.degree > scheme->max_degree())) {
        Fail(LineOf(*n), "mesh.degree",
             "expected a degree in " + std::to_string(scheme->min_degree()) +
                 ".." + std::to_string(scheme->max_degree()) + " for scheme '" +
                 tr.scheme + "', got " + std::to_string(tr.degree));
      }
    }
    if (const toml::node* n = table->get("form")) {
      tr.form = Choice(*n, "mesh.form", DynamicsFormNames());
    }
  }
  if (FindScheme(tr.scheme) == nullptr) {
    Fail(table != nullptr ? LineOf(*table) : 1, "mesh.scheme",
         "unknown default scheme '" + tr.scheme +
             "', expected one of: " + JoinOrNone(SchemeNames()));
  }
  tr.knots = spec->knots.front();
}

std::vector<std::string> TaskFileParser::ContactNames() const {
  std::vector<std::string> names;
  if (const MultibodyModel* mb = model_->multibody()) {
    for (const auto& c : mb->contacts()) names.push_back(c.name);
  }
  return names;
}

// Index of contact `name` in the model, or an error at `line`.
int TaskFileParser::ContactIndex(const std::string& name, int line,
                                 const std::string& key) const {
  const std::vector<std::string> names = ContactNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    Fail(line, key,
         "unknown contact '" + name + "' of model '" + model_->name() +
             "', expected one of: " + JoinOrNone(names));
  }
  return static_cast<int>(it - names.begin());
}

void TaskFileParser::ParseContact(const toml::table* table,
                                  TaskSpec* spec) const {
  if (table == nullptr) return;
  ContactOptions& contact = spec->transcription.contact;
  CheckKeys(*table, "contact", LineOf(*table),
            {"strategy", "homotopy", "tolerance", "slip", "at", "gap_shift",
             "disabled", "force_scale"});
  if (const toml::node* n = table->get("strategy")) {
    contact.strategy = ContactStrategyNames()[Choice(*n, "contact.strategy",
                                                     ContactStrategyNames())];
  }
  if (const toml::node* n = table->get("homotopy")) {
    const toml::array* array = n->as_array();
    if (array == nullptr || array->empty()) {
      Fail(LineOf(*n), "contact.homotopy",
           std::string("expected a non-empty array of positive numbers "
                       "(relaxation epsilons or penalty weights), got ") +
               (array == nullptr ? TypeName(*n) : "an empty array"));
    }
    for (size_t i = 0; i < array->size(); ++i) {
      spec->homotopy.push_back(
          Positive((*array)[i], "contact.homotopy[" + std::to_string(i) + "]",
                   "epsilon or rho"));
    }
    // The first step is the setting of a single solve.
    contact.homotopy_value = spec->homotopy.front();
  }
  if (const toml::node* n = table->get("tolerance")) {
    contact.complementarity_tolerance =
        Positive(*n, "contact.tolerance", "a product bound");
  }
  if (const toml::node* n = table->get("slip")) {
    contact.slip = Bool(*n, "contact.slip");
  }
  if (const toml::node* n = table->get("at")) {
    contact.at_collocation_points =
        Choice(*n, "contact.at", {"collocation_points", "knots"}) == 0;
  }
  if (const toml::node* n = table->get("gap_shift")) {
    contact.gap_shift = Bool(*n, "contact.gap_shift");
  }
  if (const toml::node* n = table->get("disabled")) {
    const toml::array* array = n->as_array();
    if (array == nullptr) {
      Fail(LineOf(*n), "contact.disabled",
           std::string("expected an array of contact names, got ") +
               TypeName(*n));
    }
    for (size_t i = 0; i < array->size(); ++i) {
      const std::string key = "contact.disabled[" + std::to_string(i) + "]";
      const toml::node& element = (*array)[i];
      const std::string name = String(element, key, "a contact name");
      ContactIndex(name, LineOf(element), key);
      if (std::find(contact.disabled.begin(), contact.disabled.end(), name) !=
          contact.disabled.end()) {
        Fail(LineOf(element), key,
             "duplicate contact '" + name + "', expected each name once");
      }
      contact.disabled.push_back(name);
    }
  }
  if (const toml::node* n = table->get("force_scale")) {
    contact.force_scale = NonNegative(*n, "contact.force_scale", "N");
  }
}

void TaskFileParser::ParseObjective(const toml::table* table,
                                    ObjectiveOptions* objective) const {
  if (table == nullptr) return;
  const int line = LineOf(*table);
  CheckKeys(*table, "objective", line,
            {"control_weight", "force_weight", "form", "contact_weights",
             "control_rate_weight", "final_state_weight", "final_state"});
  if (const toml::node* n = table->get("control_weight")) {
    objective->control_weight =
        NonNegative(*n, "objective.control_weight", "per (N m)^2");
  }
  if (const toml::node* n = table->get("force_weight")) {
    objective->force_weight =
        NonNegative(*n, "objective.force_weight", "per N^2");
  }
  if (const toml::node* n = table->get("form")) {
    objective->integral =
        Choice(*n, "objective.form", {"integral", "sum"}) == 0;
  }
  if (const toml::node* n = table->get("contact_weights")) {
    const toml::table& weights =
        Table(*n, "objective.contact_weights", "{ CONTACT = weight, ... }");
    objective->contact_weights.assign(model_->contact_count(), 1.0);
    for (auto&& [name, value] : weights) {
      const std::string key =
          "objective.contact_weights." + std::string(name.str());
      const int index =
          ContactIndex(std::string(name.str()), KeyLine(name, value), key);
      objective->contact_weights[index] =
          NonNegative(value, key, "multiplier of w_lambda");
    }
  }
  if (const toml::node* n = table->get("control_rate_weight")) {
    objective->control_rate_weight =
        NonNegative(*n, "objective.control_rate_weight", "w_du");
  }
  const toml::node* weight = table->get("final_state_weight");
  if (weight != nullptr) {
    objective->final_state_weight =
        NonNegative(*weight, "objective.final_state_weight", "w_f");
  }
  if (const toml::node* n = table->get("final_state")) {
    const toml::table& targets = Table(*n, "objective.final_state",
                                       "{ NAME = value, \"v.NAME\" = ... }");
    objective->final_state_target =
        Eigen::VectorXd::Constant(model_->state_size(), kNaN);
    ForEachStateEntry(
        targets, "objective.final_state",
        [&](int index, const toml::node& value, const std::string& key, int) {
          objective->final_state_target[index] =
              Real(value, key, StateQuantity(index, false));
        });
  }
  if (objective->final_state_weight > 0.0 &&
      (objective->final_state_target.size() == 0 ||
       objective->final_state_target.array().isNaN().all())) {
    Fail(LineOf(*weight), "objective.final_state_weight",
         "expected a final_state target for a positive weight, got none");
  }
}

Quantity TaskFileParser::StateQuantity(int index, bool infinite) const {
  const size_t i = static_cast<size_t>(index);
  return {i < state_units_.size() ? std::string_view(state_units_[i])
                                  : std::string_view("unit"),
          true, infinite};
}

// Coordinate names for messages: the state names without "q.".
std::string TaskFileParser::CoordinateList() const {
  std::vector<std::string> names;
  for (const std::string& s : state_names_) {
    if (s.rfind("q.", 0) == 0) {
      names.push_back(s.substr(2));
    } else if (s.rfind("v.", 0) != 0) {
      names.push_back(s);
    }
  }
  return JoinOrNone(names);
}

// The state index of `name`: "q.NAME" and "v.NAME" as such, a bare
// "NAME" as the position "q.NAME" (or, for first-order models, the state
// entry NAME itself); -1 when unknown.
int TaskFileParser::StateEntry(const std::string& name) const {
  auto find = [&](const std::string& n) {
    const auto it = std::find(state_names_.begin(), state_names_.end(), n);
    return it == state_names_.end()
               ? -1
               : static_cast<int>(it - state_names_.begin());
  };
  if (name.rfind("q.", 0) == 0 || name.rfind("v.", 0) == 0) {
    return find(name);
  }
  const int position = find("q." + name);
  return position >= 0 ? position : find(name);
}

void TaskFileParser::UnknownEntry(int line, const std::string& key,
                                  const std::string& name) const {
  Fail(line, key,
       "unknown state entry '" + name + "' of model '" + model_->name() +
           "', expected NAME (a position) or v.NAME (a velocity) with "
           "NAME one of: " +
           CoordinateList());
}

StateBox TaskFileParser::ParseBox(const toml::table* table,
                                  const std::string& section) {
  const int n = model_->state_size();
  BoxDraft draft;
  draft.box.lower = Eigen::VectorXd::Constant(n, -kInfinity);
  draft.box.upper = Eigen::VectorXd::Constant(n, kInfinity);
  draft.box.nominal = Eigen::VectorXd::Zero(n);
  if (table == nullptr) return draft.box;
  draft.origin.assign(n, Origin{LineOf(*table), section});
  CheckKeys(*table, section, LineOf(*table),
            {"pose", "q", "v", "free", "lower", "upper"});
  ParseBoxPose(*table, section, &draft);
  ParseBoxValues(*table, section, &draft);
  ParseBoxFree(*table, section, &draft);
  ParseBoxSides(*table, section, &draft);
  FinishBox(&draft);
  return draft.box;
}

void TaskFileParser::ParseBoxPose(const toml::table& table,
                                  const std::string& section,
                                  BoxDraft* draft) const {
  if (const toml::node* node = table.get("pose")) {
    const std::string key = section + ".pose";
    const std::string name = String(*node, key, "a pose name of the model");
    const MultibodyModel* mb = model_->multibody();
    const MultibodyModel::Pose* pose =
        mb != nullptr ? mb->FindPose(name) : nullptr;
    if (pose == nullptr) {
      std::vector<std::string> names;
      if (mb != nullptr) {
        for (const auto& p : mb->poses()) names.push_back(p.name);
      }
      Fail(LineOf(*node), key,
           "unknown pose '" + name + "' of model '" + model_->name() +
               "', expected one of: " + JoinOrNone(names));
    }
    const int dof = mb->dof();
    for (int i = 0; i < dof; ++i) {
      draft->Fix(i, pose->q[i], LineOf(*node), key);
      draft->Fix(dof + i, pose->qd[i], LineOf(*node), key);
    }
  }
}

void TaskFileParser::ParseBoxValues(const toml::table& table,
                                    const std::string& section,
                                    BoxDraft* draft) const {
  for (const char* part : {"q", "v"}) {
    const toml::node* node = table.get(part);
    if (node == nullptr) continue;
    const std::string path = section + "." + part;
    const bool velocity = part[0] == 'v';
    const toml::table& values =
        Table(*node, path,
              velocity ? "{ COORDINATE = velocity, ... }"
                       : "{ COORDINATE = position, ... }");
    for (auto&& [name, value] : values) {
      const std::string coordinate(name.str());
      const std::string key = path + "." + coordinate;
      const int line = KeyLine(name, value);
      const int index = StateEntry(std::string(part) + "." + coordinate);
      if (index < 0) {
        Fail(line, key,
             "unknown coordinate '" + coordinate + "' of model '" +
                 model_->name() + "', expected one of: " + CoordinateList());
      }
      draft->Fix(index, Real(value, key, StateQuantity(index, false)), line,
                 key);
    }
  }
}

void TaskFileParser::ParseBoxFree(const toml::table& table,
                                  const std::string& section,
                                  BoxDraft* draft) const {
  const int n = model_->state_size();
  if (const toml::node* node = table.get("free")) {
    const std::string path = section + ".free";
    const toml::array* array = node->as_array();
    if (array == nullptr) {
      Fail(LineOf(*node), path,
           std::string("expected an array of state entries (\"NAME\", "
                       "\"v.NAME\", \"q\" or \"v\"), got ") +
               TypeName(*node));
    }
    for (size_t k = 0; k < array->size(); ++k) {
      const std::string key = path + "[" + std::to_string(k) + "]";
      const toml::node& element = (*array)[k];
      const std::string name = String(element, key, "NAME, v.NAME, q or v");
      std::vector<int> indices;
      if (name == "q" || name == "v") {
        for (int i = 0; i < n; ++i) {
          if (state_names_[i].rfind(name + ".", 0) == 0) indices.push_back(i);
        }
      } else if (const int index = StateEntry(name); index >= 0) {
        indices.push_back(index);
      }
      if (indices.empty()) UnknownEntry(LineOf(element), key, name);
      for (int i : indices) {
        draft->box.lower[i] = -kInfinity;
        draft->box.upper[i] = kInfinity;
        draft->origin[i] = {LineOf(element), key};
      }
    }
  }
}

void TaskFileParser::ParseBoxSides(const toml::table& table,
                                   const std::string& section,
                                   BoxDraft* draft) const {
  for (const char* side : {"lower", "upper"}) {
    const toml::node* node = table.get(side);
    if (node == nullptr) continue;
    const bool lower = side[0] == 'l';
    const std::string path = section + "." + side;
    const toml::table& bounds =
        Table(*node, path, "{ NAME = bound, \"v.NAME\" = bound, ... }");
    ForEachStateEntry(
        bounds, path,
        [&](int i, const toml::node& value, const std::string& key, int line) {
          const double bound = Real(value, key, StateQuantity(i, true));
          if (lower ? bound == kInfinity : bound == -kInfinity) {
            Fail(line, key,
                 std::string("expected a ") +
                     (lower ? "lower bound below inf"
                            : "upper bound above -inf") +
                     ", got " + FormatValue(bound));
          }
          (lower ? draft->box.lower : draft->box.upper)[i] = bound;
          draft->origin[i] = {line, key};
        });
  }
}

void TaskFileParser::FinishBox(BoxDraft* draft) const {
  const int n = model_->state_size();
  const Eigen::VectorXd model_lower = model_->StateLower();
  const Eigen::VectorXd model_upper = model_->StateUpper();
  for (int i = 0; i < n; ++i) {
    const std::string unit(StateQuantity(i, true).unit);
    if (draft->box.lower[i] > draft->box.upper[i]) {
      Fail(draft->origin[i].line, draft->origin[i].key,
           "expected lower <= upper for '" + state_names_[i] + "', got lower " +
               FormatValue(draft->box.lower[i]) + " > upper " +
               FormatValue(draft->box.upper[i]) + " " + unit);
    }
    const double lo = std::max(draft->box.lower[i], model_lower[i]);
    const double hi = std::min(draft->box.upper[i], model_upper[i]);
    if (lo > hi) {
      const std::string got = draft->box.lower[i] == draft->box.upper[i]
                                  ? FormatValue(draft->box.lower[i])
                                  : "[" + FormatValue(draft->box.lower[i]) +
                                        ", " +
                                        FormatValue(draft->box.upper[i]) + "]";
      Fail(draft->origin[i].line, draft->origin[i].key,
           "expected a value within the model's limits [" +
               FormatValue(model_lower[i]) + ", " +
               FormatValue(model_upper[i]) + "] " + unit + " of '" +
               state_names_[i] + "', got " + got);
    }
    draft->box.nominal[i] = std::clamp(
        draft->box.nominal[i], draft->box.lower[i], draft->box.upper[i]);
  }
}

}  // namespace task_file

const NameTable<DynamicsForm>& DynamicsFormNames() {
  static const NameTable<DynamicsForm> names(
      {{DynamicsForm::kExplicit, "explicit"},
       {DynamicsForm::kImplicit, "implicit"}});
  return names;
}

const NameTable<GuessMethod>& GuessMethodNames() {
  static const NameTable<GuessMethod> names(
      {{GuessMethod::kLinear, "linear"},
       {GuessMethod::kHold, "hold"},
       {GuessMethod::kFile, "file"},
       {GuessMethod::kPhysics, "physics"}});
  return names;
}

const NameTable<PhysicsGuessOptions::Controller>& GuessControllerNames() {
  using Controller = PhysicsGuessOptions::Controller;
  static const NameTable<Controller> names(
      {{Controller::kPassive, "passive"}, {Controller::kPd, "pd"}});
  return names;
}

bool IsHomotopyValue(const std::vector<double>& homotopy, double value) {
  return std::find(homotopy.begin(), homotopy.end(), value) != homotopy.end();
}

TaskSpec ParseTask(std::string_view text, const std::string& source_name) {
  task_file::TaskFileParser parser(text, source_name);
  return parser.Parse();
}

TaskSpec LoadTask(const std::string& name_or_path) {
  const std::string path = ResolveShippedFile("tasks", name_or_path, ".toml");
  return ParseTask(toml_reader::ReadDocumentFile(path, "task file"), path);
}

std::vector<std::string> ShippedTaskNames() {
  return ShippedFileNames("tasks", ".toml");
}

std::shared_ptr<const DynamicsModel> FindBuiltinModel(const std::string& name) {
  if (name == "double_integrator") return MakeDoubleIntegrator();
  return nullptr;
}

}  // namespace workbench
