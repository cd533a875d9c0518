#ifndef INTEGRATORS_TRAJECTORY_CSV_H_
#define INTEGRATORS_TRAJECTORY_CSV_H_

// State trajectories as CSV (RFC 4180 quoting, LF line ends): one header
// line naming every column with its unit in brackets, then one row per
// sample, numbers with 17 significant digits so that every double reads
// back exactly (IEEE 754-2008, section 5.12.2). Files are written
// atomically: to "<path>.tmp", then renamed over <path> (POSIX rename(2)
// replaces the target atomically), so a crash never leaves a partial file.
// The number format and the atomic write are FormatCsvNumber and
// WriteFileAtomically of workbench/common/file_output.h.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "workbench/common/file_output.h"
#include "workbench/model/multibody_model.h"

namespace workbench::integrators {

// Header of a multibody trajectory: "t [s]", "q.<coordinate> [rad|m]"...,
// "v.<coordinate> [rad/s|m/s]"..., "kinetic_energy [J]",
// "potential_energy [J]", "total_energy [J]".
std::vector<std::string> MultibodyCsvHeader(const MultibodyModel& model);

// CSV text of states[k] = (q, qd) at times[k], with the energies of
// StateEnergy (multibody_ode.h) in the last three columns.
std::string MultibodyTrajectoryCsv(const MultibodyModel& model,
                                   const std::vector<double>& times,
                                   const std::vector<Eigen::VectorXd>& states);

// CSV text of any trajectory: column "t [s]" then `state_columns` (one per
// state entry, each naming its unit, e.g. "x [m]").
std::string TrajectoryCsv(const std::vector<std::string>& state_columns,
                          const std::vector<double>& times,
                          const std::vector<Eigen::VectorXd>& states);

// MultibodyTrajectoryCsv written with WriteFileAtomically
// (workbench/common/file_output.h): throws InputError, leaving nothing
// behind, when the directory of `path` does not exist.
void WriteMultibodyTrajectoryCsv(const std::filesystem::path& path,
                                 const MultibodyModel& model,
                                 const std::vector<double>& times,
                                 const std::vector<Eigen::VectorXd>& states);

}  // namespace workbench::integrators

#endif  // INTEGRATORS_TRAJECTORY_CSV_H_
