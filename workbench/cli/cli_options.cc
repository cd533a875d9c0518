#include "workbench/cli/cli_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"
#include "workbench/meshrefine/refine_loop.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/polish.h"
#include "workbench/task/result_folder.h"
#include "workbench/transcription/transcription.h"

namespace workbench::cli {

namespace po = boost::program_options;

po::variables_map ParseCommandLine(const std::string& program,
                                   const std::vector<std::string>& args,
                                   const po::options_description& visible,
                                   const char* positional_name,
                                   const po::value_semantic* positional_value,
                                   const std::string& expected) {
  po::options_description all;
  all.add(visible).add_options()(positional_name, positional_value);
  po::positional_options_description positional;
  positional.add(positional_name, 1);
  po::variables_map vm;
  try {
    po::store(
        po::command_line_parser(args).options(all).positional(positional).run(),
        vm);
    po::notify(vm);
  } catch (const po::error& e) {
    ThrowInputError(program, 0, "",
                    expected.empty()
                        ? std::string(e.what())
                        : std::string(e.what()) + ", expected: " + expected);
  }
  return vm;
}

void PrintHelp(const std::string& text,
               const po::options_description& visible) {
  std::cout << text << visible;
}

bool ParseTaskCommandLine(const std::string& program,
                          const std::vector<std::string>& args,
                          const po::options_description& visible,
                          const std::string& synopsis,
                          const std::string& description,
                          std::string* task_name, po::variables_map* vm) {
  *vm = ParseCommandLine(program, args, visible, "task", po::value(task_name),
                         "");
  if (vm->count("help") == 0) return true;
  PrintHelp("usage: " + program + " " + synopsis + "\n" + description, visible);
  return false;
}

namespace {

// Whether all of `item` is one finite number, written to `value`.
bool ParseFiniteNumber(const std::string& item, double* value) {
  size_t used = 0;
  try {
    *value = std::stod(item, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  return used > 0 && used == item.size() && std::isfinite(*value);
}

// Splits a comma-separated option value into finite numbers, each accepted
// by `accept`; throws InputError naming `option` and `expected` otherwise.
std::vector<double> ParseNumberList(const std::string& program,
                                    const std::string& option,
                                    const std::string& text,
                                    const std::function<bool(double)>& accept,
                                    const std::string& expected) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double value = 0.0;
    if (!ParseFiniteNumber(item, &value) || !accept(value)) {
      ThrowInputError(program, 0, option,
                      "expected " + expected + ", got '" + text + "'");
    }
    values.push_back(value);
  }
  if (values.empty()) {
    ThrowInputError(program, 0, option, "expected at least one value");
  }
  return values;
}

}  // namespace

std::map<std::string, double> ParseUnitBounds(const std::string& program,
                                              const std::string& option,
                                              const std::string& text) {
  std::map<std::string, double> bounds;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t equals = item.find('=');
    const std::string unit = item.substr(0, equals);
    double bound = 0.0;
    if (equals == std::string::npos || unit.empty() ||
        !ParseFiniteNumber(item.substr(equals + 1), &bound) || !(bound > 0.0) ||
        bounds.count(unit) > 0) {
      ThrowInputError(program, 0, option,
                      "expected UNIT=BOUND pairs with distinct units and "
                      "finite bounds > 0, e.g. m=1e-3,rad/s=1e-2; got '" +
                          item + "'");
    }
    bounds[unit] = bound;
  }
  if (bounds.empty()) {
    ThrowInputError(program, 0, option,
                    "expected UNIT=BOUND pairs, e.g. m=1e-3,rad/s=1e-2");
  }
  return bounds;
}

std::vector<int> ParseKnots(const std::string& program,
                            const std::string& text) {
  const std::vector<double> values = ParseNumberList(
      program, "--knots", text,
      [](double v) { return v >= 2.0 && v <= 1e6 && v == std::floor(v); },
      "comma-separated knot counts >= 2");
  return std::vector<int>(values.begin(), values.end());
}

