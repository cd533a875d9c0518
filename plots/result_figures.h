#ifndef PLOTS_RESULT_FIGURES_H_
#define PLOTS_RESULT_FIGURES_H_

// The figures of one result folder (thesis ch. 5 and Appendix E):
//   stick_frames       8 equally spaced frames of the motion from dense.csv,
//                      cobalt blue to raspberry red over time, the floor,
//                      the start line x = 0 and the goal line (Figs.
//                      5.2a-5.6a)
//   motion.gif         the whole motion, about 25 frames per second of
//                      motion time, played in real time
//   contact_modes      mode of every contact point over time (Fig. 5.1b),
//                      dashed lines at the phase boundaries of its schedule
//   contact_forces     ground reaction forces: per foot (sum over its
//                      points) and per point, normal and tangential (Fig.
//                      E.5)
//   positions, velocities, controls   q, v, u over time, one panel per
//                      unit (Figs. E.2-E.4)
//   collocation_error  errors.csv per segment: eta per state row, one panel
//                      per unit and row kind; errors_<family> for its other
//                      column families (relative_eta, max_residual, ...)
//   replay_drift       replay.csv over time, one panel per unit
//   rollout_drift      rollout.csv (open loop on a compliant ground), same
//   refinement         refinement.csv per pass
// Lines are the dense interpolant, dots the knot and collocation points.
// No panel mixes units.

#include <string>
#include <vector>

#include "workbench/contact/mode_schedule.h"
#include "workbench/plots/figure.h"
#include "workbench/plots/result_data.h"

namespace workbench::plots {

struct ResultFigureOptions {
  int stick_frames = 8;
  double animation_rate = 25.0;  // frames per second of motion time
  bool animation = true;         // write motion.gif
  ModeScheduleOptions modes;     // contact_modes; contact_forces its thresholds
};

// Every figure the result has data for; a note in `notes` for each one
// left out and why.
std::vector<Figure> ResultFigures(const ResultData& result,
                                  const ResultFigureOptions& options,
                                  std::vector<std::string>* notes);

// The single figures (each needs the tables it draws from).
Figure StickFramesFigure(const ResultData& result, int frames);
Figure AnimationFigure(const ResultData& result, double frames_per_second);
// The modes' spans per point and the phase boundaries of their schedule
// (workbench/contact/mode_schedule.h) as vertical lines.
Figure ContactModesFigure(const ResultData& result,
                          const ModeScheduleOptions& options);
Figure ContactForcesFigure(const ResultData& result,
                           const ContactModeThresholds& thresholds);
// Columns "<prefix>.<name>" of dense.csv over time, one panel per unit.
Figure TimeSeriesFigure(const ResultData& result, const std::string& prefix,
                        const std::string& name, const std::string& title);
// errors.csv: one figure per family of columns, "collocation_error" for
// eta.*, "errors_<family>" for the others (relative_eta, max_residual...).
std::vector<Figure> ErrorTableFigures(const ResultData& result);
Figure ReplayDriftFigure(const ResultData& result);
Figure RolloutDriftFigure(const ResultData& result);
Figure RefinementFigure(const ResultData& result);

// Label of a quantity by its unit: "m" -> "position [m]", "rad/s" ->
// "angular velocity [rad/s]", "N m" -> "torque [N m]"...; `fallback` with
// the unit otherwise, "[1]" for an empty unit.
std::string QuantityLabel(const std::string& unit, const std::string& fallback);

}  // namespace workbench::plots

#endif  // PLOTS_RESULT_FIGURES_H_
