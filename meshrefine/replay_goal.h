#ifndef MESHREFINE_REPLAY_GOAL_H_
#define MESHREFINE_REPLAY_GOAL_H_

// A refinement goal on the prescribed-force replay (integrators/replay.h):
// the whole-horizon replay from the plan's initial state shall stay within
// D_i of the plan (1 cm on rows in m, 1 degree on rows in rad:
// integrators::DivergenceThresholds) for `horizon` T_r seconds.
//
// Error model. Segment k's local defect d_k (the knot-restarted replay's
// drift, which eta_k of collocation_error.h bounds) is amplified by the
// replay's own dynamics at their growth rate sigma
// (integrators::MeasureReplayGrowth, 1/s); at t_0 + T_r it has grown to at
// most d_k e^(sigma (t_0 + T_r - t_k+1)). Sharing the allowance D equally
// among the n_r segments that start before t_0 + T_r gives the bound
//
//   eta_k,i <= b_k,i = D_i e^(-sigma max(t_0 + T_r - t_k+1, 0)) / n_r    (R1)
//
// on every position row i. A velocity error dv displaces a position by
// about dv / sigma along a growing mode (dv T_r without growth), so a
// velocity row (state row nq + j, j a position row, when the state is
// [q; v]) gets the bound of position row j with
//
//   D_nq+j = D_j max(sigma, 1 / T_r).                                   (R2)
//
// Segments starting at or after t_0 + T_r, and rows without a threshold,
// are unbounded (infinity). The model is conservative: the defects are
// summed as if all grew along the fastest mode from the ends of their
// segments. The goal is judged on the replay itself (the refine loop in
// refine_loop.h stops when the measured replay stays within D for T_r);
// R1-R2 only say where the knots go while it does not.

#include <Eigen/Core>
#include <vector>

#include "workbench/model/dynamics_model.h"

namespace workbench::meshrefine {

// b_k,i of R1-R2: one row per segment of `knot_times` (s, increasing, at
// least two), one column per state row of `model`. `horizon` T_r > 0 (s)
// from knot_times.front(); `growth_rate` sigma (1/s), a NaN or a negative
// rate taken as 0. Throws std::invalid_argument for fewer than two knots
// or a horizon that is not positive and finite.
Eigen::MatrixXd ReplayGoalBounds(const DynamicsModel& model,
                                 const std::vector<double>& knot_times,
                                 double horizon, double growth_rate);

}  // namespace workbench::meshrefine

#endif  // MESHREFINE_REPLAY_GOAL_H_
