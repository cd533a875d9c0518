#include "workbench/plots/stick_figure.h"

#include <algorithm>
#include <limits>

#include "workbench/model/multibody_algorithms.h"

namespace workbench::plots {
namespace {

constexpr double kShortestSegment = 1e-9;  // m

void AddSegment(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                int body, std::vector<StickSegment>* segments) {
  if ((to - from).norm() < kShortestSegment) return;
  segments->push_back({from, to, body});
}

}  // namespace

std::vector<StickSegment> StickFigureSegments(const MultibodyModel& model,
                                              const Eigen::VectorXd& q) {
  std::vector<StickSegment> segments;
  const auto& bodies = model.bodies();
  auto world = [&](int body, const Eigen::Vector2d& local) {
    return Eigen::Vector2d(PointPosition<double>(model, q, body, local));
  };
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    const Eigen::Vector2d origin = world(b, Eigen::Vector2d::Zero());
    bool has_part = false;
    for (int c = 0; c < static_cast<int>(bodies.size()); ++c) {
      if (bodies[c].parent != b) continue;
      has_part = true;
      AddSegment(origin, world(c, Eigen::Vector2d::Zero()), b, &segments);
    }
    std::vector<Eigen::Vector2d> off_origin;
    for (const MultibodyModel::ContactPoint& contact : model.contacts()) {
      if (contact.body != b) continue;
      has_part = true;
      const Eigen::Vector2d point = world(b, contact.position);
      AddSegment(origin, point, b, &segments);
      if (contact.position.norm() >= kShortestSegment) {
        off_origin.push_back(point);
      }
    }
    for (size_t i = 1; i < off_origin.size(); ++i) {
      AddSegment(off_origin[i - 1], off_origin[i], b, &segments);
    }
    if (!has_part) {
      AddSegment(origin, world(b, bodies[b].com), b, &segments);
    }
  }
  return segments;
}

std::vector<double> EquallySpacedTimes(double t0, double t1, int count) {
  std::vector<double> times;
  if (count <= 0) return times;
  if (count == 1) return {t0};
  for (int i = 0; i < count; ++i) {
    times.push_back(i + 1 == count ? t1 : t0 + (t1 - t0) * i / (count - 1));
  }
  return times;
}

Eigen::VectorXd InterpolateColumns(const CsvTable& table,
                                   const std::vector<std::string>& names,
                                   double t) {
  const std::vector<double>& times = table.FiniteNumbers("t");
  std::vector<const std::vector<double>*> columns;
  for (const std::string& name : names) columns.push_back(&table.Numbers(name));
  Eigen::VectorXd values = Eigen::VectorXd::Constant(
      names.size(), std::numeric_limits<double>::quiet_NaN());
  if (times.empty()) return values;
  size_t lo = 0, hi = 0;
  if (times.size() > 1) {
    // The first row later than t, kept inside [1, rows - 1].
    hi = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) -
                             times.begin());
    hi = std::clamp<size_t>(hi, 1, times.size() - 1);
    lo = hi - 1;
  }
  const double span = times[hi] - times[lo];
  const double w =
      span > 0.0 ? std::clamp((t - times[lo]) / span, 0.0, 1.0) : 0.0;
  for (size_t k = 0; k < columns.size(); ++k) {
    values[k] = (1.0 - w) * (*columns[k])[lo] + w * (*columns[k])[hi];
  }
  return values;
}

std::vector<std::string> PositionColumns(const MultibodyModel& model) {
  std::vector<std::string> names;
  for (const CoordinateSpec& c : model.coordinates()) {
    names.push_back("q." + c.name);
  }
  return names;
}

}  // namespace workbench::plots
