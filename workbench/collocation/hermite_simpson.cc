// Hermite-Simpson collocation (thesis Appendix B.3; Betts, "Practical
// Methods for Optimal Control", 2010, §4.6.5), points tau = 0, 1/2, 1:
//   x_m - (x_k + x_{k+1})/2 - h/8 (f_k - f_{k+1}) = 0              (B.3.32)
//   x_{k+1} - x_k - h/6 (f_k + 4 f_m + f_{k+1}) = 0                (B.3.20)
// Separated form: x_m is a variable and both equations are constraints.
// Compressed form: x_m is substituted from B.3.32 (B.3.33). Interpolant:
// the cubic B.3.15 with xdot B.3.16; u and lambda quadratic through the
// three points.
//
// Second order (Moreno-Martin, Ros, Celaya, RSS 2022): g = qdd quadratic
// through g_k, g_m, g_{k+1}, integrated once for v and twice for q:
//   q_{k+1} = q_k + h v_k + h^2/6 (g_k + 2 g_m)
//   v_{k+1} = v_k + h/6 (g_k + 4 g_m + g_{k+1})
//   q_m     = q_k + h/2 v_k + h^2/96 (7 g_k + 6 g_m - g_{k+1})
//   v_m     = v_k + h/24 (5 g_k + 8 g_m - g_{k+1})

#include "workbench/collocation/collocation_scheme.h"

namespace workbench {
namespace {

std::vector<double> QuadraticLagrange(double tau) {
  return {2.0 * (tau - 0.5) * (tau - 1.0), -4.0 * tau * (tau - 1.0),
          2.0 * tau * (tau - 0.5)};
}

// The cubic Hermite interpolant of B.3.15-B.3.16 on (x, xdot) rows.
StateInterpolation HermiteCubic(double tau) {
  const double t2 = tau * tau, t3 = t2 * tau;
  const PointCombination x{
      {1.0, 0.0, 0.0},
      {tau - 1.5 * t2 + 2.0 * t3 / 3.0, 2.0 * t2 - 4.0 * t3 / 3.0,
       -0.5 * t2 + 2.0 * t3 / 3.0},
      {}};
  const PointCombination rate{
      {0.0, 0.0, 0.0},
      {1.0 - 3.0 * tau + 2.0 * t2, 4.0 * tau - 4.0 * t2, -tau + 2.0 * t2},
      {}};
  return {x, x, rate, rate};
}

const DefectEquation kSimpsonDefect{
    DefectRows::kState,
    {{-1.0, 0.0, 1.0}, {-1.0 / 6.0, -4.0 / 6.0, -1.0 / 6.0}, {}}};

class HermiteSimpsonScheme final : public CollocationScheme {
 public:
  explicit HermiteSimpsonScheme(bool compressed) : compressed_(compressed) {}
  std::string name() const override {
    return compressed_ ? "hermite_simpson_compressed" : "hermite_simpson";
  }
  int order(int) const override { return 4; }
  std::vector<CollocationPoint> Points(int) const override {
    return {{0.0, true, true}, {0.5, !compressed_, true}, {1.0, true, true}};
  }
  std::vector<DefectEquation> Defects(int) const override {
    if (compressed_) return {kSimpsonDefect};
    const DefectEquation midpoint{
        DefectRows::kState,
        {{-0.5, 1.0, -0.5}, {-1.0 / 8.0, 0.0, 1.0 / 8.0}, {}},
        MultiplierScale::kPointQuadrature,
        1};
    return {midpoint, kSimpsonDefect};
  }
  PointCombination DerivedState(int point, int) const override {
    if (point != 1) return {};
    return {{0.5, 0.0, 0.5}, {1.0 / 8.0, 0.0, -1.0 / 8.0}, {}};
  }
  StateInterpolation InterpolateState(double tau, int) const override {
    return HermiteCubic(tau);
  }
  std::vector<double> InterpolateControl(double tau, int) const override {
    return QuadraticLagrange(tau);
  }
  std::vector<double> QuadratureWeights(int) const override {
    return {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
  }

 private:
  bool compressed_;
};

class HermiteSimpsonSecondOrderScheme final : public CollocationScheme {
 public:
  std::string name() const override { return "hermite_simpson_2nd"; }
  int order(int) const override { return 4; }
  bool second_order() const override { return true; }
  std::vector<CollocationPoint> Points(int) const override {
    return {{0.0, true, true}, {0.5, true, true}, {1.0, true, true}};
  }
  std::vector<DefectEquation> Defects(int) const override {
    return {
        {DefectRows::kPosition,
         {{-1.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}, {-1.0 / 6.0, -2.0 / 6.0, 0.0}}},
        {DefectRows::kVelocity,
         {{-1.0, 0.0, 1.0}, {-1.0 / 6.0, -4.0 / 6.0, -1.0 / 6.0}, {}}},
        {DefectRows::kPosition,
         {{-1.0, 1.0, 0.0},
          {-0.5, 0.0, 0.0},
          {-7.0 / 96.0, -6.0 / 96.0, 1.0 / 96.0}}},
        {DefectRows::kVelocity,
         {{-1.0, 1.0, 0.0}, {-5.0 / 24.0, -8.0 / 24.0, 1.0 / 24.0}, {}}},
    };
  }
  StateInterpolation InterpolateState(double tau, int) const override {
    const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau;
    // Integrals of the quadratic Lagrange basis L0, Lm, L1 of g(tau).
    const std::vector<double> once = {
        2 * t3 / 3 - 1.5 * t2 + tau, -4 * t3 / 3 + 2 * t2, 2 * t3 / 3 - t2 / 2};
    const std::vector<double> twice = {t4 / 6 - t3 / 2 + t2 / 2,
                                       -t4 / 3 + 2 * t3 / 3, t4 / 6 - t3 / 6};
    StateInterpolation s;
    s.position = {{1.0, 0.0, 0.0}, {tau, 0.0, 0.0}, twice};
    s.velocity = {{1.0, 0.0, 0.0}, once, {}};
    s.position_rate = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, once};
    s.velocity_rate = {{0.0, 0.0, 0.0}, QuadraticLagrange(tau), {}};
    return s;
  }
  std::vector<double> InterpolateControl(double tau, int) const override {
    return QuadraticLagrange(tau);
  }
  std::vector<double> QuadratureWeights(int) const override {
    return {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
  }
};

}  // namespace

std::shared_ptr<const CollocationScheme> MakeHermiteSimpsonScheme() {
  return std::make_shared<const HermiteSimpsonScheme>(false);
}

std::shared_ptr<const CollocationScheme> MakeHermiteSimpsonCompressedScheme() {
  return std::make_shared<const HermiteSimpsonScheme>(true);
}

std::shared_ptr<const CollocationScheme> MakeHermiteSimpsonSecondOrderScheme() {
  return std::make_shared<const HermiteSimpsonSecondOrderScheme>();
}

}  // namespace workbench
