// workbench simulate FILE_OR_NAME --out DIR: integrates a model's passive
// dynamics (no actuation, no contact forces) with CVODE and writes the
// sampled states as CSV plus a summary.

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/integrators/multibody_ode.h"
#include "workbench/integrators/trajectory_csv.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_model.h"

namespace workbench::cli {

namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;
using integrators::CvodeOptions;
using integrators::IntegrationResult;

// At most this many output samples (a bound on memory and file size).
constexpr double kMaxSamples = 1e7;

std::string Number(double value) { return FormatSignificant(value, 10); }

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (const std::string& item : items) {
    joined += (joined.empty() ? "" : ", ") + item;
  }
  return joined.empty() ? "(none)" : joined;
}

// A finite number from the whole of `text`, else InputError naming `option`.
double ParseNumber(const std::string& program, const std::string& option,
                   const std::string& text, const std::string& expected) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE ||
      !std::isfinite(value)) {
    ThrowInputError(program, 0, option,
                    "expected " + expected + ", got '" + text + "'");
  }
  return value;
}

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(" \t");
  return text.substr(begin, end - begin + 1);
}

// Applies one --init option (comma-separated items, left to right) to
// (q, qd): a pose name, COORD=VALUE (rad or m) or v:COORD=VALUE (rad/s or
// m/s).
void ApplyInit(const std::string& program, const MultibodyModel& model,
               const std::string& spec, Eigen::VectorXd* q,
               Eigen::VectorXd* qd) {
  const std::string option = "--init";
  std::vector<std::string> coordinate_names;
  for (const CoordinateSpec& c : model.coordinates()) {
    coordinate_names.push_back(c.name);
  }
  std::vector<std::string> pose_names;
  for (const MultibodyModel::Pose& p : model.poses()) {
    pose_names.push_back(p.name);
  }
  std::stringstream items(spec);
  std::string raw;
  bool any = false;
  while (std::getline(items, raw, ',')) {
    any = true;
    const std::string item = Trim(raw);
    if (item.empty()) {
      ThrowInputError(program, 0, option,
                      "expected comma-separated items POSE, COORD=VALUE or "
                      "v:COORD=VALUE, got an empty item in '" +
                          spec + "'");
    }
    const size_t equals = item.find('=');
    if (equals == std::string::npos) {
      const MultibodyModel::Pose* pose = model.FindPose(item);
      if (pose == nullptr) {
        ThrowInputError(program, 0, option,
                        "expected a pose of model '" + model.name() + "' (" +
                            Join(pose_names) + ") or COORD=VALUE, got '" +
                            item + "'");
      }
      *q = pose->q;
      *qd = pose->qd;
      continue;
    }
    std::string name = Trim(item.substr(0, equals));
    const std::string value_text = Trim(item.substr(equals + 1));
    const bool velocity = name.rfind("v:", 0) == 0;
    if (velocity) name = Trim(name.substr(2));
    const int i = model.FindCoordinate(name);
    if (i < 0) {
      ThrowInputError(program, 0, option,
                      "expected a coordinate of model '" + model.name() +
                          "' (" + Join(coordinate_names) + "), got '" + name +
                          "' in '" + item + "'");
    }
    const std::string unit =
        velocity ? model.VelocityUnit(i) : model.PositionUnit(i);
    const std::optional<double> value = ParsePiExpression(value_text);
    if (!value) {
      ThrowInputError(program, 0, option,
                      "expected a finite number or pi expression (" + unit +
                          ") for " + (velocity ? "v:" : "") + name + ", got '" +
                          value_text + "'");
    }
    (velocity ? *qd : *q)[i] = *value;
  }
  if (!any) {
    ThrowInputError(program, 0, option,
                    "expected POSE, COORD=VALUE or v:COORD=VALUE, got ''");
  }
}

std::string Usage(const std::string& program) {
  return "usage: " + program +
         " FILE_OR_NAME --out DIR [--time T] [--init SPEC]... [--rate HZ]\n"
         "       [--method bdf|adams] [--rtol R] [--atol A] [--help]\n";
}

struct Energies {
  double initial = 0.0;        // J
  double last = 0.0;           // J
  double max_deviation = 0.0;  // J, max_k |E(t_k) - E(t_0)|
};

Energies TrajectoryEnergies(const MultibodyModel& model,
                            const IntegrationResult& result) {
  Energies e;
  if (result.states.empty()) return e;
  e.initial = integrators::StateEnergy(model, result.states.front()).total();
  e.last = e.initial;
  for (const Eigen::VectorXd& x : result.states) {
    e.last = integrators::StateEnergy(model, x).total();
    e.max_deviation = std::max(e.max_deviation, std::abs(e.last - e.initial));
  }
  return e;
}

// The checked command line of `simulate`.
struct SimulateRequest {
  fs::path out_dir;
  double duration = 0.0;  // s
  double rate = 0.0;      // Hz
  std::string method;     // bdf | adams
  CvodeOptions options;
};

