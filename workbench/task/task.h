#ifndef WORKBENCH_TASK_TASK_H_
#define WORKBENCH_TASK_TASK_H_

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "workbench/model/dynamics_model.h"
#include "workbench/model/multibody_model.h"
#include "workbench/nlp/ipopt_solver.h"
#include "workbench/task/guess_spec.h"
#include "workbench/transcription/transcription_options.h"

namespace workbench {

// A state given as a box: lower == upper where fixed, +-inf where free,
// and a nominal value inside the box for guesses.
struct StateBox {
  Eigen::VectorXd lower, upper, nominal;  // size state_size
};

// Error-driven mesh refinement of a task ([refine] in a task file; the
// loop is meshrefine/refine_loop.h).
struct RefineSpec {
  double tol = 1e-3;            // on the max relative eta (dimensionless)
  std::string strategy = "hp";  // RefinementStrategyNames()
  int max_passes = 8;           // solves, the first one included
  int max_knots = 2000;         // largest mesh a pass may have
  int max_new_knots = 0;        // knots one pass's splits may add (0: no limit)
  int max_degree = 9;           // Radau degree limit of the hp strategy
  // Homotopy value at which refined passes re-enter the task's homotopy
  // (one of its values, HomotopyPlan::kReentryThenAll; 0 = straight to the
  // last value first, kLastStepThenAll).
  double reentry = 0.0;
  // Retry a refined pass that does not converge with fewer new knots
  // (meshrefine::RefineOptions::retry_failed_passes).
  bool retry = true;
  // Bounds on eta per state unit ("m", "rad", "m/s", "rad/s"; one per unit
  // of the model's state rows): set, refinement ends when every eta is
  // within its bound, and `tol` is not used
  // (meshrefine::RefineOptions::absolute_tolerance).
  std::map<std::string, double> absolute_tol;
  // Replay goal (s, 0 = none): refinement also ends only when the
  // whole-horizon replay stays within 1 cm / 1 degree this long
  // (meshrefine::RefineOptions::replay_horizon).
  double replay_horizon = 0.0;
};

// The mesh refinement strategies by their names ([refine] strategy,
// `workbench refine --strategy`, a study's refine axis), in the order help
// texts list them. meshrefine::FindRefinementStrategy
// (meshrefine/refinement_strategy.h) builds one strategy per name.
inline std::vector<std::string> RefinementStrategyNames() {
  return {"uniform", "h", "hp"};
}

// True when `value` is one of `homotopy`'s steps (a valid RefineSpec
// reentry).
bool IsHomotopyValue(const std::vector<double>& homotopy, double value);

// The dynamics forms by their task-file names ([mesh] form, --form).
const NameTable<DynamicsForm>& DynamicsFormNames();

// Everything needed to solve one trajectory-optimization problem.
struct TaskSpec {
  std::string name;
  std::string description;
  std::string source;  // file it was read from
  std::string model_name;
  std::shared_ptr<const DynamicsModel> model;
  // Scheme, form, horizon, contact, objective, bounds. Its mesh is unset;
  // `knots` below drives the solves.
  TranscriptionOptions transcription;
  // Knot counts of successive solves, each warm-started from the previous
  // solution's interpolant (thesis §4.5: "4, 49").
  std::vector<int> knots = {20};
  StateBox initial, final;
  GuessSpec guess;
  IpoptSettings ipopt;
  // Relaxed strategy: the epsilon of each warm-started solve of the last
  // mesh (e.g. 1, 0.1, ..., 1e-8); penalty: the rho of each solve.
  std::vector<double> homotopy;
  // Mesh refinement settings (`workbench refine`, meshrefine/refine_loop.h).
  RefineSpec refine;
};

// Reads a task file (TOML). Throws InputError with file, line and key.
TaskSpec ParseTask(std::string_view text, const std::string& source_name);
TaskSpec LoadTask(const std::string& name_or_path);
// Shipped task names (workbench/tasks/*.toml).
std::vector<std::string> ShippedTaskNames();

// Models defined in C++ rather than in a model file, by name
// ("double_integrator"); nullptr when unknown.
std::shared_ptr<const DynamicsModel> FindBuiltinModel(const std::string& name);

}  // namespace workbench

#endif  // WORKBENCH_TASK_TASK_H_
