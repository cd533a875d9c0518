#include "workbench/meshrefine/replay_goal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "workbench/integrators/replay.h"

namespace workbench::meshrefine {

Eigen::MatrixXd ReplayGoalBounds(const DynamicsModel& model,
                                 const std::vector<double>& knot_times,
                                 double horizon, double growth_rate) {
  if (knot_times.size() < 2) {
    throw std::invalid_argument("ReplayGoalBounds: fewer than two knots");
  }
  if (!(horizon > 0.0) || !std::isfinite(horizon)) {
    throw std::invalid_argument("ReplayGoalBounds: horizon must be > 0 s");
  }
  const double sigma =
      std::isfinite(growth_rate) ? std::max(growth_rate, 0.0) : 0.0;
  const int nx = model.state_size();
  const int nq = model.position_size();
  const int segments = static_cast<int>(knot_times.size()) - 1;
  const double t_goal = knot_times.front() + horizon;
  // D_i (R1) on the position rows and D_j max(sigma, 1 / T_r) (R2) on
  // their velocity rows.
  const Eigen::VectorXd positions = integrators::DivergenceThresholds(model);
  Eigen::VectorXd allowance = positions;
  if (nq > 0 && nx == 2 * nq) {
    const double per_velocity = std::max(sigma, 1.0 / horizon);
    for (int j = 0; j < nq; ++j) {
      allowance[nq + j] = positions[j] * per_velocity;
    }
  }
  int before_goal = 0;  // n_r
  for (int k = 0; k < segments; ++k) before_goal += knot_times[k] < t_goal;
  Eigen::MatrixXd bounds = Eigen::MatrixXd::Constant(
      segments, nx, std::numeric_limits<double>::infinity());
  for (int k = 0; k < before_goal; ++k) {
    const double growth =
        std::exp(-sigma * std::max(t_goal - knot_times[k + 1], 0.0));
    for (int i = 0; i < nx; ++i) {
      if (std::isfinite(allowance[i])) {
        bounds(k, i) = allowance[i] * growth / before_goal;
      }
    }
  }
  return bounds;
}

}  // namespace workbench::meshrefine
