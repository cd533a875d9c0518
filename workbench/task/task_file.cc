// Task files: one trajectory-optimization problem written in TOML.
//
//   name = "gait"                    # required, non-empty
//   description = "one step"         # optional
//   model = "walker"                 # required: a shipped model name, a
//                                    #   model file path (relative paths are
//                                    #   tried from the task file's directory,
//                                    #   then the working directory) or a
//                                    #   built-in model ("double_integrator")
//
//   [horizon]                        # required
//   duration = 2.0                   # s, > 0 (the initial value if free)
//   free = false                     # free final time (thesis §6.2.2.2)
//   min = 1.0                        # s, > 0; min and max required if free,
//   max = 3.0                        #   min <= duration <= max
//
//   [mesh]
//   knots = [4, 49]                  # an integer or an array of integers
//                                    #   >= 2: the knot count of each solve,
//                                    #   warm-started in turn; default 20
//   scheme = "trapezoidal"           # a collocation scheme name
//   degree = 3                       # Radau degree, 1..9
//   form = "explicit"                # explicit | implicit dynamics
//
//   [contact]
//   strategy = "strict"              # strict | relaxed | penalty
//   homotopy = [1.0, 0.1, 0.01]      # relaxed: epsilons (units of a b);
//                                    #   penalty: weights rho; each > 0
//   slip = true                      # slipping contacts allowed
//   at = "collocation_points"        # collocation_points | knots
//   gap_shift = true                 # force paired with the next gap
//   disabled = ["head"]              # contact point names of the model
//   force_scale = 0.0                # N per force variable, >= 0;
//                                    #   0 = the model's weight m g
//
//   [objective]
//   control_weight = 10.0            # w_u, >= 0, per (N m)^2
//   force_weight = 1.0               # w_lambda, >= 0, per N^2
//   form = "integral"                # integral | sum
//   contact_weights = { head = 10.0 }  # multiplier of w_lambda per contact
//                                    #   name, >= 0; others 1
//   control_rate_weight = 0.0        # w_du, >= 0
//   final_state_weight = 0.0         # w_f, >= 0; > 0 needs final_state
//   final_state = { x = 2.0 }        # target per state entry (keys as in
//                                    #   lower below); others ignored
//
//   [initial]                        # the box on the first state x = (q, v)
//   pose = "standing"                # a model pose: fixes every q and v
//   q = { x = 0.0, theta = "pi/8" }  # fixes positions (m or rad)
//   v = { x = -1.0 }                 # fixes velocities (m/s or rad/s)
//   free = ["x", "v.theta"]          # frees entries: "NAME" a position,
//                                    #   "v.NAME" a velocity, "q" all
//                                    #   positions, "v" all velocities
//   lower = { y = 0.5 }              # one side of entries: "NAME" or
//   upper = { "v.x" = 2.0 }          #   "q.NAME" positions, "v.NAME" (or a
//                                    #   table v = {...}) velocities
//
//   [final]                          # the box on the last state, same keys
//
//   [bounds]                         # the state at every point (path
//   lower = { p = -1.0 }             #   bounds, within the model's limits):
//   upper = { p = "1/9", "v.p" = 2 } #   entries as in [initial] lower/upper;
//                                    #   inf allowed; others the model's
//
//   [controls]                       # the box on every control u
//   effort_scale = 2.0               # > 0, multiplies the model's effort
//                                    #   limits (actuator sizing studies)
//   lower = { hip_r = -150.0 }       # per actuated coordinate (N m or N),
//   upper = { hip_r = 150.0 }        #   after the scale; inf allowed
//
//   [guess]
//   method = "linear"                # linear | hold | file
//   noise = 0.01                     # standard deviation, >= 0
//   seed = 1                         # integer >= 0
//   file = "trajectory.csv"          # required for method = "file"; relative
//                                    #   to the task file's directory, then
//                                    #   the working directory
//   # method = "physics" (workbench/guess/physics_guess.h): simulate on a
//   # compliant floor, then fit the first mesh's variables with Ceres
//   controller = "passive"           # passive | pd (posture hold)
//   kp = 400.0                       # N m/rad, >= 0 (pd)
//   kd = 40.0                        # N m s/rad, >= 0 (pd)
//   posture = "initial"              # "initial" or a pose name (pd target)
//   ground = { stiffness = 1e5, damping = 1e3, friction = 1.0,
//              friction_smoothing = 0.01 }  # N/m, N s/m, mu (default the
//                                    #   model's), m/s
//   fit = { sample = 1.0, velocity_time = 0.1, control = 0.01,
//           force = 0.1, defect = 100.0, contact = 10.0,
//           smoothness = 0.1, max_iterations = 40 }  # weights, >= 0
//
//   [ipopt]
//   max_iter = 3000                  # >= 0
//   tol = 1e-6                       # > 0
//   acceptable_tol = 1e-4            # > 0
//   hessian = "exact"                # exact | limited-memory
//   max_wall_time = 600              # s, >= 0, 0 = no limit
//   print_level = 0                  # 0..12
//   options = { mu_strategy = "adaptive", bound_relax_factor = 0.0 }
//                                    # any other Ipopt option by name:
//                                    #   numbers, strings, booleans (yes/no)
//
//   [refine]                         # `workbench refine` (meshrefine/)
//   tol = 1e-3                       # > 0, on the max relative eta
//   strategy = "hp"                  # uniform | h | hp
//   max_passes = 8                   # solves, the first included, >= 1
//   max_knots = 2000                 # >= 2, largest mesh of a pass
//   max_degree = 9                   # 1..9, Radau degree limit (hp)
//   reentry = 1e-3                   # one of [contact] homotopy's values:
//                                    #   refined passes solve from it down
//                                    #   (default: the last value first)
//
//   [[perturbation]]                 # external forces, any number
//   body = "upper_body"              # required, a body of the model
//   point = [0.0, 0.0]               # m, body frame, default [0, 0]
//   force = [-100.0, 0.0]            # N, world frame, required
//   start = 0.0                      # s, >= 0, default 0
//   end = 0.1                        # s, > start, required
//
// State boxes: every entry starts free (-inf, inf) with nominal 0; then
// `pose`, `q` and `v` fix entries (lower = upper = nominal = value), `free`
// frees entries (the nominal is kept), `lower` and `upper` set one side
// (inf allowed), and the nominal is moved into the box. Each box must
// overlap the model's state limits. Values of states may be pi
// expressions ("pi/8", "-0.25*pi"). Keys irrelevant to the chosen mode
// (min/max of a fixed horizon, homotopy of the strict strategy, file of a
// non-file guess) are checked and kept.
//
// Unknown keys are errors. Every bad input throws InputError with a
// one-line message "FILE:LINE: key 'SECTION.KEY': expected ...". Errors in
// a model file name that file.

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
#include "workbench/common/toml_reader.h"
#include "workbench/model/double_integrator.h"
#include "workbench/model/model_file.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/task.h"

