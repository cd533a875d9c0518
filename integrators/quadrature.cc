#include "workbench/integrators/quadrature.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace workbench::integrators {

QuadratureRule GaussLegendreRule(int points) {
  if (points < 1 || points > 64) {
    throw std::invalid_argument(
        "GaussLegendreRule: expected 1 to 64 points, got " +
        std::to_string(points));
  }
  // Jacobi matrix of the monic Legendre recurrence on [-1, 1].
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(points, points);
  for (int k = 1; k < points; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    jacobi(k, k - 1) = beta;
    jacobi(k - 1, k) = beta;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobi);
  QuadratureRule rule;
  for (int j = 0; j < points; ++j) {
    // Mapped to [0, 1]: t = (x + 1) / 2, weight 2 v_0^2 / 2.
    rule.nodes.push_back(0.5 * (eigen.eigenvalues()[j] + 1.0));
    const double v0 = eigen.eigenvectors()(0, j);
    rule.weights.push_back(v0 * v0);
  }
  return rule;
}

namespace {

// g with bookkeeping of evaluations and of the largest |g_i|.
class Evaluator {
 public:
  Evaluator(const VectorFunction& g, int size) : g_(g), size_(size) {
    max_abs_ = Eigen::VectorXd::Zero(size);
    argmax_ = Eigen::VectorXd::Constant(size, std::nan(""));
  }

  Eigen::VectorXd operator()(double t) {
    Eigen::VectorXd value = g_(t);
    if (value.size() != size_) {
      throw std::invalid_argument("IntegrateAbsolute: g(t) has size " +
                                  std::to_string(value.size()) + ", expected " +
                                  std::to_string(size_));
    }
    ++evaluations_;
    for (int i = 0; i < size_; ++i) {
      const double a = std::abs(value[i]);
      if (!(a <= max_abs_[i])) {  // also takes NaN
        max_abs_[i] = a;
        argmax_[i] = t;
      }
    }
    return value;
  }

  int evaluations() const { return evaluations_; }
  const Eigen::VectorXd& max_abs() const { return max_abs_; }
  const Eigen::VectorXd& argmax() const { return argmax_; }

 private:
  const VectorFunction& g_;
  int size_;
  int evaluations_ = 0;
  Eigen::VectorXd max_abs_, argmax_;
};

// integral_a^b |g| with the rule, componentwise.
Eigen::VectorXd RuleOfAbs(Evaluator& g, const QuadratureRule& rule, int size,
                          double a, double b) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(size);
  for (size_t j = 0; j < rule.nodes.size(); ++j) {
    sum += rule.weights[j] * g(a + (b - a) * rule.nodes[j]).cwiseAbs();
  }
  return (b - a) * sum;
}

