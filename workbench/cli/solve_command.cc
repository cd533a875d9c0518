// workbench solve TASK: transcribes and solves a task with Ipopt and writes
// the trajectory (points and dense interpolant) and a summary.

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench::cli {

namespace po = boost::program_options;

int RunSolve(const std::string& program, const std::vector<std::string>& args) {
  po::options_description options("options");
  std::string scheme, knots, strategy, form, hessian, out, warm_start, homotopy,
      effort_scale, linear_solver;
  int degree = 0;
  options.add_options()("help,h", "show this help")(
      "scheme", po::value(&scheme),
      "collocation scheme (overrides the task file)")(
      "degree", po::value(&degree), "Radau degree 1..9")(
      "knots", po::value(&knots),
      "knot counts of successive solves, e.g. 4,49")(
      "strategy", po::value(&strategy),
      "complementarity strategy: strict | relaxed | penalty | elastic")(
      "form", po::value(&form), "dynamics: explicit | implicit")(
      "hessian", po::value(&hessian), "exact | limited-memory")(
      "linear-solver", po::value(&linear_solver),
      "Ipopt's augmented-system solver: ldl | ldl_mumps | pivoting_ldl | "
      "mumps")(
      "inertia-forecast",
      "answer Ipopt's unshifted attempt without a factorization after one "
      "known to have the wrong inertia (ldl solvers; task key [ipopt] "
      "inertia_forecast)")(
      "homotopy", po::value(&homotopy),
      "complementarity homotopy values (overrides the task), e.g. 1e-4")(
      "effort-scale", po::value(&effort_scale),
      "control box = the model's effort limits times this (replaces the "
      "task's [controls]), e.g. 1 for the model's own")(
      "warm-start", po::value(&warm_start),
      "result directory to start from (its interpolant on the task's last "
      "mesh); runs only the last homotopy value, all of them if that fails")(
      "out", po::value(&out), "result directory (default results/<task>)");
  std::string task_name;
  po::variables_map vm;
  if (!ParseTaskCommandLine(program, args, options, "TASK [options]",
                            "Solves a task file (or shipped task name) and "
                            "writes trajectory.csv, dense.csv and "
                            "summary.json.\n",
                            &task_name, &vm)) {
    return kExitOk;
  }
  TaskSpec task =
      LoadTaskArgument(program, vm, task_name, scheme, degree, knots);
  if (vm.count("strategy")) {
    task.transcription.contact.strategy = strategy;
    const ContactStrategy& chosen =
        ContactStrategyOf(task.transcription.contact, program, "--strategy");
    // A task without its own schedule gets the strategy's.
    if (task.homotopy.empty()) task.homotopy = chosen.DefaultHomotopy();
  }
  if (vm.count("form")) {
    const auto found = DynamicsFormNames().Find(form);
    if (!found.has_value()) {
      ThrowInputError(program, 0, "--form",
                      "expected explicit or implicit, got '" + form + "'");
    }
    task.transcription.form = *found;
  }
  if (vm.count("hessian")) {
    if (hessian != "exact" && hessian != "limited-memory") {
      ThrowInputError(
          program, 0, "--hessian",
          "expected exact or limited-memory, got '" + hessian + "'");
    }
    task.ipopt.exact_hessian = hessian == "exact";
  }
  if (vm.count("linear-solver")) {
    if (!IsLinearSolverName(linear_solver)) {
      ThrowInputError(program, 0, "--linear-solver",
                      "expected " + std::string(kLinearSolverNames) +
                          ", got '" + linear_solver + "'");
    }
    task.ipopt.linear_solver = linear_solver;
  }
  if (vm.count("inertia-forecast")) task.ipopt.inertia_forecast = true;
  if (vm.count("homotopy")) task.homotopy = ParseHomotopy(program, homotopy);
  if (vm.count("effort-scale")) {
    const double scale = ParseEffortScale(program, effort_scale);
    task.transcription.control_lower = task.model->ControlLower() * scale;
    task.transcription.control_upper = task.model->ControlUpper() * scale;
  }
  if (out.empty()) out = "results/" + task.name;
  CheckFirstTranscription(task);
  std::optional<MeshWarmStart> warm;
  if (vm.count("warm-start")) {
    warm = ReadWarmStart(program, "--warm-start", warm_start, task);
  }

  const TaskSolution solution =
      warm.has_value() ? SolveFromWarmStart(task, *warm, PrintStage)
                       : SolveTask(task, PrintStage);
  WriteSolution(task, solution, out);
  std::printf("%s: %s in %.2f s; results in %s\n", task.name.c_str(),
              solution.converged ? "converged" : "FAILED", solution.wall_time,
              out.c_str());
  return solution.converged ? kExitOk : kExitSolverFailure;
}

}  // namespace workbench::cli
