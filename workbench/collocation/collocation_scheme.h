#ifndef WORKBENCH_COLLOCATION_COLLOCATION_SCHEME_H_
#define WORKBENCH_COLLOCATION_COLLOCATION_SCHEME_H_

#include <memory>
#include <string>
#include <vector>

namespace workbench {

// A direct-collocation scheme, described by data the transcription turns
// into NLP blocks. Everything is written on one segment of length h with
// normalized time tau = (t - t_k) / h in [0, 1] and its points i = 0..P-1
// (point 0 is knot k at tau = 0, point P-1 is knot k+1 at tau = 1).
//
// At each point the state is x_i = (q_i, v_i) for a mechanical model (q of
// size n, qdot = v) or a plain x_i for a first-order model; at each
// collocated point the transcription adds the state derivative's free part
// a_i (accelerations, or the whole xdot of a first-order model) and imposes
// the dynamics there: a_i = f(x_i, u_i, lambda_i).
//
// Every defect, derived state and interpolant is linear in point values:
//   sum_i value_i * X_i + h sum_i derivative_i * Xdot_i
//                       + h^2 sum_i second_i * A_i
// where (X, Xdot) is (x, xdot) for first-order rows, (q, v) for position
// rows and (v, a) for velocity rows, and A = a (position rows only).

// A linear combination over a segment's points (empty vectors = zero).
struct PointCombination {
  std::vector<double> value;       // coefficient of X_i
  std::vector<double> derivative;  // coefficient of h * Xdot_i
  std::vector<double> second;      // coefficient of h^2 * a_i
};

enum class DefectRows {
  kState,     // every state row, first-order form x' = f (eq. 3.3.4)
  kPosition,  // q rows of a second-order scheme
  kVelocity,  // v rows of a second-order scheme
};

// How a defect row's KKT multiplier scales with its segment, for carrying
// multipliers to another mesh (Transcription::TransferMultipliers).
enum class MultiplierScale {
  // An integral-form row from one point to another (x_j - x_0 - h sum ...):
  // the multiplier approximates the costate (trapezoid, backward Euler,
  // Simpson).
  kCostate,
  // A collocation equation in differential form at point i (D x - h f):
  // w_i times the costate, w_i the point's quadrature weight in tau (Radau:
  // the costate estimate of Garg et al., Automatica 46, 2010).
  kPointWeight,
  // An interpolation condition at point i (the Hermite-Simpson midpoint):
  // w_i h times a density, like the point's dynamics rows.
  kPointQuadrature,
};

struct DefectEquation {
  DefectRows rows;
  PointCombination combination;  // = 0
  MultiplierScale multiplier_scale = MultiplierScale::kCostate;
  int multiplier_point = -1;  // i, for the point-wise scales
};

struct CollocationPoint {
  double tau;       // in [0, 1]
  bool has_state;   // own state variables (false: derived, compressed form)
  bool collocated;  // dynamics imposed at this point
};

// The state interpolant at tau and its tau-derivative; dx/dt = (1/h) dx/dtau.
// For first-order schemes `position` and `velocity` are the same
// combination applied to the q rows and the v rows.
struct StateInterpolation {
  PointCombination position, velocity;
  PointCombination position_rate, velocity_rate;  // d/dtau of the above
};

class CollocationScheme {
 public:
  virtual ~CollocationScheme() = default;

  virtual std::string name() const = 0;
  // Order of accuracy p of the state at the knots (global error O(h^p)).
  virtual int order(int degree) const = 0;
  // True when the scheme needs x = (q, v) (DefectRows kPosition/kVelocity).
  virtual bool second_order() const { return false; }
  // Degrees a segment may have (1 for fixed schemes; Radau 1..9).
  virtual int min_degree() const { return 1; }
  virtual int max_degree() const { return 1; }

  virtual std::vector<CollocationPoint> Points(int degree) const = 0;
  virtual std::vector<DefectEquation> Defects(int degree) const = 0;
  // State of a point with has_state = false, in first-order form.
  virtual PointCombination DerivedState(int point, int degree) const;
  virtual StateInterpolation InterpolateState(double tau, int degree) const = 0;
  // Weights over the points for u(tau) and lambda(tau).
  virtual std::vector<double> InterpolateControl(double tau,
                                                 int degree) const = 0;
  // Quadrature weights over the points, summing to 1 (times h for the
  // integral over the segment); used for integral objectives.
  virtual std::vector<double> QuadratureWeights(int degree) const = 0;
};

// The registry: every scheme by name. Names:
//   backward_euler, trapezoidal, trapezoidal_2nd, hermite_simpson,
//   hermite_simpson_compressed, hermite_simpson_2nd, radau.
std::shared_ptr<const CollocationScheme> FindScheme(const std::string& name);
std::vector<std::string> SchemeNames();

// Lagrange basis on `nodes` evaluated at t, and its derivative.
std::vector<double> LagrangeBasis(const std::vector<double>& nodes, double t);
std::vector<double> LagrangeBasisDerivative(const std::vector<double>& nodes,
                                            double t);

}  // namespace workbench

#endif  // WORKBENCH_COLLOCATION_COLLOCATION_SCHEME_H_
