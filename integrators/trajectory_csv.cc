#include "workbench/integrators/trajectory_csv.h"

#include <stdexcept>
#include <string>

#include "workbench/integrators/multibody_ode.h"

namespace workbench::integrators {
namespace {

void CheckSizes(size_t columns, const std::vector<double>& times,
                const std::vector<Eigen::VectorXd>& states) {
  if (times.size() != states.size()) {
    throw std::invalid_argument(
        "trajectory CSV: " + std::to_string(times.size()) + " times but " +
        std::to_string(states.size()) + " states");
  }
  for (size_t k = 0; k < states.size(); ++k) {
    if (static_cast<size_t>(states[k].size()) != columns) {
      throw std::invalid_argument("trajectory CSV: state " + std::to_string(k) +
                                  " has " + std::to_string(states[k].size()) +
                                  " entries, expected " +
                                  std::to_string(columns));
    }
  }
}

}  // namespace

std::vector<std::string> MultibodyCsvHeader(const MultibodyModel& model) {
  std::vector<std::string> header = {"t [s]"};
  for (int i = 0; i < model.dof(); ++i) {
    header.push_back("q." + model.coordinates()[i].name + " [" +
                     model.PositionUnit(i) + "]");
  }
  for (int i = 0; i < model.dof(); ++i) {
    header.push_back("v." + model.coordinates()[i].name + " [" +
                     model.VelocityUnit(i) + "]");
  }
  header.push_back("kinetic_energy [J]");
  header.push_back("potential_energy [J]");
  header.push_back("total_energy [J]");
  return header;
}

std::string MultibodyTrajectoryCsv(const MultibodyModel& model,
                                   const std::vector<double>& times,
                                   const std::vector<Eigen::VectorXd>& states) {
  CheckSizes(model.state_size(), times, states);
  std::string out = CsvLine(MultibodyCsvHeader(model));
  for (size_t k = 0; k < times.size(); ++k) {
    out += FormatCsvNumber(times[k]);
    for (Eigen::Index i = 0; i < states[k].size(); ++i) {
      out += ',' + FormatCsvNumber(states[k][i]);
    }
    const Energy energy = StateEnergy(model, states[k]);
    out += ',' + FormatCsvNumber(energy.kinetic);
    out += ',' + FormatCsvNumber(energy.potential);
    out += ',' + FormatCsvNumber(energy.total());
    out += '\n';
  }
  return out;
}

std::string TrajectoryCsv(const std::vector<std::string>& state_columns,
                          const std::vector<double>& times,
                          const std::vector<Eigen::VectorXd>& states) {
  CheckSizes(state_columns.size(), times, states);
  std::vector<std::string> header = {"t [s]"};
  header.insert(header.end(), state_columns.begin(), state_columns.end());
  std::string out = CsvLine(header);
  for (size_t k = 0; k < times.size(); ++k) {
    out += FormatCsvNumber(times[k]);
    for (Eigen::Index i = 0; i < states[k].size(); ++i) {
      out += ',' + FormatCsvNumber(states[k][i]);
    }
    out += '\n';
  }
  return out;
}

void WriteMultibodyTrajectoryCsv(const std::filesystem::path& path,
                                 const MultibodyModel& model,
                                 const std::vector<double>& times,
                                 const std::vector<Eigen::VectorXd>& states) {
  WriteFileAtomically(path, MultibodyTrajectoryCsv(model, times, states));
}

}  // namespace workbench::integrators
