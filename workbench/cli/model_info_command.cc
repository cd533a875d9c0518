// workbench model info FILE_OR_NAME: a model's coordinates, bodies, masses,
// contact points, limits and poses.

#include <boost/program_options.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/common/input_error.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench::cli {

namespace {

namespace po = boost::program_options;

std::string Number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// A computed value, with round-off below 1e-12 shown as 0.
double Clean(double value) { return std::abs(value) < 1e-12 ? 0.0 : value; }

std::string Pair(double x, double y) {
  std::string out = "[";
  out += Number(x);
  out += ", ";
  out += Number(y);
  out += "]";
  return out;
}

// Prints rows as left-aligned columns, the first row being the header.
void PrintTable(std::ostream& out,
                const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& row : rows) {
    if (width.size() < row.size()) width.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) {
      width[c] = std::max(width[c], row[c].size());
    }
  }
  for (const auto& row : rows) {
    std::string line = " ";
    for (size_t c = 0; c < row.size(); ++c) {
      line += " " + row[c];
      if (c + 1 < row.size())
        line += std::string(width[c] - row[c].size(), ' ');
      if (c + 1 < row.size()) line += " ";
    }
    out << line << "\n";
  }
}

void PrintModel(std::ostream& out, const MultibodyModel& model) {
  const FloorSpec& floor = model.floor();
  out << "model:        " << model.name() << "\n";
  if (!model.description().empty()) {
    out << "description:  " << model.description() << "\n";
  }
  out << "source:       " << model.source() << "\n"
      << "dof:          " << model.dof() << "\n"
      << "state size:   " << model.state_size() << "\n"
      << "actuated:     " << model.actuated_count() << "\n"
      << "gravity:      " << Number(model.gravity()) << " m/s^2 along -y\n"
      << "friction:     " << Number(model.friction()) << " (Coulomb mu)\n"
      << "floor:        height " << Number(floor.height) << " m, slope "
      << Number(floor.slope) << " rad\n"
      << "total mass:   " << Number(model.total_mass()) << " kg\n";

  out << "\ncoordinates:\n";
  std::vector<std::vector<std::string>> rows = {
      {"index", "name", "joint", "body", "position limits", "velocity limit",
       "effort limit"}};
  std::vector<int> control(model.dof(), -1);
  for (int j = 0; j < model.actuated_count(); ++j) {
    control[model.actuated_coordinates()[j]] = j;
  }
  for (int i = 0; i < model.dof(); ++i) {
    const CoordinateSpec& c = model.coordinates()[i];
    const MultibodyModel::Body& body = model.bodies()[model.coordinate_body(i)];
    rows.push_back(
        {std::to_string(i), c.name, JointTypeName(body.joint_type), body.name,
         Pair(c.lower, c.upper) + " " + model.PositionUnit(i),
         Number(c.velocity_limit) + " " + model.VelocityUnit(i),
         control[i] < 0
             ? "passive"
             : Number(c.effort_limit) + " " + model.EffortUnit(control[i])});
  }
  PrintTable(out, rows);

  out << "\nbodies:\n";
  rows = {
      {"name", "parent", "joint", "mass (kg)", "inertia (kg m^2)", "com (m)"}};
  for (const MultibodyModel::Body& body : model.bodies()) {
    rows.push_back(
        {body.name,
         body.parent < 0 ? "world" : model.bodies()[body.parent].name,
         body.joint_name + " (" + JointTypeName(body.joint_type) + ")",
         Number(body.mass), Number(body.inertia),
         Pair(body.com.x(), body.com.y())});
  }
  PrintTable(out, rows);

  const MultibodyModel::Pose* first =
      model.poses().empty() ? nullptr : &model.poses().front();
  const Eigen::VectorXd q =
      first != nullptr ? first->q : Eigen::VectorXd::Zero(model.dof());
  const Eigen::VectorXd qd =
      first != nullptr ? first->qd : Eigen::VectorXd::Zero(model.dof());
  const std::string at =
      first != nullptr ? "pose '" + first->name + "'" : "q = 0";

  out << "\ncontact points:\n";
  if (model.contact_count() == 0) {
    out << "  (none)\n";
  } else {
    const Eigen::VectorXd gap = Gap<double>(model, q);
    rows = {{"name", "body", "position (m)", "above floor at " + at + " (m)"}};
    for (int k = 0; k < model.contact_count(); ++k) {
      const MultibodyModel::ContactPoint& p = model.contacts()[k];
      rows.push_back({p.name, model.bodies()[p.body].name,
                      Pair(p.position.x(), p.position.y()),
                      Number(Clean(gap[k]))});
    }
    PrintTable(out, rows);
  }

  out << "\nposes:\n";
  if (model.poses().empty()) out << "  (none)\n";
  for (const MultibodyModel::Pose& pose : model.poses()) {
    std::string positions;
    std::string velocities;
    for (int i = 0; i < model.dof(); ++i) {
      const std::string name = model.coordinates()[i].name;
      positions += (i ? ", " : "") + name + " = " + Number(pose.q[i]) + " " +
                   model.PositionUnit(i);
      if (pose.qd[i] != 0.0) {
        velocities += (velocities.empty() ? "" : ", ") + name + " = " +
                      Number(pose.qd[i]) + " " + model.VelocityUnit(i);
      }
    }
    out << "  " << pose.name << ": q: " << positions << "\n";
    if (!velocities.empty()) {
      out << "  " << std::string(pose.name.size(), ' ') << "  v: " << velocities
          << "\n";
    }
  }

  const Eigen::Vector2d com = CenterOfMass<double>(model, q);
  const double kinetic = KineticEnergy<double>(model, q, qd);
  const double potential = PotentialEnergy<double>(model, q);
  out << "\nat " << at << ":\n"
      << "  center of mass:    " << Pair(Clean(com.x()), Clean(com.y()))
      << " m\n"
      << "  kinetic energy:    " << Number(Clean(kinetic)) << " J\n"
      << "  potential energy:  " << Number(Clean(potential))
      << " J (m g y, y = 0)\n"
      << "  total energy:      " << Number(Clean(kinetic + potential))
      << " J\n";
}

}  // namespace

int RunModelInfo(const std::string& program,
                 const std::vector<std::string>& args) {
  const std::string synopsis = program + " FILE_OR_NAME [--help]";
  po::options_description visible("options");
  visible.add_options()("help,h", "print this help and exit");
  const po::variables_map vm = ParseCommandLine(
      program, args, visible, "model", po::value<std::string>(), synopsis);
  if (vm.count("help")) {
    std::string names;
    for (const std::string& n : ShippedModelNames()) {
      names += (names.empty() ? "" : ", ") + n;
    }
    PrintHelp("usage: " + synopsis +
                  "\n"
                  "\nPrints a model's coordinates, bodies, masses, contact "
                  "points, limits and poses.\nFILE_OR_NAME is a model file or "
                  "the name of a shipped model (" +
                  names + ").\n\n",
              visible);
    return kExitOk;
  }
  if (!vm.count("model")) {
    ThrowInputError(program, 0, "FILE_OR_NAME",
                    "missing argument, expected: " + synopsis);
  }
  const std::shared_ptr<const MultibodyModel> model =
      LoadModel(vm["model"].as<std::string>());
  PrintModel(std::cout, *model);
  return kExitOk;
}

}  // namespace workbench::cli