// A root of component i in (a, b) where it changes sign (ga, gb its values
// at the ends), by the Illinois method.
double FindSignChange(Evaluator& g, int i, double a, double ga, double b,
                      double gb) {
  const double resolution = 4.0 * std::numeric_limits<double>::epsilon() *
                            std::max(std::abs(a), std::abs(b));
  int side = 0;
  for (int iteration = 0; iteration < 60 && b - a > resolution; ++iteration) {
    double t = b - gb * (b - a) / (gb - ga);
    if (!(t > a && t < b)) t = 0.5 * (a + b);
    const double gt = g(t)[i];
    if (gt == 0.0 || !std::isfinite(gt)) return t;
    if ((gt > 0) == (gb > 0)) {
      b = t;
      gb = gt;
      if (side == -1) ga *= 0.5;  // Illinois: halve the retained end
      side = -1;
    } else {
      a = t;
      ga = gt;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

struct Piece {
  double a, b;
  Eigen::VectorXd value;  // the halves' integral
  Eigen::VectorXd error;  // |halves - whole|
};

Piece IntegratePiece(Evaluator& g, const QuadratureRule& rule, int size,
                     double a, double b) {
  const double m = 0.5 * (a + b);
  const Eigen::VectorXd whole = RuleOfAbs(g, rule, size, a, b);
  const Eigen::VectorXd halves =
      RuleOfAbs(g, rule, size, a, m) + RuleOfAbs(g, rule, size, m, b);
  return {a, b, halves, (halves - whole).cwiseAbs()};
}

}  // namespace

AbsoluteIntegralResult IntegrateAbsolute(
    const VectorFunction& function, int size, double a, double b,
    const AbsoluteIntegralOptions& options) {
  if (!(a < b) || !std::isfinite(a) || !std::isfinite(b)) {
    throw std::invalid_argument("IntegrateAbsolute: expected finite a < b");
  }
  if (options.samples < 1 || options.max_pieces < 1 || !(options.rtol >= 0) ||
      !(options.atol >= 0)) {
    throw std::invalid_argument("IntegrateAbsolute: bad options");
  }
  const QuadratureRule rule = GaussLegendreRule(options.points);
  Evaluator g(function, size);

  // 1. Sign-change scan and breakpoints.
  std::vector<double> breaks = {a, b};
  std::vector<double> times(options.samples);
  std::vector<Eigen::VectorXd> values(options.samples);
  for (int j = 0; j < options.samples; ++j) {
    times[j] = a + (b - a) * (j + 0.5) / options.samples;
    values[j] = g(times[j]);
  }
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j + 1 < options.samples; ++j) {
      const double g0 = values[j][i], g1 = values[j + 1][i];
      if (!std::isfinite(g0) || !std::isfinite(g1)) continue;
      if ((g0 < 0 && g1 > 0) || (g0 > 0 && g1 < 0)) {
        breaks.push_back(FindSignChange(g, i, times[j], g0, times[j + 1], g1));
      }
    }
  }
  std::sort(breaks.begin(), breaks.end());
  // Breakpoints closer than 1e-10 (b - a) merge (several components
  // vanishing at one point, e.g. a collocation point).
  std::vector<double> merged = {a};
  for (double t : breaks) {
    if (t - merged.back() > 1e-10 * (b - a)) merged.push_back(t);
  }
  merged.back() = b;

  // 2. Step-doubling Gauss-Legendre on every piece.
  std::vector<Piece> pieces;
  for (size_t k = 0; k + 1 < merged.size(); ++k) {
    pieces.push_back(IntegratePiece(g, rule, size, merged[k], merged[k + 1]));
  }

  // 3. Bisect the worst piece until every component meets its bound.
  AbsoluteIntegralResult result;
  auto totals = [&] {
    result.integral = Eigen::VectorXd::Zero(size);
    result.error_estimate = Eigen::VectorXd::Zero(size);
    for (const Piece& p : pieces) {
      result.integral += p.value;
      result.error_estimate += p.error;
    }
  };
  totals();
  while (true) {
    Eigen::VectorXd bound(size);
    bool done = true;
    bool finite = true;
    for (int i = 0; i < size; ++i) {
      const double atol = options.component_atol.size() == size
                              ? options.component_atol[i]
                              : options.atol;
      bound[i] = std::max(options.rtol * result.integral[i], atol);
      if (!std::isfinite(result.integral[i]) ||
          !std::isfinite(result.error_estimate[i])) {
        finite = false;
      } else if (result.error_estimate[i] > bound[i]) {
        done = false;
      }
    }
    if (!finite) {
      result.converged = false;
      break;
    }
    if (done) {
      result.converged = true;
      break;
    }
    if (static_cast<int>(pieces.size()) >= options.max_pieces) {
      result.converged = false;
      break;
    }
    size_t worst = 0;
    double worst_ratio = -1.0;
    for (size_t k = 0; k < pieces.size(); ++k) {
      for (int i = 0; i < size; ++i) {
        const double ratio =
            bound[i] > 0
                ? pieces[k].error[i] / bound[i]
                : (pieces[k].error[i] > 0 ? std::numeric_limits<double>::max()
                                          : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst = k;
        }
      }
    }
    const Piece p = pieces[worst];
    const double m = 0.5 * (p.a + p.b);
    if (!(m > p.a && m < p.b)) {  // below the resolution of doubles
      result.converged = false;
      break;
    }
    pieces[worst] = IntegratePiece(g, rule, size, p.a, m);
    pieces.insert(pieces.begin() + worst + 1,
                  IntegratePiece(g, rule, size, m, p.b));
    totals();
  }
  result.max_abs = g.max_abs();
  result.argmax = g.argmax();
  result.evaluations = g.evaluations();
  result.pieces = static_cast<int>(pieces.size());
  return result;
}

}  // namespace workbench::integrators
