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
//   strategy = "strict"              # strict | relaxed | penalty | elastic
//   homotopy = [1.0, 0.1, 0.01]      # relaxed: epsilons (units of a b);
//                                    #   penalty, elastic: weights rho;
//                                    #   each > 0
//   tolerance = 1e-6                 # elastic: the product bound s at
//                                    #   which its homotopy stops, > 0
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
//   carry_hessian_shift = false      # carry Ipopt's inertia correction to
//                                    #   the next iteration's Hessian
//                                    #   (workbench/nlp/ipopt_solver.h)
//   inertia_forecast = false         # skip Ipopt's unshifted attempt after
//                                    #   one known to have the wrong inertia
//                                    #   (workbench/nlp/ipopt_ldl_bridge.h)
//   linear_solver = "ldl"            # ldl | ldl_mumps | pivoting_ldl |
//                                    #   mumps: Ipopt's augmented systems
//                                    #   (workbench/nlp/ipopt_ldl_bridge.h)
//   options = { mu_strategy = "adaptive", bound_relax_factor = 0.0 }
//                                    # any other Ipopt option by name:
//                                    #   numbers, strings, booleans (yes/no)
//
//   [refine]                         # `workbench refine` (meshrefine/)
//   tol = 1e-3                       # > 0, on the max relative eta
//   strategy = "hp"                  # uniform | h | hp
//   max_passes = 8                   # solves, the first included, >= 1
//   max_knots = 2000                 # >= 2, largest mesh of a pass
//   max_new_knots = 10               # >= 1, knots one pass's splits may
//                                    #   add (default: no limit)
//   max_degree = 9                   # 1..9, Radau degree limit (hp)
//   reentry = 1e-3                   # one of [contact] homotopy's values:
//                                    #   refined passes solve from it down
//                                    #   (default: the last value first)
//   retry = true                     # a refined pass that fails is retried
//                                    #   with half its new knots (false:
//                                    #   the loop ends at it)
//   absolute_tol = { m = 1e-3, rad = 1e-3, "m/s" = 1e-2, "rad/s" = 1e-2 }
//                                    # > 0 each, one per state unit: eta
//                                    #   bounds instead of tol
//   replay_horizon = 0.2             # s, > 0, at most the horizon: also
//                                    #   until the whole-horizon replay
//                                    #   stays within 1 cm / 1 deg this
//                                    #   long (default: no replay goal)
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
//
// The parser is shared by task_file.cc (top level, horizon, mesh, contact,
// objective, state boxes) and task_file_sections.cc (guess, Ipopt, bounds,
// controls, refinement, perturbations); it is not installed.

#ifndef WORKBENCH_TASK_TASK_FILE_PARSER_H_
#define WORKBENCH_TASK_TASK_FILE_PARSER_H_

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "workbench/common/name_table.h"
#include "workbench/common/toml_reader.h"
#include "workbench/task/task.h"

