#ifndef WORKBENCH_TESTS_SUPPORT_EXACT_TRAJECTORY_H_
#define WORKBENCH_TESTS_SUPPORT_EXACT_TRAJECTORY_H_

// Collocation trajectories built from closed-form solutions, for tests that
// measure errors against an exactly known plan.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/transcription/trajectory.h"

namespace workbench::testing {

// An exact solution sampled at every point of `segments` uniform segments of
// `scheme_name` (of `degree`, for Radau) on [0, duration]: state(t) = (q, v),
// accel(t) = a, control u(t), contact forces `lambda` (zero when empty).
template <typename State, typename Accel, typename Control>
CollocationTrajectory ExactTrajectory(const std::string& scheme_name,
                                      int segments, double duration,
                                      int position_size, int contacts,
                                      State state, Accel accel, Control control,
                                      Eigen::VectorXd lambda = {},
                                      int degree = 1) {
  auto scheme = FindScheme(scheme_name);
  std::vector<double> knot_times;
  std::vector<int> degrees;
  std::vector<std::vector<int>> segment_points;
  std::vector<TrajectoryPoint> points;
  auto add = [&](double t, bool knot) {
    TrajectoryPoint p;
    p.time = t;
    p.is_knot = knot;
    p.collocated = true;
    p.x = state(t);
    p.xdot.resize(p.x.size());
    p.xdot << p.x.tail(position_size), accel(t);
    p.u = control(t);
    p.lambda = lambda.size() > 0 ? lambda : Eigen::VectorXd::Zero(2 * contacts);
    p.gamma = Eigen::VectorXd::Zero(contacts);
    points.push_back(p);
    return static_cast<int>(points.size()) - 1;
  };
  const double h = duration / segments;
  int previous = add(0.0, true);
  for (int s = 0; s < segments; ++s) {
    const double t0 = s * h;
    std::vector<int> ids = {previous};
    const std::vector<CollocationPoint> pts = scheme->Points(degree);
    for (size_t i = 1; i + 1 < pts.size(); ++i) {
      ids.push_back(add(t0 + pts[i].tau * h, false));
    }
    previous = add(s + 1 == segments ? duration : t0 + h, true);
    ids.push_back(previous);
    segment_points.push_back(ids);
    knot_times.push_back(t0);
    degrees.push_back(degree);
  }
  knot_times.push_back(duration);
  return CollocationTrajectory(scheme, knot_times, degrees, segment_points,
                               points, position_size);
}

// The block move's exact solution q = 3 t^2 - 2 t^3 (m), u = qdd = 6 - 12 t
// on [0, 1] s (the double integrator, double_integrator.h).
inline CollocationTrajectory ExactBlockMove(const std::string& scheme,
                                            int segments, int degree = 1) {
  return ExactTrajectory(
      scheme, segments, 1.0, 1, 0,
      [](double t) {
        return Eigen::Vector2d(3 * t * t - 2 * t * t * t, 6 * t - 6 * t * t);
      },
      [](double t) { return Eigen::VectorXd::Constant(1, 6 - 12 * t); },
      [](double t) { return Eigen::VectorXd::Constant(1, 6 - 12 * t); }, {},
      degree);
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_EXACT_TRAJECTORY_H_