namespace workbench {

namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxKnots = 1000000;

const std::vector<std::string>& BuiltinModelNames() {
  static const std::vector<std::string> names = {"double_integrator"};
  return names;
}

using toml_reader::FormatValue;
using toml_reader::JoinOrNone;
using toml_reader::KeyLine;
using toml_reader::LineOf;
using toml_reader::Quantity;
using toml_reader::TypeName;

// Where a box entry was last set, for messages.
struct Origin {
  int line = 0;
  std::string key;
};

// Reads a task file into TaskSpec, checking every key and value.
class TaskFileParser : public toml_reader::Reader {
 public:
  TaskFileParser(std::string_view text, const std::string& source)
      : Reader(text, source), directory_(fs::path(source).parent_path()) {}

  TaskSpec Parse() {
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
    ParseMesh(Section(root, "mesh"), &spec);
    ParseContact(Section(root, "contact"), &spec);
    // Before anything allocates by the knot count.
    CheckTaskFitsInMemory(spec, source(), knots_line_, "mesh.knots");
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

 private:
  const toml::table& Table(const toml::node& node, const std::string& key,
                           const std::string& what) const {
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      Fail(LineOf(node), key,
           "expected an inline table " + what + ", got " + TypeName(node));
    }
    return *table;
  }

  // The index of the string at `node` in `choices`.
  int Choice(const toml::node& node, const std::string& key,
             const std::vector<std::string>& choices) const {
    const std::string value =
        String(node, key, "one of: " + JoinOrNone(choices));
    for (size_t i = 0; i < choices.size(); ++i) {
      if (choices[i] == value) return static_cast<int>(i);
    }
    Fail(LineOf(node), key,
         "unknown value '" + value +
             "', expected one of: " + JoinOrNone(choices));
  }

  double NonNegative(const toml::node& node, const std::string& key,
                     const std::string& unit) const {
    const double value = Real(node, key, {unit});
    if (value < 0.0) {
      Fail(LineOf(node), key,
           "expected a non-negative number (" + unit + "), got " +
               FormatValue(value));
    }
    return value;
  }

  double Positive(const toml::node& node, const std::string& key,
                  const std::string& unit) const {
    const double value = Real(node, key, {unit});
    if (!(value > 0.0)) {
      Fail(LineOf(node), key,
           "expected a positive number (" + unit + "), got " +
               FormatValue(value));
    }
    return value;
  }

