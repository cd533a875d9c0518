#ifndef WORKBENCH_TESTS_SUPPORT_RANDOM_STATE_H_
#define WORKBENCH_TESTS_SUPPORT_RANDOM_STATE_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "workbench/model/multibody_model.h"

namespace workbench::testing {

// Random configuration inside the position limits (angles in [-pi, pi] and
// lengths in [-1, 1] m where a coordinate is unbounded).
inline Eigen::VectorXd RandomConfiguration(const MultibodyModel& model,
                                           std::mt19937* rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const CoordinateSpec& c = model.coordinates()[i];
    const double span = c.angular ? M_PI : 1.0;
    const double lo = std::isfinite(c.lower) ? c.lower : -span;
    const double hi = std::isfinite(c.upper) ? c.upper : span;
    q[i] = std::uniform_real_distribution<double>(lo, std::max(lo, hi))(*rng);
  }
  return q;
}

// Random vector with entries uniform in [-scale, scale].
inline Eigen::VectorXd RandomVector(int n, double scale, std::mt19937* rng) {
  Eigen::VectorXd v(n);
  std::uniform_real_distribution<double> u(-scale, scale);
  for (int i = 0; i < n; ++i) v[i] = u(*rng);
  return v;
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_RANDOM_STATE_H_