std::vector<double> ParseHomotopy(const std::string& program,
                                  const std::string& text) {
  return ParseNumberList(
      program, "--homotopy", text, [](double v) { return v > 0.0; },
      "comma-separated positive numbers");
}

double ParseEffortScale(const std::string& program, const std::string& text) {
  const std::vector<double> values = ParseNumberList(
      program, "--effort-scale", text, [](double v) { return v > 0.0; },
      "one positive number");
  if (values.size() != 1) {
    ThrowInputError(program, 0, "--effort-scale",
                    "expected one positive number, got '" + text + "'");
  }
  return values[0];
}

void ApplyMeshOptions(const std::string& program, const po::variables_map& vm,
                      const std::string& scheme, int degree,
                      const std::string& knots, TaskSpec* task) {
  if (vm.count("scheme")) {
    if (FindScheme(scheme) == nullptr) {
      std::string names;
      for (const std::string& n : SchemeNames()) {
        names += (names.empty() ? "" : ", ") + n;
      }
      ThrowInputError(
          program, 0, "--scheme",
          "unknown scheme '" + scheme + "', expected one of: " + names);
    }
    task->transcription.scheme = scheme;
  }
  if (vm.count("degree")) {
    if (degree < 1 || degree > 9) {
      ThrowInputError(
          program, 0, "--degree",
          "expected a Radau degree in 1..9, got " + std::to_string(degree));
    }
    task->transcription.degree = degree;
  }
  if (vm.count("knots")) task->knots = ParseKnots(program, knots);
  if (vm.count("knots") || vm.count("scheme") || vm.count("degree")) {
    const char* key = vm.count("knots")    ? "--knots"
                      : vm.count("scheme") ? "--scheme"
                                           : "--degree";
    CheckTaskFitsInMemory(*task, program, 0, key);
  }
}

TaskSpec LoadTaskArgument(const std::string& program,
                          const boost::program_options::variables_map& vm,
                          const std::string& task_name,
                          const std::string& scheme, int degree,
                          const std::string& knots) {
  if (task_name.empty()) {
    ThrowInputError(program, 0, "TASK", "expected a task file or name");
  }
  TaskSpec task = LoadTask(task_name);
  ApplyMeshOptions(program, vm, scheme, degree, knots, &task);
  return task;
}

void CheckFirstTranscription(const TaskSpec& task) {
  TranscriptionOptions check = task.transcription;
  check.knots = task.knots.front();
  const Transcription probe(task.model, check);
}

namespace {

// The result in `directory`, checked against the task's model (same name,
// state, control and contact sizes).
SolveResult ReadResultOfModel(const std::string& program,
                              const std::string& flag,
                              const std::string& directory,
                              const TaskSpec& task) {
  SolveResult result = ReadSolveResult(directory);
  const DynamicsModel& model = *task.model;
  const TrajectoryPoint& first = result.trajectory->points().front();
  const int contacts =
      model.multibody() ? model.multibody()->contact_count() : 0;
  if (result.task.model->name() != model.name() ||
      first.x.size() != model.state_size() ||
      first.u.size() != model.control_size() ||
      first.lambda.size() != 2 * contacts) {
    ThrowInputError(program, 0, flag,
                    "expected a result of model '" + model.name() + "', got '" +
                        result.task.model->name() + "' in " + directory);
  }
  return result;
}

}  // namespace

MeshWarmStart ReadWarmStart(const std::string& program, const std::string& flag,
                            const std::string& directory,
                            const TaskSpec& task) {
  const SolveResult result = ReadResultOfModel(program, flag, directory, task);
  MeshWarmStart warm(result.trajectory);
  warm.multipliers = result.multipliers;
  if (warm.multipliers != nullptr) {
    // The slack of the last converged stage at the multipliers' value.
    for (auto st = result.stages.rbegin(); st != result.stages.rend(); ++st) {
      if (st->result.converged && st->homotopy == warm.multipliers->homotopy) {
        warm.shared_slack = st->complementarity.slack;
        break;
      }
    }
  }
  return warm;
}