namespace workbench::task_file {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr int kMaxKnots = 1000000;

inline const std::vector<std::string>& BuiltinModelNames() {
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

// A state box being read, with where each entry was last set.
struct BoxDraft {
  StateBox box;
  std::vector<Origin> origin;
  // lower = upper = nominal = value for entry i, set at `line` by `key`.
  void Fix(int i, double value, int line, const std::string& key) {
    box.lower[i] = box.upper[i] = box.nominal[i] = value;
    origin[i] = {line, key};
  }
};

// Reads a task file into TaskSpec, checking every key and value.

class TaskFileParser : public toml_reader::Reader {
 public:
  TaskFileParser(std::string_view text, const std::string& source)
      : Reader(text, source),
        directory_(std::filesystem::path(source).parent_path()) {}

  TaskSpec Parse();

 private:
  const toml::table& Table(const toml::node& node, const std::string& key,
                           const std::string& what) const;

  // The value named by the string at `node` in `names`.
  template <typename Enum>
  Enum Choice(const toml::node& node, const std::string& key,
              const NameTable<Enum>& names) const {
    const std::vector<std::string> choices = names.Names();
    return *names.Find(choices[Choice(node, key, choices)]);
  }

  // The index of the string at `node` in `choices`.
  int Choice(const toml::node& node, const std::string& key,
             const std::vector<std::string>& choices) const;

  double NonNegative(const toml::node& node, const std::string& key,
                     const std::string& unit) const;

  double Positive(const toml::node& node, const std::string& key,
                  const std::string& unit) const;

  int64_t Integer(const toml::node& node, const std::string& key,
                  int64_t lowest, int64_t highest,
                  const std::string& what) const;

  // A path from the task file: tried from the task file's directory, then
  // as given (the working directory).
  std::string RelativeToTask(const std::string& path) const;

  std::shared_ptr<const DynamicsModel> ResolveModel(const toml::node& node,
                                                    const std::string& value);

  void ParseHorizon(const toml::table& root, TranscriptionOptions* tr) const;

  void ParseMesh(const toml::table* table, TaskSpec* spec) const;

  std::vector<std::string> ContactNames() const;

  // Index of contact `name` in the model, or an error at `line`.
  int ContactIndex(const std::string& name, int line,
                   const std::string& key) const;

  void ParseContact(const toml::table* table, TaskSpec* spec) const;

  void ParseObjective(const toml::table* table,
                      ObjectiveOptions* objective) const;

  Quantity StateQuantity(int index, bool infinite) const;

  // Coordinate names for messages: the state names without "q.".
  std::string CoordinateList() const;

  // The state index of `name`: "q.NAME" and "v.NAME" as such, a bare
  // "NAME" as the position "q.NAME" (or, for first-order models, the state
  // entry NAME itself); -1 when unknown.
  int StateEntry(const std::string& name) const;

  [[noreturn]] void UnknownEntry(int line, const std::string& key,
                                 const std::string& name) const;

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

  StateBox ParseBox(const toml::table* table, const std::string& section);
  // The parts of a box: a pose, q and v values, free entries, lower and
  // upper bounds; then the checks against each other and the model's limits
  // (and the nominal value clamped into the box).
  void ParseBoxPose(const toml::table& table, const std::string& section,
                    BoxDraft* draft) const;
  void ParseBoxValues(const toml::table& table, const std::string& section,
                      BoxDraft* draft) const;
  void ParseBoxFree(const toml::table& table, const std::string& section,
                    BoxDraft* draft) const;
  void ParseBoxSides(const toml::table& table, const std::string& section,
                     BoxDraft* draft) const;
  void FinishBox(BoxDraft* draft) const;

  // The physics-first guess's keys of [guess] (checked whatever the
  // method, kept for method = "physics").
  void ParsePhysicsGuess(const toml::table& table,
                         PhysicsGuessOptions* physics) const;

  void ParseGuess(const toml::table* table, GuessSpec* guess) const;

  void ParseIpopt(const toml::table* table, IpoptSettings* ipopt) const;

  void ParseIpoptOptions(const toml::table& table, IpoptSettings* ipopt) const;

  // One side of a box entry: a number, not the infinity of the other side.
  double SideBound(const toml::node& value, const std::string& key, int line,
                   const Quantity& quantity, bool is_lower) const;

  // [bounds]: path bounds on the state, starting from the model's limits.
  // Each side must leave the model's range and the initial and final boxes
  // a non-empty intersection.
  void ParseBounds(const toml::table* table, const TaskSpec& spec,
                   TranscriptionOptions* tr) const;

  // [controls]: the box on the controls, from the model's effort limits
  // times effort_scale, then per-coordinate lower/upper.
  void ParseControls(const toml::table* table, TranscriptionOptions* tr) const;

  // [refine]: settings of `workbench refine`; strategy one of
  // RefinementStrategyNames() (task.h).
  void ParseRefine(const toml::table* table,
                   const std::vector<double>& homotopy,
                   RefineSpec* refine) const;

  void ParsePerturbations(const toml::table& root,
                          std::vector<Perturbation>* out) const;

  std::filesystem::path directory_;  // of the task file, for relative paths
  const DynamicsModel* model_ = nullptr;
  std::vector<std::string> state_names_, state_units_;
};

}  // namespace workbench::task_file

#endif  // WORKBENCH_TASK_TASK_FILE_PARSER_H_
