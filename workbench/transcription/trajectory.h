#ifndef WORKBENCH_TRANSCRIPTION_TRAJECTORY_H_
#define WORKBENCH_TRANSCRIPTION_TRAJECTORY_H_

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"

namespace workbench {

// Values at one knot or collocation point, in physical units.
struct TrajectoryPoint {
  double time = 0.0;  // s
  bool is_knot = false;
  bool collocated = false;
  Eigen::VectorXd x;       // state (q, v)
  Eigen::VectorXd xdot;    // state derivative (v, a); f(x, u, lambda) where
                           // the point is not collocated
  Eigen::VectorXd u;       // controls
  Eigen::VectorXd lambda;  // contact forces [lambda_perp; lambda_par], N
  Eigen::VectorXd gamma;   // slip-speed slack per contact point, m/s
};

// One sample of the continuous trajectory. `gamma` (slip-speed slack per
// contact point, m/s) is empty where the source has none (guesses).
struct TrajectorySample {
  Eigen::VectorXd x, xdot, u, lambda, gamma;
};

// A solved (or guessed) collocation trajectory: point values plus the
// scheme whose interpolant defines it between the points (thesis §3.5.3,
// eqs. 4.5.3-4.5.6 for the trapezoid).
class CollocationTrajectory {
 public:
  CollocationTrajectory(std::shared_ptr<const CollocationScheme> scheme,
                        std::vector<double> knot_times,
                        std::vector<int> degrees,
                        std::vector<std::vector<int>> segment_points,
                        std::vector<TrajectoryPoint> points, int position_size);

  const CollocationScheme& scheme() const { return *scheme_; }
  std::shared_ptr<const CollocationScheme> scheme_ptr() const {
    return scheme_;
  }
  const std::vector<double>& knot_times() const { return knot_times_; }
  const std::vector<int>& degrees() const { return degrees_; }
  const std::vector<TrajectoryPoint>& points() const { return points_; }
  // Indices into points() of each segment's points, in time order.
  const std::vector<std::vector<int>>& segment_points() const {
    return segment_points_;
  }
  int segment_count() const { return static_cast<int>(degrees_.size()); }
  int position_size() const { return position_size_; }
  double start_time() const { return knot_times_.front(); }
  double end_time() const { return knot_times_.back(); }

  // The segment containing t (the last one for t = end_time()).
  int FindSegment(double t) const;
  // The scheme's interpolant on segment `segment` at t.
  TrajectorySample Evaluate(double t) const;
  TrajectorySample EvaluateOnSegment(int segment, double t) const;

 private:
  std::shared_ptr<const CollocationScheme> scheme_;
  std::vector<double> knot_times_;
  std::vector<int> degrees_;
  std::vector<std::vector<int>> segment_points_;
  std::vector<TrajectoryPoint> points_;
  int position_size_;
};

}  // namespace workbench

#endif  // WORKBENCH_TRANSCRIPTION_TRAJECTORY_H_