  int64_t Integer(const toml::node& node, const std::string& key,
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
  std::string RelativeToTask(const std::string& path) const {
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

  std::shared_ptr<const DynamicsModel> ResolveModel(const toml::node& node,
                                                    const std::string& value) {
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

  void ParseHorizon(const toml::table& root, TranscriptionOptions* tr) const {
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

  void ParseMesh(const toml::table* table, TaskSpec* spec) const {
    TranscriptionOptions& tr = spec->transcription;
    if (table != nullptr) {
      const int line = LineOf(*table);
      CheckKeys(*table, "mesh", line, {"knots", "scheme", "degree", "form"});
      if (const toml::node* n = table->get("knots")) {
        knots_line_ = LineOf(*n);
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
                   ".." + std::to_string(scheme->max_degree()) +
                   " for scheme '" + tr.scheme + "', got " +
                   std::to_string(tr.degree));
        }
      }
      if (const toml::node* n = table->get("form")) {
        tr.form = Choice(*n, "mesh.form", {"explicit", "implicit"}) == 0
                      ? DynamicsForm::kExplicit
                      : DynamicsForm::kImplicit;
      }
    }
    if (FindScheme(tr.scheme) == nullptr) {
      Fail(table != nullptr ? LineOf(*table) : 1, "mesh.scheme",
           "unknown default scheme '" + tr.scheme +
               "', expected one of: " + JoinOrNone(SchemeNames()));
    }
    tr.knots = spec->knots.front();
  }

  std::vector<std::string> ContactNames() const {
    std::vector<std::string> names;
    if (const MultibodyModel* mb = model_->multibody()) {
      for (const auto& c : mb->contacts()) names.push_back(c.name);
    }
    return names;
  }

  // Index of contact `name` in the model, or an error at `line`.
  int ContactIndex(const std::string& name, int line,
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

  void ParseContact(const toml::table* table, TaskSpec* spec) const {
    if (table == nullptr) return;
    ContactOptions& contact = spec->transcription.contact;
    CheckKeys(*table, "contact", LineOf(*table),
              {"strategy", "homotopy", "slip", "at", "gap_shift", "disabled",
               "force_scale"});
    if (const toml::node* n = table->get("strategy")) {
      contact.strategy = static_cast<ComplementarityStrategy>(
          Choice(*n, "contact.strategy", {"strict", "relaxed", "penalty"}));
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
      if (contact.strategy == ComplementarityStrategy::kRelaxed) {
        contact.relaxation = spec->homotopy.front();
      } else if (contact.strategy == ComplementarityStrategy::kPenalty) {
        contact.penalty_weight = spec->homotopy.front();
      }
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

  void ParseObjective(const toml::table* table,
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

  Quantity StateQuantity(int index, bool infinite) const {
    const size_t i = static_cast<size_t>(index);
    return {i < state_units_.size() ? std::string_view(state_units_[i])
                                    : std::string_view("unit"),
            true, infinite};
  }

  // Coordinate names for messages: the state names without "q.".
  std::string CoordinateList() const {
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
  int StateEntry(const std::string& name) const {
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

  [[noreturn]] void UnknownEntry(int line, const std::string& key,
                                 const std::string& name) const {
    Fail(line, key,
         "unknown state entry '" + name + "' of model '" + model_->name() +
             "', expected NAME (a position) or v.NAME (a velocity) with "
             "NAME one of: " +
             CoordinateList());
  }

  // Calls set(index, value, key, line) for each entry of a table keyed by
  // state entries: "NAME", "q.NAME", "v.NAME", or the dotted-key tables
  // q = { NAME = ... } and v = { NAME = ... }.
  template <typename Set>
  void ForEachStateEntry(const toml::table& table, const std::string& path,
                         Set set) const {
    for (auto&& [name, value] : table) {
      const std::string entry(name.str());
      const std::string key = path + "." + entry;
      const int line = KeyLine(name, value);
      if ((entry == "q" || entry == "v") && value.is_table()) {
        for (auto&& [inner, inner_value] : *value.as_table()) {
          const std::string full = entry + "." + std::string(inner.str());
          const int index = StateEntry(full);
          const int inner_line = KeyLine(inner, inner_value);
          if (index < 0) UnknownEntry(inner_line, path + "." + full, full);
          set(index, inner_value, path + "." + full, inner_line);
        }
        continue;
      }
      const int index = StateEntry(entry);
      if (index < 0) UnknownEntry(line, key, entry);
      set(index, value, key, line);
    }
  }

  StateBox ParseBox(const toml::table* table, const std::string& section) {
    const int n = model_->state_size();
    StateBox box;
    box.lower = Eigen::VectorXd::Constant(n, -kInfinity);
    box.upper = Eigen::VectorXd::Constant(n, kInfinity);
    box.nominal = Eigen::VectorXd::Zero(n);
    if (table == nullptr) return box;
    std::vector<Origin> origin(n, Origin{LineOf(*table), section});
    CheckKeys(*table, section, LineOf(*table),
              {"pose", "q", "v", "free", "lower", "upper"});
    auto fix = [&](int i, double value, int line, const std::string& key) {
      box.lower[i] = box.upper[i] = box.nominal[i] = value;
      origin[i] = {line, key};
    };

    if (const toml::node* node = table->get("pose")) {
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
        fix(i, pose->q[i], LineOf(*node), key);
        fix(dof + i, pose->qd[i], LineOf(*node), key);
      }
    }
    for (const char* part : {"q", "v"}) {
      const toml::node* node = table->get(part);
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
        fix(index, Real(value, key, StateQuantity(index, false)), line, key);
      }
    }
    if (const toml::node* node = table->get("free")) {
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
          box.lower[i] = -kInfinity;
          box.upper[i] = kInfinity;
          origin[i] = {LineOf(element), key};
        }
      }
    }
    for (const char* side : {"lower", "upper"}) {
      const toml::node* node = table->get(side);
      if (node == nullptr) continue;
      const bool lower = side[0] == 'l';
      const std::string path = section + "." + side;
      const toml::table& bounds =
          Table(*node, path, "{ NAME = bound, \"v.NAME\" = bound, ... }");
      ForEachStateEntry(
          bounds, path,
          [&](int i, const toml::node& value, const std::string& key,
              int line) {
            const double bound = Real(value, key, StateQuantity(i, true));
            if (lower ? bound == kInfinity : bound == -kInfinity) {
              Fail(line, key,
                   std::string("expected a ") +
                       (lower ? "lower bound below inf"
                              : "upper bound above -inf") +
                       ", got " + FormatValue(bound));
            }
            (lower ? box.lower : box.upper)[i] = bound;
            origin[i] = {line, key};
          });
    }

    const Eigen::VectorXd model_lower = model_->StateLower();
    const Eigen::VectorXd model_upper = model_->StateUpper();
    for (int i = 0; i < n; ++i) {
      const std::string unit(StateQuantity(i, true).unit);
      if (box.lower[i] > box.upper[i]) {
        Fail(origin[i].line, origin[i].key,
             "expected lower <= upper for '" + state_names_[i] +
                 "', got lower " + FormatValue(box.lower[i]) + " > upper " +
                 FormatValue(box.upper[i]) + " " + unit);
      }
      const double lo = std::max(box.lower[i], model_lower[i]);
      const double hi = std::min(box.upper[i], model_upper[i]);
      if (lo > hi) {
        const std::string got = box.lower[i] == box.upper[i]
                                    ? FormatValue(box.lower[i])
                                    : "[" + FormatValue(box.lower[i]) + ", " +
                                          FormatValue(box.upper[i]) + "]";
        Fail(origin[i].line, origin[i].key,
             "expected a value within the model's limits [" +
                 FormatValue(model_lower[i]) + ", " +
                 FormatValue(model_upper[i]) + "] " + unit + " of '" +
                 state_names_[i] + "', got " + got);
      }
      box.nominal[i] = std::clamp(box.nominal[i], box.lower[i], box.upper[i]);
    }
    return box;
  }

  // The physics-first guess's keys of [guess] (checked whatever the
  // method, kept for method = "physics").
  void ParsePhysicsGuess(const toml::table& table,
                         PhysicsGuessOptions* physics) const {
    if (const toml::node* n = table.get("controller")) {
      physics->controller = static_cast<PhysicsGuessOptions::Controller>(
          Choice(*n, "guess.controller", {"passive", "pd"}));
    }
    if (const toml::node* n = table.get("kp")) {
      physics->kp = NonNegative(*n, "guess.kp", "N m/rad");
    }
    if (const toml::node* n = table.get("kd")) {
      physics->kd = NonNegative(*n, "guess.kd", "N m s/rad");
    }
    if (const toml::node* n = table.get("posture")) {
      physics->posture = String(*n, "guess.posture",
                                "\"initial\" or a pose name of the model");
      const MultibodyModel* mb = model_->multibody();
      if (physics->posture != "initial" &&
          (mb == nullptr || mb->FindPose(physics->posture) == nullptr)) {
        std::vector<std::string> poses = {"initial"};
        if (mb != nullptr) {
          for (const auto& pose : mb->poses()) poses.push_back(pose.name);
        }
        Fail(LineOf(*n), "guess.posture",
             "unknown posture '" + physics->posture +
                 "', expected one of: " + JoinOrNone(poses));
      }
    }
    if (const toml::node* n = table.get("ground")) {
      const toml::table& ground = Table(*n, "guess.ground", "of floor options");
      CheckKeys(ground, "guess.ground", LineOf(*n),
                {"stiffness", "damping", "friction", "friction_smoothing"});
      integrators::CompliantGroundOptions& g = physics->ground;
      if (const toml::node* v = ground.get("stiffness")) {
        g.stiffness = Positive(*v, "guess.ground.stiffness", "N/m");
      }
      if (const toml::node* v = ground.get("damping")) {
        g.damping = NonNegative(*v, "guess.ground.damping", "N s/m");
      }
      if (const toml::node* v = ground.get("friction")) {
        g.friction_coefficient =
            NonNegative(*v, "guess.ground.friction", "Coulomb coefficient");
      }
      if (const toml::node* v = ground.get("friction_smoothing")) {
        g.friction_smoothing =
            Positive(*v, "guess.ground.friction_smoothing", "m/s");
      }
    }
    if (const toml::node* n = table.get("fit")) {
      const toml::table& fit = Table(*n, "guess.fit", "of fit weights");
      CheckKeys(fit, "guess.fit", LineOf(*n),
                {"sample", "velocity_time", "control", "force", "defect",
                 "contact", "smoothness", "max_iterations"});
      const std::vector<std::tuple<const char*, double*, const char*>> weights =
          {{"sample", &physics->sample_weight, "per m or rad"},
           {"velocity_time", &physics->velocity_time, "s"},
           {"control", &physics->control_sample_weight, "per N m"},
           {"force", &physics->force_sample_weight, "per body weight"},
           {"defect", &physics->defect_weight, "per row unit"},
           {"contact", &physics->contact_weight, "per row unit"},
           {"smoothness", &physics->smoothness_weight, "per step"}};
      for (const auto& [key, value, unit] : weights) {
        if (const toml::node* v = fit.get(key)) {
          *value = NonNegative(*v, std::string("guess.fit.") + key, unit);
        }
      }
      if (const toml::node* v = fit.get("max_iterations")) {
        physics->max_iterations = static_cast<int>(Integer(
            *v, "guess.fit.max_iterations", 1, 100000, "Ceres iterations"));
      }
    }
  }

  void ParseGuess(const toml::table* table, GuessSpec* guess) const {
    if (table == nullptr) return;
    const int line = LineOf(*table);
    CheckKeys(*table, "guess", line,
              {"method", "noise", "seed", "file", "controller", "kp", "kd",
               "posture", "ground", "fit"});
    if (const toml::node* n = table->get("method")) {
      guess->method = static_cast<GuessMethod>(
          Choice(*n, "guess.method", {"linear", "hold", "file", "physics"}));
      if (guess->method == GuessMethod::kPhysics &&
          model_->multibody() == nullptr) {
        Fail(LineOf(*n), "guess.method",
             "expected a multibody model for \"physics\" (it simulates "
             "contacts), got model '" +
                 model_->name() + "'");
      }
    }
    ParsePhysicsGuess(*table, &guess->physics);
    if (const toml::node* n = table->get("noise")) {
      guess->noise = NonNegative(*n, "guess.noise", "standard deviation");
    }
    if (const toml::node* n = table->get("seed")) {
      guess->seed = static_cast<unsigned>(
          Integer(*n, "guess.seed", 0, std::numeric_limits<unsigned>::max(),
                  "random seed"));
    }
    const toml::node* file = table->get("file");
    if (file != nullptr) {
      const std::string path = String(*file, "guess.file", "a trajectory CSV");
      if (path.empty()) {
        Fail(LineOf(*file), "guess.file",
             "expected a non-empty path of a trajectory CSV");
      }
      guess->file = RelativeToTask(path);
    }
    if (guess->method == GuessMethod::kFile) {
      if (file == nullptr) {
        Fail(line, "guess.file",
             "missing required key for method = \"file\", expected the path "
             "of a trajectory CSV");
      }
      std::error_code error;
      if (!fs::is_regular_file(guess->file, error)) {
        Fail(LineOf(*file), "guess.file",
             "no such file '" + guess->file +
                 "', expected a trajectory CSV (from the task file's "
                 "directory or the working directory)");
      }
    }
  }

  void ParseIpopt(const toml::table* table, IpoptSettings* ipopt) const {
    if (table == nullptr) return;
    const int line = LineOf(*table);
    CheckKeys(*table, "ipopt", line,
              {"max_iter", "tol", "acceptable_tol", "hessian", "max_wall_time",
               "print_level", "options"});
    if (const toml::node* n = table->get("max_iter")) {
      ipopt->max_iterations = static_cast<int>(
          Integer(*n, "ipopt.max_iter", 0, std::numeric_limits<int>::max(),
                  "iterations"));
    }
    if (const toml::node* n = table->get("tol")) {
      ipopt->tolerance = Positive(*n, "ipopt.tol", "Ipopt tol");
    }
    if (const toml::node* n = table->get("acceptable_tol")) {
      ipopt->acceptable_tolerance =
          Positive(*n, "ipopt.acceptable_tol", "Ipopt acceptable_tol");
    }
    if (const toml::node* n = table->get("hessian")) {
      ipopt->exact_hessian =
          Choice(*n, "ipopt.hessian", {"exact", "limited-memory"}) == 0;
    }
    if (const toml::node* n = table->get("max_wall_time")) {
      ipopt->max_wall_time = NonNegative(*n, "ipopt.max_wall_time", "s");
    }
    if (const toml::node* n = table->get("print_level")) {
      ipopt->print_level = static_cast<int>(
          Integer(*n, "ipopt.print_level", 0, 12, "Ipopt print level"));
    }
    if (const toml::node* n = table->get("options")) {
      ParseIpoptOptions(Table(*n, "ipopt.options", "{ option = value, ... }"),
                        ipopt);
    }
    std::string why;
    if (!ipopt->IsValid(&why)) Fail(line, "ipopt", "expected " + why);
  }

  void ParseIpoptOptions(const toml::table& table, IpoptSettings* ipopt) const {
    // Options set by the keys above.
    static const std::map<std::string, std::string> kDedicated = {
        {"max_iter", "max_iter"},
        {"tol", "tol"},
        {"acceptable_tol", "acceptable_tol"},
        {"hessian_approximation", "hessian"},
        {"max_cpu_time", "max_wall_time"},
        {"print_level", "print_level"}};
    struct Entry {
      int line, column;
      std::string name, value;
    };
    std::vector<Entry> entries;
    for (auto&& [name, value] : table) {
      const std::string option(name.str());
      const std::string key = "ipopt.options." + option;
      const int line = KeyLine(name, value);
      if (const auto it = kDedicated.find(option); it != kDedicated.end()) {
        Fail(line, key, "expected the key ipopt." + it->second + " instead");
      }
      std::string text;
      if (const auto* i = value.as_integer()) {
        text = std::to_string(i->get());
      } else if (value.is_floating_point()) {
        const double number = Real(value, key, {"Ipopt option value"});
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%.17g", number);
        text = buffer;
      } else if (const auto* s = value.as_string()) {
        text = s->get();
        if (text.empty()) {
          Fail(line, key, "expected a non-empty option value");
        }
      } else if (const auto* b = value.as_boolean()) {
        text = b->get() ? "yes" : "no";
      } else {
        Fail(line, key,
             std::string("expected a number, a string or a boolean, got ") +
                 TypeName(value));
      }
      entries.push_back(
          {line, static_cast<int>(name.source().begin.column), option, text});
    }
    // toml++ sorts keys; keep the order of the file.
    std::stable_sort(
        entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
          return std::tie(a.line, a.column) < std::tie(b.line, b.column);
        });
    for (const Entry& e : entries) ipopt->options.emplace_back(e.name, e.value);
  }

  // One side of a box entry: a number, not the infinity of the other side.
  double SideBound(const toml::node& value, const std::string& key, int line,
                   const Quantity& quantity, bool is_lower) const {
    const double bound = Real(value, key, quantity);
    if (is_lower ? bound == kInfinity : bound == -kInfinity) {
      Fail(line, key,
           std::string("expected a ") +
               (is_lower ? "lower bound below inf" : "upper bound above -inf") +
               ", got " + FormatValue(bound));
    }
    return bound;
  }

  // [bounds]: path bounds on the state, starting from the model's limits.
  // Each side must leave the model's range and the initial and final boxes
  // a non-empty intersection.
  void ParseBounds(const toml::table* table, const TaskSpec& spec,
                   TranscriptionOptions* tr) const {
    if (table == nullptr) return;
    CheckKeys(*table, "bounds", LineOf(*table), {"lower", "upper"});
    const int n = model_->state_size();
    const Eigen::VectorXd model_lower = model_->StateLower();
    const Eigen::VectorXd model_upper = model_->StateUpper();
    Eigen::VectorXd lower = model_lower, upper = model_upper;
    std::vector<Origin> origin(n, Origin{LineOf(*table), "bounds"});
    for (const char* side : {"lower", "upper"}) {
      const toml::node* node = table->get(side);
      if (node == nullptr) continue;
      const bool is_lower = side[0] == 'l';
      const std::string path = std::string("bounds.") + side;
      const toml::table& values =
          Table(*node, path, "{ NAME = bound, \"v.NAME\" = bound, ... }");
      ForEachStateEntry(values, path,
                        [&](int i, const toml::node& value,
                            const std::string& key, int line) {
                          (is_lower ? lower : upper)[i] =
                              SideBound(value, key, line,
                                        StateQuantity(i, true), is_lower);
                          origin[i] = {line, key};
                        });
    }
    for (int i = 0; i < n; ++i) {
      const std::string unit(StateQuantity(i, true).unit);
      if (lower[i] > upper[i]) {
        Fail(origin[i].line, origin[i].key,
             "expected lower <= upper for '" + state_names_[i] +
                 "', got lower " + FormatValue(lower[i]) + " > upper " +
                 FormatValue(upper[i]) + " " + unit);
      }
      auto require_overlap = [&](const char* what, double other_lower,
                                 double other_upper) {
        if (std::max(lower[i], other_lower) > std::min(upper[i], other_upper)) {
          Fail(origin[i].line, origin[i].key,
               "expected bounds [" + FormatValue(lower[i]) + ", " +
                   FormatValue(upper[i]) + "] " + unit + " of '" +
                   state_names_[i] + "' overlapping " + what + " [" +
                   FormatValue(other_lower) + ", " + FormatValue(other_upper) +
                   "] " + unit);
        }
      };
      require_overlap("the model's limits", model_lower[i], model_upper[i]);
      require_overlap("the initial box", spec.initial.lower[i],
                      spec.initial.upper[i]);
      require_overlap("the final box", spec.final.lower[i],
                      spec.final.upper[i]);
    }
    tr->state_lower = lower.cwiseMax(model_lower);
    tr->state_upper = upper.cwiseMin(model_upper);
  }

  // [controls]: the box on the controls, from the model's effort limits
  // times effort_scale, then per-coordinate lower/upper.
  void ParseControls(const toml::table* table, TranscriptionOptions* tr) const {
    if (table == nullptr) return;
    CheckKeys(*table, "controls", LineOf(*table),
              {"effort_scale", "lower", "upper"});
    const std::vector<std::string> names = model_->ControlNames();
    const std::vector<std::string> units = model_->ControlUnits();
    Eigen::VectorXd lower = model_->ControlLower();
    Eigen::VectorXd upper = model_->ControlUpper();
    std::vector<Origin> origin(names.size(),
                               Origin{LineOf(*table), "controls"});
    if (const toml::node* n = table->get("effort_scale")) {
      const double scale =
          Positive(*n, "controls.effort_scale", "times the effort limits");
      lower *= scale;  // inf stays inf
      upper *= scale;
      for (Origin& o : origin) o = {LineOf(*n), "controls.effort_scale"};
    }
    for (const char* side : {"lower", "upper"}) {
      const toml::node* node = table->get(side);
      if (node == nullptr) continue;
      const bool is_lower = side[0] == 'l';
      const std::string path = std::string("controls.") + side;
      const toml::table& values = Table(*node, path, "{ NAME = bound, ... }");
      for (auto&& [name, value] : values) {
        const std::string entry(name.str());
        const std::string key = path + "." + entry;
        const int line = KeyLine(name, value);
        const auto it = std::find(names.begin(), names.end(), "u." + entry);
        if (it == names.end()) {
          std::vector<std::string> known;
          for (const std::string& c : names) known.push_back(c.substr(2));
          Fail(line, key,
               "unknown control '" + entry + "' of model '" + model_->name() +
                   "', expected one of: " + JoinOrNone(known));
        }
        const int i = static_cast<int>(it - names.begin());
        (is_lower ? lower : upper)[i] =
            SideBound(value, key, line, {units[i], false, true}, is_lower);
        origin[i] = {line, key};
      }
    }
    for (size_t i = 0; i < names.size(); ++i) {
      if (lower[i] > upper[i]) {
        Fail(origin[i].line, origin[i].key,
             "expected lower <= upper for '" + names[i] + "', got lower " +
                 FormatValue(lower[i]) + " > upper " + FormatValue(upper[i]) +
                 " " + units[i]);
      }
    }
    tr->control_lower = lower;
    tr->control_upper = upper;
  }

  // [refine]: settings of `workbench refine`. The strategy names are those
  // of meshrefine/refinement_strategy.h (a test holds the two lists equal).
  void ParseRefine(const toml::table* table,
                   const std::vector<double>& homotopy,
                   RefineSpec* refine) const {
    if (table == nullptr) return;
    CheckKeys(*table, "refine", LineOf(*table),
              {"tol", "strategy", "max_passes", "max_knots", "max_degree",
               "reentry"});
    if (const toml::node* n = table->get("reentry")) {
      const double value = Positive(*n, "refine.reentry", "a homotopy value");
      if (!IsHomotopyValue(homotopy, value)) {
        Fail(LineOf(*n), "refine.reentry",
             "expected one of [contact] homotopy's values, got " +
                 FormatValue(value));
      }
      refine->reentry = value;
    }
    if (const toml::node* n = table->get("tol")) {
      refine->tol = Positive(*n, "refine.tol", "relative eta");
    }
    if (const toml::node* n = table->get("strategy")) {
      const std::vector<std::string> names = RefineStrategyNames();
      refine->strategy = names[Choice(*n, "refine.strategy", names)];
    }
    if (const toml::node* n = table->get("max_passes")) {
      refine->max_passes =
          static_cast<int>(Integer(*n, "refine.max_passes", 1, 1000, "solves"));
    }
    if (const toml::node* n = table->get("max_knots")) {
      refine->max_knots = static_cast<int>(
          Integer(*n, "refine.max_knots", 2, kMaxKnots, "knots"));
    }
    if (const toml::node* n = table->get("max_degree")) {
      refine->max_degree = static_cast<int>(
          Integer(*n, "refine.max_degree", 1, 9, "Radau degree"));
    }
  }

  void ParsePerturbations(const toml::table& root,
                          std::vector<Perturbation>* out) const {
    const toml::node* node = root.get("perturbation");
    if (node == nullptr) return;
    const toml::array& array = ArrayOfTables(*node, "perturbation");
    const MultibodyModel* mb = model_->multibody();
    for (size_t k = 0; k < array.size(); ++k) {
      const toml::table& table = *array[k].as_table();
      const std::string prefix = "perturbation[" + std::to_string(k) + "]";
      const int line = LineOf(table);
      CheckKeys(table, prefix, line,
                {"body", "point", "force", "start", "end"});
      Perturbation p;
      p.body = RequireString(table, "body", prefix, line, "a body name");
      if (mb == nullptr || mb->FindBody(p.body) < 0) {
        std::vector<std::string> names;
        if (mb != nullptr) {
          for (const auto& b : mb->bodies()) names.push_back(b.name);
        }
        Fail(LineOf(*table.get("body")), prefix + ".body",
             "unknown body '" + p.body + "' of model '" + model_->name() +
                 "', expected one of: " + JoinOrNone(names));
      }
      if (const toml::node* n = table.get("point")) {
        p.point = Vector2(*n, prefix + ".point", {"m"});
      }
      p.force =
          Vector2(Require(table, "force", prefix, line, "a force [x, y] in N"),
                  prefix + ".force", {"N"});
      if (const toml::node* n = table.get("start")) {
        p.start = NonNegative(*n, prefix + ".start", "s");
      }
      const toml::node& end =
          Require(table, "end", prefix, line, "an end time in s");
      p.end = Real(end, prefix + ".end", {"s"});
      if (!(p.end > p.start)) {
        Fail(LineOf(end), prefix + ".end",
             "expected end > start = " + FormatValue(p.start) + " s, got " +
                 FormatValue(p.end) + " s");
      }
      out->push_back(p);
    }
  }

  fs::path directory_;          // of the task file, for relative paths
  mutable int knots_line_ = 0;  // of mesh.knots, 0 when absent
  const DynamicsModel* model_ = nullptr;
  std::vector<std::string> state_names_, state_units_;
};

}  // namespace

bool IsHomotopyValue(const std::vector<double>& homotopy, double value) {
  return std::find(homotopy.begin(), homotopy.end(), value) != homotopy.end();
}

TaskSpec ParseTask(std::string_view text, const std::string& source_name) {
  TaskFileParser parser(text, source_name);
  return parser.Parse();
}

TaskSpec LoadTask(const std::string& name_or_path) {
  const std::string path = ResolveShippedFile("tasks", name_or_path, ".toml");
  return ParseTask(toml_reader::ReadDocumentFile(path, "task file"), path);
}

std::vector<std::string> ShippedTaskNames() {
  return ShippedFileNames("tasks", ".toml");
}

std::vector<std::string> RefineStrategyNames() {
  return {"uniform", "h", "hp"};
}

std::shared_ptr<const DynamicsModel> FindBuiltinModel(const std::string& name) {
  if (name == "double_integrator") return MakeDoubleIntegrator();
  return nullptr;
}

}  // namespace workbench
