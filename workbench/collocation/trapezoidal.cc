// Trapezoidal collocation, first order (thesis eq. 4.3.1f, Appendix B.2):
//   x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0,
// interpolant x(tau) = x_k + h tau f_k + h tau^2 / 2 (f_{k+1} - f_k)
// (B.2.12, eq. 4.5.3), xdot linear (B.2.13), u and lambda linear (4.5.4-5).
//
// Second order (Appendix B.4, Moreno-Martin, Ros, Celaya, "Collocation
// methods for second order systems", RSS 2022): with g = qdd,
//   q_{k+1} - q_k - h v_k - h^2/6 (g_{k+1} + 2 g_k) = 0        (B.4.20)
//   v_{k+1} - v_k - h/2 (g_k + g_{k+1}) = 0                    (B.4.22)
// interpolants B.4.16-B.4.18 (q cubic, v quadratic, g linear).

#include "workbench/collocation/collocation_scheme.h"

namespace workbench {
namespace {

std::vector<CollocationPoint> KnotPoints() {
  return {{0.0, true, true}, {1.0, true, true}};
}

class TrapezoidalScheme final : public CollocationScheme {
 public:
  std::string name() const override { return "trapezoidal"; }
  int order(int) const override { return 2; }
  std::vector<CollocationPoint> Points(int) const override {
    return KnotPoints();
  }
  std::vector<DefectEquation> Defects(int) const override {
    return {{DefectRows::kState, {{-1.0, 1.0}, {-0.5, -0.5}, {}}}};
  }
  StateInterpolation InterpolateState(double tau, int) const override {
    const PointCombination x{
        {1.0, 0.0}, {tau - 0.5 * tau * tau, 0.5 * tau * tau}, {}};
    const PointCombination rate{{0.0, 0.0}, {1.0 - tau, tau}, {}};
    return {x, x, rate, rate};
  }
  std::vector<double> InterpolateControl(double tau, int) const override {
    return {1.0 - tau, tau};
  }
  std::vector<double> QuadratureWeights(int) const override {
    return {0.5, 0.5};
  }
};

class TrapezoidalSecondOrderScheme final : public CollocationScheme {
 public:
  std::string name() const override { return "trapezoidal_2nd"; }
  int order(int) const override { return 2; }
  bool second_order() const override { return true; }
  std::vector<CollocationPoint> Points(int) const override {
    return KnotPoints();
  }
  std::vector<DefectEquation> Defects(int) const override {
    return {
        {DefectRows::kPosition,
         {{-1.0, 1.0}, {-1.0, 0.0}, {-1.0 / 3.0, -1.0 / 6.0}}},
        {DefectRows::kVelocity, {{-1.0, 1.0}, {-0.5, -0.5}, {}}},
    };
  }
  StateInterpolation InterpolateState(double tau, int) const override {
    const double t2 = tau * tau, t3 = t2 * tau;
    StateInterpolation s;
    s.position = {{1.0, 0.0}, {tau, 0.0}, {t2 / 2 - t3 / 6, t3 / 6}};
    s.velocity = {{1.0, 0.0}, {tau - t2 / 2, t2 / 2}, {}};
    s.position_rate = {{0.0, 0.0}, {1.0, 0.0}, {tau - t2 / 2, t2 / 2}};
    s.velocity_rate = {{0.0, 0.0}, {1.0 - tau, tau}, {}};
    return s;
  }
  std::vector<double> InterpolateControl(double tau, int) const override {
    return {1.0 - tau, tau};
  }
  std::vector<double> QuadratureWeights(int) const override {
    return {0.5, 0.5};
  }
};

}  // namespace

std::shared_ptr<const CollocationScheme> MakeTrapezoidalScheme() {
  return std::make_shared<const TrapezoidalScheme>();
}

std::shared_ptr<const CollocationScheme> MakeTrapezoidalSecondOrderScheme() {
  return std::make_shared<const TrapezoidalSecondOrderScheme>();
}

}  // namespace workbench
