// Task files: the [guess], [ipopt], [bounds], [controls], [refine] and
// [[perturbation]] sections (format: workbench/task/task_file_parser.h).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <utility>

#include "workbench/common/input_error.h"
#include "workbench/common/name_table.h"
#include "workbench/common/toml_reader.h"
#include "workbench/model/model_file.h"
#include "workbench/task/task.h"
#include "workbench/task/task_file_parser.h"

namespace workbench::task_file {

namespace fs = std::filesystem;

// The physics-first guess's keys of [guess] (checked whatever the
// method, kept for method = "physics").
void TaskFileParser::ParsePhysicsGuess(const toml::table& table,
                                       PhysicsGuessOptions* physics) const {
  if (const toml::node* n = table.get("controller")) {
    physics->controller =
        Choice(*n, "guess.controller", GuessControllerNames());
  }
  if (const toml::node* n = table.get("kp")) {
    physics->kp = NonNegative(*n, "guess.kp", "N m/rad");
  }
  if (const toml::node* n = table.get("kd")) {
    physics->kd = NonNegative(*n, "guess.kd", "N m s/rad");
  }
  if (const toml::node* n = table.get("posture")) {
    physics->posture =
        String(*n, "guess.posture", "\"initial\" or a pose name of the model");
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
    const std::vector<std::tuple<const char*, double*, const char*>> weights = {
        {"sample", &physics->sample_weight, "per m or rad"},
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

void TaskFileParser::ParseGuess(const toml::table* table,
                                GuessSpec* guess) const {
  if (table == nullptr) return;
  const int line = LineOf(*table);
  CheckKeys(*table, "guess", line,
            {"method", "noise", "seed", "file", "controller", "kp", "kd",
             "posture", "ground", "fit"});
  if (const toml::node* n = table->get("method")) {
    guess->method = Choice(*n, "guess.method", GuessMethodNames());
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

void TaskFileParser::ParseIpopt(const toml::table* table,
                                IpoptSettings* ipopt) const {
  if (table == nullptr) return;
  const int line = LineOf(*table);
  CheckKeys(*table, "ipopt", line,
            {"max_iter", "tol", "acceptable_tol", "hessian", "max_wall_time",
             "print_level", "carry_hessian_shift", "inertia_forecast",
             "linear_solver", "options"});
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
  if (const toml::node* n = table->get("carry_hessian_shift")) {
    ipopt->carry_hessian_shift = Bool(*n, "ipopt.carry_hessian_shift");
  }
  if (const toml::node* n = table->get("inertia_forecast")) {
    ipopt->inertia_forecast = Bool(*n, "ipopt.inertia_forecast");
  }
  if (const toml::node* n = table->get("linear_solver")) {
    const std::vector<std::string> names = {"ldl", "ldl_mumps", "pivoting_ldl",
                                            "mumps"};
    ipopt->linear_solver = names[Choice(*n, "ipopt.linear_solver", names)];
  }
  if (const toml::node* n = table->get("options")) {
    ParseIpoptOptions(Table(*n, "ipopt.options", "{ option = value, ... }"),
                      ipopt);
  }
  std::string why;
  if (!ipopt->IsValid(&why)) Fail(line, "ipopt", "expected " + why);
}

void TaskFileParser::ParseIpoptOptions(const toml::table& table,
                                       IpoptSettings* ipopt) const {
  // Options set by the keys above.
  static const std::map<std::string, std::string> kDedicated = {
      {"max_iter", "max_iter"},
      {"tol", "tol"},
      {"acceptable_tol", "acceptable_tol"},
      {"hessian_approximation", "hessian"},
      {"max_cpu_time", "max_wall_time"},
      {"print_level", "print_level"},
      {"linear_solver", "linear_solver"}};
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
double TaskFileParser::SideBound(const toml::node& value,
                                 const std::string& key, int line,
                                 const Quantity& quantity,
                                 bool is_lower) const {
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
void TaskFileParser::ParseBounds(const toml::table* table, const TaskSpec& spec,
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
    ForEachStateEntry(
        values, path,
        [&](int i, const toml::node& value, const std::string& key, int line) {
          (is_lower ? lower : upper)[i] =
              SideBound(value, key, line, StateQuantity(i, true), is_lower);
          origin[i] = {line, key};
        });
  }
  for (int i = 0; i < n; ++i) {
    const std::string unit(StateQuantity(i, true).unit);
    if (lower[i] > upper[i]) {
      Fail(origin[i].line, origin[i].key,
           "expected lower <= upper for '" + state_names_[i] + "', got lower " +
               FormatValue(lower[i]) + " > upper " + FormatValue(upper[i]) +
               " " + unit);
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
    require_overlap("the final box", spec.final.lower[i], spec.final.upper[i]);
  }
  tr->state_lower = lower.cwiseMax(model_lower);
  tr->state_upper = upper.cwiseMin(model_upper);
}

// [controls]: the box on the controls, from the model's effort limits
// times effort_scale, then per-coordinate lower/upper.
void TaskFileParser::ParseControls(const toml::table* table,
                                   TranscriptionOptions* tr) const {
  if (table == nullptr) return;
  CheckKeys(*table, "controls", LineOf(*table),
            {"effort_scale", "lower", "upper"});
  const std::vector<std::string> names = model_->ControlNames();
  const std::vector<std::string> units = model_->ControlUnits();
  Eigen::VectorXd lower = model_->ControlLower();
  Eigen::VectorXd upper = model_->ControlUpper();
  std::vector<Origin> origin(names.size(), Origin{LineOf(*table), "controls"});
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

// [refine]: settings of `workbench refine`; strategy one of
// RefinementStrategyNames() (task.h).
void TaskFileParser::ParseRefine(const toml::table* table,
                                 const std::vector<double>& homotopy,
                                 RefineSpec* refine) const {
  if (table == nullptr) return;
  CheckKeys(
      *table, "refine", LineOf(*table),
      {"tol", "strategy", "max_passes", "max_knots", "max_new_knots",
       "max_degree", "reentry", "retry", "absolute_tol", "replay_horizon"});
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
    const std::vector<std::string> names = RefinementStrategyNames();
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
  if (const toml::node* n = table->get("max_new_knots")) {
    refine->max_new_knots = static_cast<int>(
        Integer(*n, "refine.max_new_knots", 1, kMaxKnots, "knots"));
  }
  if (const toml::node* n = table->get("max_degree")) {
    refine->max_degree = static_cast<int>(
        Integer(*n, "refine.max_degree", 1, 9, "Radau degree"));
  }
  if (const toml::node* n = table->get("retry")) {
    refine->retry = Bool(*n, "refine.retry");
  }
  if (const toml::node* n = table->get("replay_horizon")) {
    refine->replay_horizon = Positive(*n, "refine.replay_horizon", "s");
  }
  if (const toml::node* n = table->get("absolute_tol")) {
    // One bound per unit of the model's state rows.
    const std::vector<std::string> units = DistinctStateUnits(*model_);
    const toml::table& bounds =
        Table(*n, "refine.absolute_tol", "of eta bounds per state unit");
    CheckKeys(bounds, "refine.absolute_tol", LineOf(*n), units);
    for (const std::string& unit : units) {
      const toml::node* v = bounds.get(unit);
      if (v == nullptr) {
        Fail(LineOf(*n), "refine.absolute_tol",
             "expected a bound for every state unit (" + JoinOrNone(units) +
                 "), missing '" + unit + "'");
      }
      refine->absolute_tol[unit] =
          Positive(*v, "refine.absolute_tol." + unit, unit);
    }
  }
}

void TaskFileParser::ParsePerturbations(const toml::table& root,
                                        std::vector<Perturbation>* out) const {
  const toml::node* node = root.get("perturbation");
  if (node == nullptr) return;
  const toml::array& array = ArrayOfTables(*node, "perturbation");
  const MultibodyModel* mb = model_->multibody();
  for (size_t k = 0; k < array.size(); ++k) {
    const toml::table& table = *array[k].as_table();
    const std::string prefix = "perturbation[" + std::to_string(k) + "]";
    const int line = LineOf(table);
    CheckKeys(table, prefix, line, {"body", "point", "force", "start", "end"});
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

}  // namespace workbench::task_file