po::options_description SimulateFlags() {
  po::options_description visible("options");
  po::options_description_easy_init add = visible.add_options();
  add("out", po::value<std::string>(),
      "output directory (created if needed), required");
  add("time", po::value<std::string>()->default_value("2"),
      "duration T in s, > 0");
  add("init", po::value<std::vector<std::string>>()->composing(),
      "initial state: comma-separated POSE, COORD=VALUE (rad or m) or "
      "v:COORD=VALUE (rad/s or m/s), applied left to right; repeatable. "
      "Default: the model's first pose, else zeros");
  add("rate", po::value<std::string>()->default_value("100"),
      "output samples per second, in Hz, > 0");
  add("method", po::value<std::string>()->default_value("bdf"),
      "CVODE method: bdf (stiff) or adams (non-stiff)");
  add("rtol", po::value<std::string>()->default_value("1e-8"),
      "relative tolerance, in (0, 1)");
  add("atol", po::value<std::string>()->default_value("1e-10"),
      "absolute tolerance (rad, m, rad/s, m/s), > 0");
  add("help,h", "print this help and exit");
  return visible;
}

// Every option checked, before anything is written.
SimulateRequest CheckSimulateOptions(const std::string& program,
                                     const po::variables_map& vm) {
  // Everything is checked before anything is written.
  if (!vm.count("model")) {
    ThrowInputError(program, 0, "FILE_OR_NAME",
                    "missing argument, expected: " + program +
                        " FILE_OR_NAME --out DIR [options]");
  }
  if (!vm.count("out") || vm["out"].as<std::string>().empty()) {
    ThrowInputError(program, 0, "--out",
                    "missing option, expected --out DIR (output directory)");
  }
  SimulateRequest r;
  r.out_dir = vm["out"].as<std::string>();
  r.duration = ParseNumber(program, "--time", vm["time"].as<std::string>(),
                           "a positive duration in s");
  if (!(r.duration > 0.0)) {
    ThrowInputError(program, 0, "--time",
                    "expected a positive duration in s, got " +
                        vm["time"].as<std::string>());
  }
  r.rate = ParseNumber(program, "--rate", vm["rate"].as<std::string>(),
                       "a positive sample rate in Hz");
  if (!(r.rate > 0.0)) {
    ThrowInputError(program, 0, "--rate",
                    "expected a positive sample rate in Hz, got " +
                        vm["rate"].as<std::string>());
  }
  if (r.duration * r.rate > kMaxSamples) {
    ThrowInputError(program, 0, "--rate",
                    "expected at most " + Number(kMaxSamples) +
                        " samples in total (--time * --rate), got " +
                        Number(r.duration * r.rate));
  }
  r.method = vm["method"].as<std::string>();
  const auto found = integrators::MethodNames().Find(r.method);
  if (!found.has_value()) {
    ThrowInputError(program, 0, "--method",
                    "expected bdf or adams, got '" + r.method + "'");
  }
  r.options.method = *found;
  r.options.rtol = ParseNumber(program, "--rtol", vm["rtol"].as<std::string>(),
                               "a relative tolerance in (0, 1)");
  if (!(r.options.rtol > 0.0 && r.options.rtol < 1.0)) {
    ThrowInputError(program, 0, "--rtol",
                    "expected a relative tolerance in (0, 1), got " +
                        vm["rtol"].as<std::string>());
  }
  r.options.atol = ParseNumber(program, "--atol", vm["atol"].as<std::string>(),
                               "a positive absolute tolerance");
  if (!(r.options.atol > 0.0)) {
    ThrowInputError(program, 0, "--atol",
                    "expected a positive absolute tolerance, got " +
                        vm["atol"].as<std::string>());
  }
  std::string why;
  if (!r.options.IsValid(&why)) ThrowInputError(program, 0, "", why);

  return r;
}

// The model's first pose (else zeros), then every --init item in order;
// returns how the state was made, for summary.txt.
std::string InitialState(const std::string& program,
                         const MultibodyModel& model,
                         const po::variables_map& vm, Eigen::VectorXd* q,
                         Eigen::VectorXd* qd) {
  *q = Eigen::VectorXd::Zero(model.dof());
  *qd = Eigen::VectorXd::Zero(model.dof());
  std::string init_description = "zeros";
  if (!model.poses().empty()) {
    *q = model.poses().front().q;
    *qd = model.poses().front().qd;
    init_description = "pose " + model.poses().front().name;
  }
  if (vm.count("init")) {
    init_description += " then";
    for (const std::string& spec : vm["init"].as<std::vector<std::string>>()) {
      ApplyInit(program, model, spec, q, qd);
      init_description += " [" + spec + "]";
    }
  }
  return init_description;
}

