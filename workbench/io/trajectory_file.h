#ifndef WORKBENCH_IO_TRAJECTORY_FILE_H_
#define WORKBENCH_IO_TRAJECTORY_FILE_H_

// The trajectory schema of a result folder, writer and reader side by side.
//
// trajectory.csv: every point of the collocation trajectory once, in time
// order (a knot shared by two segments appears as the start of the later
// one, the final knot at the end of the last segment; a phase boundary knot
// of a scheduled plan is two points, the earlier segment's end copy, e.g.
// with v- before an impact, and the later one's start copy: two knot rows
// at one time, each with its segment). Columns, found by
// name (workbench/io/csv_table.h):
//   t [s], point (knot | collocation), segment,
//   the states (StateNames, StateUnits), then
//   mechanical models: a.<coordinate> [rad/s^2 | m/s^2] (the accelerations);
//   first-order models: xdot.<state> [<unit>/s],
//   the controls (ControlNames, ControlUnits), and per contact point c:
//   lambda_n.c [N], lambda_t.c [N], gamma.c [m/s], gap.c [m], slip.c [m/s].
// dense.csv: the scheme's interpolant sampled uniformly within each segment;
// the same columns without point, segment and gamma.
// Numbers have 17 significant digits (FormatCsvNumber): they read back
// exactly.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/transcription/trajectory.h"

namespace workbench {

// Header of trajectory.csv (`points` true) or dense.csv (false).
std::vector<std::string> TrajectoryCsvHeader(const DynamicsModel& model,
                                             bool points);

// trajectory.csv text of `trajectory`.
std::string TrajectoryPointsCsv(const DynamicsModel& model,
                                const CollocationTrajectory& trajectory);

// dense.csv text: `samples_per_segment` samples per segment (and the final
// time), evaluated by the scheme's interpolant.
std::string TrajectoryDenseCsv(const DynamicsModel& model,
                               const CollocationTrajectory& trajectory,
                               int samples_per_segment);

// DIR/trajectory.csv and DIR/dense.csv, each written atomically.
void WriteTrajectoryFiles(const DynamicsModel& model,
                          const CollocationTrajectory& trajectory,
                          const std::filesystem::path& directory,
                          int samples_per_segment);

// Reads a trajectory.csv of `model` back into the collocation trajectory of
// `scheme`. Each segment's points are its rows plus the next segment's first
// row; its degree is the one whose scheme points (CollocationScheme::Points)
// match that count, and the rows' times must sit at the scheme's tau within
// 1e-9 of the segment length. The state derivative of a point is (v, a)
// (mechanical models) or the xdot columns (first-order models). Throws
// InputError naming the file, line and column for a missing column, a
// non-finite number, or rows that do not fit the scheme.
CollocationTrajectory ReadTrajectoryPoints(
    const std::string& path, const DynamicsModel& model,
    std::shared_ptr<const CollocationScheme> scheme);

// As ReadTrajectoryPoints for trajectory.csv text; `source` names it in
// messages.
CollocationTrajectory ParseTrajectoryPoints(
    std::string_view text, const std::string& source,
    const DynamicsModel& model,
    std::shared_ptr<const CollocationScheme> scheme);

// The knot rows of a trajectory.csv: times (s) and samples (x, u, lambda;
// xdot left empty). Throws InputError (key `key` for an unreadable file or
// fewer than two knots) as ReadTrajectoryPoints.
struct KnotSamples {
  std::vector<double> times;
  std::vector<TrajectorySample> samples;
};
KnotSamples ReadKnotSamples(const std::string& path, const DynamicsModel& model,
                            const std::string& key);

}  // namespace workbench

#endif  // WORKBENCH_IO_TRAJECTORY_FILE_H_
