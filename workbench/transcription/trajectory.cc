#include "workbench/transcription/trajectory.h"

#include <algorithm>
#include <stdexcept>

namespace workbench {

CollocationTrajectory::CollocationTrajectory(
    std::shared_ptr<const CollocationScheme> scheme,
    std::vector<double> knot_times, std::vector<int> degrees,
    std::vector<std::vector<int>> segment_points,
    std::vector<TrajectoryPoint> points, int position_size)
    : scheme_(std::move(scheme)),
      knot_times_(std::move(knot_times)),
      degrees_(std::move(degrees)),
      segment_points_(std::move(segment_points)),
      points_(std::move(points)),
      position_size_(position_size) {
  if (knot_times_.size() != degrees_.size() + 1 ||
      segment_points_.size() != degrees_.size()) {
    throw std::invalid_argument("CollocationTrajectory: inconsistent mesh");
  }
}

int CollocationTrajectory::FindSegment(double t) const {
  auto it = std::upper_bound(knot_times_.begin(), knot_times_.end(), t);
  int segment = static_cast<int>(it - knot_times_.begin()) - 1;
  return std::clamp(segment, 0, segment_count() - 1);
}

TrajectorySample CollocationTrajectory::Evaluate(double t) const {
  return EvaluateOnSegment(FindSegment(t), t);
}

namespace {

// sum_i value_i X_i + h sum_i derivative_i Xdot_i + h^2 sum_i second_i A_i
// on rows [row, row + n) of the point vectors.
Eigen::VectorXd Combine(const PointCombination& c,
                        const std::vector<const TrajectoryPoint*>& pts,
                        double h, int value_row, int rate_row, int accel_row,
                        int n) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  for (size_t i = 0; i < pts.size(); ++i) {
    if (i < c.value.size() && c.value[i] != 0.0) {
      out += c.value[i] * pts[i]->x.segment(value_row, n);
    }
    if (i < c.derivative.size() && c.derivative[i] != 0.0) {
      out += h * c.derivative[i] * pts[i]->xdot.segment(rate_row, n);
    }
    if (i < c.second.size() && c.second[i] != 0.0) {
      out += h * h * c.second[i] * pts[i]->xdot.segment(accel_row, n);
    }
  }
  return out;
}

}  // namespace

TrajectorySample CollocationTrajectory::EvaluateOnSegment(int segment,
                                                          double t) const {
  const double t0 = knot_times_[segment];
  const double h = knot_times_[segment + 1] - t0;
  const double tau = (t - t0) / h;
  const int degree = degrees_[segment];
  std::vector<const TrajectoryPoint*> pts;
  for (int i : segment_points_[segment]) pts.push_back(&points_[i]);
  const TrajectoryPoint& first = *pts.front();
  const int nx = static_cast<int>(first.x.size());
  const StateInterpolation s = scheme_->InterpolateState(tau, degree);
  TrajectorySample sample;
  sample.x.resize(nx);
  sample.xdot.resize(nx);
  const int nq = position_size_;
  if (nq > 0) {
    // q rows from (q, v, a); v rows from (v, a).
    sample.x.head(nq) = Combine(s.position, pts, h, 0, 0, nq, nq);
    sample.x.tail(nq) = Combine(s.velocity, pts, h, nq, nq, nq, nq);
    sample.xdot.head(nq) = Combine(s.position_rate, pts, h, 0, 0, nq, nq) / h;
    sample.xdot.tail(nq) = Combine(s.velocity_rate, pts, h, nq, nq, nq, nq) / h;
  } else {
    sample.x = Combine(s.position, pts, h, 0, 0, 0, nx);
    sample.xdot = Combine(s.position_rate, pts, h, 0, 0, 0, nx) / h;
  }
  const std::vector<double> w = scheme_->InterpolateControl(tau, degree);
  sample.u = Eigen::VectorXd::Zero(first.u.size());
  sample.lambda = Eigen::VectorXd::Zero(first.lambda.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    sample.u += w[i] * pts[i]->u;
    sample.lambda += w[i] * pts[i]->lambda;
  }
  // The slip-speed slack like the forces, where every point has it.
  const Eigen::Index nc = first.gamma.size();
  if (nc > 0 && std::all_of(pts.begin(), pts.end(), [&](const auto* p) {
        return p->gamma.size() == nc;
      })) {
    sample.gamma = Eigen::VectorXd::Zero(nc);
    for (size_t i = 0; i < pts.size(); ++i)
      sample.gamma += w[i] * pts[i]->gamma;
  }
  return sample;
}

}  // namespace workbench