// summary.txt: the settings, CVODE's statistics and the energy drift.
std::string SummaryText(const MultibodyModel& model, const SimulateRequest& r,
                        const std::string& init_description,
                        size_t requested_samples,
                        const IntegrationResult& result, const Energies& energy,
                        double drift) {
  std::ostringstream summary;
  summary << "model = " << model.name() << "\n"
          << "source = " << model.source() << "\n"
          << "initial state = " << init_description << "\n"
          << "method = " << r.method << "\n"
          << "rtol [-] = " << Number(r.options.rtol) << "\n"
          << "atol [rad, m, rad/s, m/s] = " << Number(r.options.atol) << "\n"
          << "duration [s] = " << Number(r.duration) << "\n"
          << "rate [Hz] = " << Number(r.rate) << "\n"
          << "samples = " << result.times.size() << "\n"
          << "requested samples = " << requested_samples << "\n"
          << "reached time [s] = " << Number(result.reached_time) << "\n"
          << "cvode status = " << integrators::StatusName(result.status)
          << "\n";
  if (!result.ok()) summary << "cvode message = " << result.message << "\n";
  summary << "steps = " << result.steps << "\n"
          << "rhs evaluations = " << result.rhs_evaluations << "\n"
          << "jacobian evaluations = " << result.jacobian_evaluations << "\n"
          << "initial total energy [J] = " << Number(energy.initial) << "\n"
          << "final total energy [J] = " << Number(energy.last) << "\n"
          << "max energy deviation [J] = " << Number(energy.max_deviation)
          << "\n"
          << "relative energy drift [-] = " << Number(drift) << "\n";
  return summary.str();
}

}  // namespace

int RunSimulate(const std::string& program,
                const std::vector<std::string>& args) {
  const po::options_description visible = SimulateFlags();
  const po::variables_map vm = ParseCommandLine(
      program, args, visible, "model", po::value<std::string>(),
      program + " FILE_OR_NAME --out DIR [options] (see --help)");
  if (vm.count("help")) {
    PrintHelp(Usage(program) +
                  "\nIntegrates the passive dynamics (zero torque, no contact "
                  "force) of a model with\nCVODE and writes DIR/states.csv "
                  "(t, q, v, energies, with units) and\nDIR/summary.txt; the "
                  "relative energy drift there is max_k |E(t_k) - E(0)| / "
                  "|E(0)|.\nFILE_OR_NAME is a model file or a shipped model (" +
                  Join(ShippedModelNames()) +
                  ").\n"
                  "Exit codes: 0 success, 2 bad input (nothing written), 3 "
                  "CVODE failed (what was\nintegrated is still written).\n\n",
              visible);
    return kExitOk;
  }

  const SimulateRequest r = CheckSimulateOptions(program, vm);
  const std::shared_ptr<const MultibodyModel> model =
      LoadModel(vm["model"].as<std::string>());
  Eigen::VectorXd q, qd;
  const std::string init_description =
      InitialState(program, *model, vm, &q, &qd);
  std::error_code error;
  if (fs::exists(r.out_dir, error) && !fs::is_directory(r.out_dir, error)) {
    ThrowInputError(
        program, 0, "--out",
        "expected a directory, got the file '" + r.out_dir.string() + "'");
  }

  // Integrate.
  const std::vector<double> times =
      integrators::UniformOutputTimes(0.0, r.duration, r.rate);
  const integrators::OdeSystem system = integrators::MakeMultibodyOde(model);
  const IntegrationResult result = integrators::Integrate(
      system, integrators::MultibodyState(q, qd), times, r.options);

  // Write.
  fs::create_directories(r.out_dir, error);
  if (error) {
    ThrowInputError(program, 0, "--out",
                    "cannot create directory '" + r.out_dir.string() +
                        "': " + error.message());
  }
  const fs::path csv_path = r.out_dir / "states.csv";
  const fs::path summary_path = r.out_dir / "summary.txt";
  integrators::WriteMultibodyTrajectoryCsv(csv_path, *model, result.times,
                                           result.states);
  const Energies energy = TrajectoryEnergies(*model, result);
  const double drift = energy.initial != 0.0
                           ? energy.max_deviation / std::abs(energy.initial)
                           : std::nan("");
  WriteFileAtomically(summary_path,
                      SummaryText(*model, r, init_description, times.size(),
                                  result, energy, drift));

  std::cout << model->name() << ": " << result.times.size() << " samples over "
            << Number(result.reached_time) << " s, CVODE "
            << integrators::StatusName(result.status) << " (" << result.steps
            << " steps, " << result.rhs_evaluations << " rhs evaluations)\n"
            << "total energy " << Number(energy.initial) << " J -> "
            << Number(energy.last) << " J, relative drift " << Number(drift)
            << "\n"
            << "wrote " << csv_path.string() << "\n"
            << "wrote " << summary_path.string() << "\n";
  if (!result.ok()) {
    std::cerr << "error: CVODE failed: " << result.message << "\n";
    return kExitSolverFailure;
  }
  return kExitOk;
}

}  // namespace workbench::cli
