#ifndef PLOTS_STICK_FIGURE_H_
#define PLOTS_STICK_FIGURE_H_

// Stick figures of a planar multibody model (thesis Figs. 5.2a-5.6a) and
// the sampling of a trajectory table at chosen times.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "workbench/io/csv_table.h"
#include "workbench/model/multibody_model.h"

namespace workbench::plots {

// One line of a stick figure, world coordinates in m.
struct StickSegment {
  Eigen::Vector2d from, to;
  int body = -1;  // index into model.bodies()
};

// The lines of the model at configuration q (model.dof() entries), from
// PointPosition (multibody_algorithms.h): for every body, a line from its
// frame origin (its joint) to the origin of each child body (the child's
// joint) and to each of its contact points; a body with two or more
// contact points away from its origin also joins them in model order (a
// foot's sole, heel to toe); a body with none of these draws its origin
// to its centre of mass. Lines shorter than 1e-9 m are left out.
std::vector<StickSegment> StickFigureSegments(const MultibodyModel& model,
                                              const Eigen::VectorXd& q);

// `count` times from t0 to t1 inclusive, equally spaced (t0 alone for
// count 1).
std::vector<double> EquallySpacedTimes(double t0, double t1, int count);

// Linear interpolation of the columns `names` of `table` at time t, from
// the column "t" (sorted, non-decreasing); t is clamped to the table's
// span. Throws InputError naming the table and a missing column.
Eigen::VectorXd InterpolateColumns(const CsvTable& table,
                                   const std::vector<std::string>& names,
                                   double t);

// The columns of the model's positions: "q.<coordinate>" in model order.
std::vector<std::string> PositionColumns(const MultibodyModel& model);

}  // namespace workbench::plots

#endif  // PLOTS_STICK_FIGURE_H_
