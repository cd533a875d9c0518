#ifndef WORKBENCH_CLI_CLI_OPTIONS_H_
#define WORKBENCH_CLI_CLI_OPTIONS_H_

#include <boost/program_options.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/trajectory.h"

namespace workbench::cli {

// Parses the arguments of a subcommand: the `visible` options (those --help
// prints) and one positional argument, the hidden option `positional_name`
// with value `positional_value` (owned by the parser from here on). A
// malformed command line throws InputError naming `program` with the parser's
// message, followed by ", expected: " and `expected` unless that is empty.
boost::program_options::variables_map ParseCommandLine(
    const std::string& program, const std::vector<std::string>& args,
    const boost::program_options::options_description& visible,
    const char* positional_name,
    const boost::program_options::value_semantic* positional_value,
    const std::string& expected);

// Writes the --help text of a subcommand to stdout: `text` (usage and
// description), then the `visible` options.
void PrintHelp(const std::string& text,
               const boost::program_options::options_description& visible);

// The command line of a subcommand on a TASK argument (solve, refine): the
// `visible` options and TASK into *task_name, as ParseCommandLine. False
// after printing the help ("usage: PROGRAM SYNOPSIS", `description`, the
// options) for --help.
bool ParseTaskCommandLine(
    const std::string& program, const std::vector<std::string>& args,
    const boost::program_options::options_description& visible,
    const std::string& synopsis, const std::string& description,
    std::string* task_name, boost::program_options::variables_map* vm);

// "m=1e-3,rad/s=1e-2" -> {{"m", 1e-3}, {"rad/s", 1e-2}}: bounds per unit,
// each finite and > 0, each unit once. Throws InputError naming `program`
// and `option` otherwise.
std::map<std::string, double> ParseUnitBounds(const std::string& program,
                                              const std::string& option,
                                              const std::string& text);

// "4,49" -> {4, 49}: a --knots value, each count >= 2. Throws InputError
// naming `program` and --knots otherwise.
std::vector<int> ParseKnots(const std::string& program,
                            const std::string& text);

// "0.01,1e-4" -> {0.01, 1e-4}: a --homotopy value, each finite and > 0.
// Throws InputError naming `program` and --homotopy otherwise.
std::vector<double> ParseHomotopy(const std::string& program,
                                  const std::string& text);

// "1.5" -> 1.5: an --effort-scale value, finite and > 0. Throws InputError
// naming `program` and --effort-scale otherwise.
double ParseEffortScale(const std::string& program, const std::string& text);

// The mesh options solve and refine share: --scheme (a registry name),
// --degree (Radau, 1..9) and --knots override the task where given in `vm`.
// Throws InputError naming `program` and the option.
void ApplyMeshOptions(const std::string& program,
                      const boost::program_options::variables_map& vm,
                      const std::string& scheme, int degree,
                      const std::string& knots, TaskSpec* task);

// The task named by the TASK argument (a task file or shipped name) with
// the mesh options applied; throws InputError when TASK is missing.
TaskSpec LoadTaskArgument(const std::string& program,
                          const boost::program_options::variables_map& vm,
                          const std::string& task_name,
                          const std::string& scheme, int degree,
                          const std::string& knots);

// Builds the task's first transcription, so that a bad mesh or box fails
// with InputError (exit 2, nothing written) before any long solve.
void CheckFirstTranscription(const TaskSpec& task);

// The trajectory of the result in `directory` (a `solve` or `refine`
// output), checked against the task's model (same name, state, control and
// contact sizes), with its multipliers when it has multipliers.csv. Throws
// InputError naming `program` and `flag` otherwise.
MeshWarmStart ReadWarmStart(const std::string& program, const std::string& flag,
                            const std::string& directory, const TaskSpec& task);

// The converged result in `directory` as a solution of the task, not solved
// again: its trajectory, the transcription of its own mesh and scheme, and
// the stages summary.json records (so a refinement's pass 0 reports the
// iterations and time of the solve that produced it). Throws InputError
// naming `program` and `flag` for a result of another model or horizon, or
// one that did not converge.
TaskSolution ReadSolution(const std::string& program, const std::string& flag,
                          const std::string& directory, const TaskSpec& task);

// One line per Ipopt solve (knots, homotopy value, status, iterations,
// objective, violation, complementarity with units, wall time), flushed.
void PrintStage(const SolveStage& stage);

// Solves the task on its last knot count's mesh (uniform unless the task
// sets one) warm-started from `warm` (HomotopyPlan::kLastStepThenAll: the
// last homotopy value first, the whole homotopy if that fails).
TaskSolution SolveFromWarmStart(
    const TaskSpec& task, const MeshWarmStart& warm,
    const std::function<void(const SolveStage&)>& on_stage);

}  // namespace workbench::cli

#endif  // WORKBENCH_CLI_CLI_OPTIONS_H_