TaskSolution ReadSolution(const std::string& program, const std::string& flag,
                          const std::string& directory, const TaskSpec& task) {
  const SolveResult result = ReadResultOfModel(program, flag, directory, task);
  if (!result.converged || result.stages.empty()) {
    ThrowInputError(program, 0, flag,
                    "expected a converged result, got status '" +
                        result.status + "' in " + directory);
  }
  const CollocationTrajectory& trajectory = *result.trajectory;
  const std::vector<double>& times = trajectory.knot_times();
  const double duration = times.back() - times.front();
  const double expected = task.transcription.duration;
  if (std::abs(duration - expected) > 1e-9 * std::max(1.0, expected)) {
    std::ostringstream why;
    why << "expected a result over the task's horizon of " << expected
        << " s, got " << duration << " s in " << directory;
    ThrowInputError(program, 0, flag, why.str());
  }
  TaskMesh mesh = MeshOfTrajectory(trajectory);
  mesh.scheme = result.scheme;
  TaskSolution solution;
  solution.transcription = std::make_shared<const Transcription>(
      task.model, OptionsOnMesh(task, mesh));
  solution.trajectory = trajectory;
  solution.converged = true;
  solution.stages = result.stages;
  solution.converged_stage = static_cast<int>(result.stages.size()) - 1;
  solution.converged_trajectory = trajectory;
  solution.converged_multipliers = result.multipliers;
  solution.wall_time = result.wall_time;
  return solution;
}

void PrintStage(const SolveStage& st) {
  std::printf(
      "  knots %3d%s: %-28s %4d iterations, objective %.6g, "
      "max violation %.2e (NLP units), complementarity %.2e m N / %.2e N "
      "m/s, %.2f s\n",
      st.knots,
      st.homotopy > 0
          ? (" (homotopy " + std::to_string(st.homotopy) +
             (st.closing ? ", slack fixed at its target" : "") + ")")
                .c_str()
          : "",
      st.result.status.c_str(), st.result.iterations, st.result.objective,
      st.result.constraint_violation, st.complementarity.normal,
      st.complementarity.friction, st.result.wall_time);
  if (st.target_missed) {
    std::printf(
        "             target missed: slack %.2e (NLP units) above its bound "
        "after the last weight\n",
        st.complementarity.slack);
  }
  const Transcription::RowViolation& worst = st.worst_row;
  if (worst.row >= 0) {
    std::printf(
        "             largest row violation %.2e (NLP units): %s row %d at "
        "%.4f s\n",
        worst.amount, worst.key.c_str(), worst.offset, worst.time);
  }
  if (!st.slack_rows.empty()) {
    std::string rows;
    for (const Transcription::RowViolation& row : st.slack_rows) {
      char text[160];
      std::snprintf(text, sizeof(text), "%s%s row %d at %.4f s (%.0f %%)",
                    rows.empty() ? "" : ", ", row.key.c_str(), row.offset,
                    row.time, 100.0 * row.amount);
      rows += text;
    }
    std::printf("             slack held up by: %s\n", rows.c_str());
  }
  std::fflush(stdout);
}

TaskSolution SolveFromWarmStart(
    const TaskSpec& task, const MeshWarmStart& warm,
    const std::function<void(const SolveStage&)>& on_stage) {
  TranscriptionOptions last = task.transcription;
  last.knots = task.knots.back();
  const Transcription transcription(task.model, last);
  return SolveTaskOnMesh(task, meshrefine::MeshOf(transcription).mesh, warm,
                         HomotopyPlan::kLastStepThenAll, on_stage);
}

}  // namespace workbench::cli
