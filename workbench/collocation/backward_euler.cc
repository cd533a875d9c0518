// Backward Euler collocation (thesis eq. 3.5.6 and Appendix B.1):
//   x_{k+1} - x_k - h f_{k+1} = 0,
// interpolant x(tau) = x_k + h tau f_{k+1} (B.1.8). First order.

#include "workbench/collocation/collocation_scheme.h"

namespace workbench {
namespace {

class BackwardEulerScheme final : public CollocationScheme {
 public:
  std::string name() const override { return "backward_euler"; }
  int order(int) const override { return 1; }
  std::vector<CollocationPoint> Points(int) const override {
    return {{0.0, true, false}, {1.0, true, true}};
  }
  std::vector<DefectEquation> Defects(int) const override {
    return {{DefectRows::kState, {{-1.0, 1.0}, {0.0, -1.0}, {}}}};
  }
  StateInterpolation InterpolateState(double tau, int) const override {
    const PointCombination x{{1.0, 0.0}, {0.0, tau}, {}};
    const PointCombination rate{{0.0, 0.0}, {0.0, 1.0}, {}};
    return {x, x, rate, rate};
  }
  // u and lambda held at their collocated end value over the segment: the
  // first knot's values enter neither the defect nor the dynamics of this
  // segment (the rectangle rule below uses the end value only).
  std::vector<double> InterpolateControl(double, int) const override {
    return {0.0, 1.0};
  }
  // Rectangle rule at the collocated end point.
  std::vector<double> QuadratureWeights(int) const override {
    return {0.0, 1.0};
  }
};

}  // namespace

std::shared_ptr<const CollocationScheme> MakeBackwardEulerScheme() {
  return std::make_shared<const BackwardEulerScheme>();
}

}  // namespace workbench
