// SparseNlp's assembled derivatives against finite differences, and an
// Ipopt solve of a problem with a published optimum.

#include "workbench/nlp/sparse_nlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "workbench/common/input_error.h"
#include "workbench/nlp/ipopt_solver.h"

namespace workbench {
namespace {

using testing::CentralDifferenceJacobian;
using testing::RelativeDifference;

// A block nonlinear in its first three inputs and linear (with coefficients
// depending on the nonlinear ones) in the last ten, so the Hessian uses the
// declared split and chunks of 8 in both levels.
struct MixedBlock {
  template <typename T>
  void operator()(const T* z, T* c) const {
    using std::cos;
    using std::sin;
    const T s = sin(z[0]) * z[1] + z[2] * z[2] * z[2];
    for (int r = 0; r < 4; ++r) {
      T linear(0.0);
      for (int i = 0; i < 10; ++i) {
        linear += z[3 + i] * T(0.1 * (r + 1) + 0.01 * i);
      }
      c[r] = s * T(r + 1.0) + cos(z[1] * T(r + 1.0)) * linear + z[2] * linear;
    }
  }
};

struct Rosenbrock {
  template <typename T>
  void operator()(const T* z, T* f) const {
    const T a = T(1.0) - z[0];
    const T b = z[1] - z[0] * z[0];
    f[0] = a * a + T(100.0) * b * b;
  }
};

SparseNlp MakeMixedProblem() {
  SparseNlp nlp;
  nlp.AddVariables(20, -10.0, 10.0, 0.0);
  auto mixed = MakeNlpFunction("mixed", 13, 4, MixedBlock{}, {0, 1, 2});
  // Two overlapping blocks, variables in shuffled order.
  nlp.AddConstraint(mixed, {5, 2, 7, 0, 1, 3, 4, 6, 8, 9, 10, 11, 12},
                    Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4), "a");
  nlp.AddConstraint(mixed, {19, 7, 2, 13, 14, 15, 16, 17, 18, 1, 0, 11, 3},
                    Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4), "b");
  auto rosen = MakeNlpFunction("rosenbrock", 2, 1, Rosenbrock{});
  nlp.AddObjectiveTerm(rosen, {2, 7}, 2.0);
  nlp.AddObjectiveTerm(rosen, {7, 19}, 0.5);
  nlp.Finalize();
  return nlp;
}

Eigen::MatrixXd DenseJacobian(const SparseNlp& nlp, const Eigen::VectorXd& x) {
  std::vector<double> values(nlp.jacobian_rows().size());
  nlp.JacobianValues(x.data(), values.data());
  Eigen::MatrixXd jac =
      Eigen::MatrixXd::Zero(nlp.num_constraints(), nlp.num_variables());
  for (size_t k = 0; k < values.size(); ++k) {
    jac(nlp.jacobian_rows()[k], nlp.jacobian_cols()[k]) += values[k];
  }
  return jac;
}

Eigen::MatrixXd DenseHessian(const SparseNlp& nlp, const Eigen::VectorXd& x,
                             double sigma, const Eigen::VectorXd& y) {
  std::vector<double> values(nlp.hessian_rows().size());
  nlp.HessianValues(x.data(), sigma, y.data(), values.data());
  Eigen::MatrixXd h =
      Eigen::MatrixXd::Zero(nlp.num_variables(), nlp.num_variables());
  for (size_t k = 0; k < values.size(); ++k) {
    const int r = nlp.hessian_rows()[k], c = nlp.hessian_cols()[k];
    EXPECT_GE(r, c);  // lower triangle only
    h(r, c) += values[k];
    if (r != c) h(c, r) += values[k];
  }
  return h;
}

TEST(SparseNlpTest, JacobianAndHessianMatchFiniteDifferences) {
  const SparseNlp nlp = MakeMixedProblem();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = testing::RandomVector(20, 1.5, &rng);
    const Eigen::VectorXd y = testing::RandomVector(8, 1.0, &rng);
    const double sigma = 0.7;
    auto constraints = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd c(nlp.num_constraints());
      nlp.Constraints(v.data(), c.data());
      return c;
    };
    EXPECT_LE(RelativeDifference(DenseJacobian(nlp, x),
                                 CentralDifferenceJacobian(constraints, x)),
              1e-8);
    auto objective = [&](const Eigen::VectorXd& v) {
      return Eigen::VectorXd::Constant(1, nlp.Objective(v.data()));
    };
    Eigen::VectorXd gradient(20);
    nlp.ObjectiveGradient(x.data(), gradient.data());
    EXPECT_LE(RelativeDifference(gradient.transpose(),
                                 CentralDifferenceJacobian(objective, x)),
              1e-7);
    // Hessian of the Lagrangian = Jacobian of its exact gradient.
    auto lagrangian_gradient = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd g(20);
      nlp.ObjectiveGradient(v.data(), g.data());
      return Eigen::VectorXd(sigma * g + DenseJacobian(nlp, v).transpose() * y);
    };
    EXPECT_LE(RelativeDifference(
                  DenseHessian(nlp, x, sigma, y),
                  CentralDifferenceJacobian(lagrangian_gradient, x, 1e-5)),
              1e-7);
  }
}

// A constraint written as the sum of two terms has the derivatives of the
// sum (Jacobian entries of shared variables accumulate).
TEST(SparseNlpTest, ConstraintTermsAddIntoTheirRows) {
  SparseNlp nlp;
  nlp.AddVariables(15, -10.0, 10.0, 0.0);
  auto mixed = MakeNlpFunction("mixed", 13, 4, MixedBlock{}, {0, 1, 2});
  const int row = nlp.AddConstraint(
      mixed, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12},
      Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4), "sum");
  nlp.AddConstraintTerm(row, mixed, {2, 13, 14, 0, 1, 5, 6, 7, 8, 9, 10, 3, 4});
  nlp.Finalize();
  std::mt19937 rng(9);
  const Eigen::VectorXd x = testing::RandomVector(15, 1.0, &rng);
  const Eigen::VectorXd y = testing::RandomVector(4, 1.0, &rng);
  auto constraints = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd c(nlp.num_constraints());
    nlp.Constraints(v.data(), c.data());
    return c;
  };
  // The value is the sum of the two blocks evaluated separately.
  Eigen::VectorXd first(4), second(4);
  const std::vector<int> a = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const std::vector<int> b = {2, 13, 14, 0, 1, 5, 6, 7, 8, 9, 10, 3, 4};
  Eigen::VectorXd za(13), zb(13);
  for (int i = 0; i < 13; ++i) {
    za[i] = x[a[i]];
    zb[i] = x[b[i]];
  }
  mixed->Evaluate(za.data(), first.data());
  mixed->Evaluate(zb.data(), second.data());
  EXPECT_LE((constraints(x) - first - second).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE(RelativeDifference(DenseJacobian(nlp, x),
                               CentralDifferenceJacobian(constraints, x)),
            1e-8);
  auto lagrangian_gradient = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(DenseJacobian(nlp, v).transpose() * y);
  };
  EXPECT_LE(RelativeDifference(
                DenseHessian(nlp, x, 0.0, y),
                CentralDifferenceJacobian(lagrangian_gradient, x, 1e-5)),
            1e-7);
}

// Declaring linear inputs changes only the cost, not the Hessian.
TEST(SparseNlpTest, NonlinearInputDeclarationGivesSameHessian) {
  auto declared = MakeNlpFunction("mixed", 13, 4, MixedBlock{}, {0, 1, 2});
  auto dense = MakeNlpFunction("mixed", 13, 4, MixedBlock{});
  std::mt19937 rng(5);
  const Eigen::VectorXd z = testing::RandomVector(13, 1.0, &rng);
  const Eigen::VectorXd w = testing::RandomVector(4, 1.0, &rng);
  const Eigen::MatrixXd h1 = BlockWeightedHessian(*declared, z, w);
  const Eigen::MatrixXd h2 = BlockWeightedHessian(*dense, z, w);
  EXPECT_LE((h1 - h2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(h1.bottomRightCorner(10, 10).cwiseAbs().maxCoeff(), 0.0);
}

// Bilinear and square terms: at most quadratic in z.
struct QuadraticBlock {
  template <typename T>
  void operator()(const T* z, T* c) const {
    c[0] = z[0] * z[1] + T(3.0) * z[2] * z[2] - z[3];
    c[1] = T(0.5) * z[0] * z[0] - z[1] * z[2] + T(2.0) * z[3] * z[0];
    c[2] = z[3] * z[3];
  }
};

// A block declared quadratic gets the Hessian computed once at
// Finalize(), scaled by the multipliers at each call; the reference is
// the same block undeclared, whose Hessian is taped at each x.
TEST(SparseNlpTest, QuadraticDeclarationGivesSameHessian) {
  auto build = [](bool quadratic) {
    SparseNlp nlp;
    nlp.AddVariables(6, -5.0, 5.0, 0.0);
    auto f = MakeNlpFunction("quadratic", 4, 3, QuadraticBlock{}, {}, false,
                             false, quadratic);
    nlp.AddConstraint(f, {4, 1, 0, 5}, Eigen::VectorXd::Zero(3),
                      Eigen::VectorXd::Zero(3), "a");
    nlp.AddConstraint(f, {2, 3, 4, 1}, Eigen::VectorXd::Zero(3),
                      Eigen::VectorXd::Zero(3), "b");
    nlp.AddObjectiveTerm(
        MakeNlpFunction("quadratic_objective", 4, 1, QuadraticBlock{}, {},
                        false, false, quadratic),
        {0, 2, 3, 5}, 1.5);
    nlp.Finalize();
    return nlp;
  };
  const SparseNlp declared = build(true);
  const SparseNlp reference = build(false);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = testing::RandomVector(6, 2.0, &rng);
    const Eigen::VectorXd y = testing::RandomVector(6, 1.0, &rng);
    const double sigma = 0.7 + trial;
    const Eigen::MatrixXd h1 = DenseHessian(declared, x, sigma, y);
    const Eigen::MatrixXd h2 = DenseHessian(reference, x, sigma, y);
    EXPECT_LE((h1 - h2).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(h1.cwiseAbs().maxCoeff(), 0.1);
  }
}

// Seventeen nonlinear inputs (three chunks of directions) and two linear
// ones multiplying them, with the operations of the model code.
struct ChainBlock {
  template <typename T>
  void operator()(const T* z, T* c) const {
    using std::atan2;
    using std::cos;
    using std::exp;
    using std::sin;
    using std::sqrt;
    T s(0.0);
    for (int i = 0; i + 1 < 17; ++i) {
      s += sin(z[i] * z[i + 1]) + cos(z[i]) * z[i + 1] * z[i + 1];
    }
    const T r = sqrt(T(1.0) + z[3] * z[3] + z[16] * z[16]);
    c[0] = s * z[17] + r / (T(2.0) + exp(z[5] * T(0.3)));
    c[1] = atan2(z[7], T(1.5) + z[8] * z[8]) * z[18] + s * s * T(0.1);
  }
};

// A sum of functions of one input each: a diagonal Hessian.
struct SeparableSquares {
  template <typename T>
  void operator()(const T* z, T* c) const {
    using std::sin;
    c[0] = z[0] * z[0] * z[0] + T(3.0) * z[1] * z[1] + sin(z[2]);
  }
};

// The forward-over-reverse Hessian against central differences of the
// block's forward-mode gradient (Jet1, an independent code path), for
// declared linear inputs, several chunks of nonlinear inputs, and a
// separable block.
TEST(SparseNlpTest, ForwardOverReverseMatchesDifferencesOfTheGradient) {
  std::vector<int> chain_nonlinear(17);
  for (int i = 0; i < 17; ++i) chain_nonlinear[i] = i;
  const std::shared_ptr<const NlpFunction> functions[] = {
      MakeNlpFunction("mixed", 13, 4, MixedBlock{}, {0, 1, 2}),
      MakeNlpFunction("mixed_dense", 13, 4, MixedBlock{}),
      MakeNlpFunction("chain", 19, 2, ChainBlock{}, chain_nonlinear),
      MakeNlpFunction("separable", 3, 1, SeparableSquares{}, {}, false, true),
  };
  std::mt19937 rng(11);
  for (const auto& f : functions) {
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd z =
          testing::RandomVector(f->input_size(), 1.0, &rng);
      const Eigen::VectorXd w =
          testing::RandomVector(f->output_size(), 1.0, &rng);
      const Eigen::MatrixXd hessian = BlockWeightedHessian(*f, z, w);
      auto weighted_gradient = [&](const Eigen::VectorXd& v) {
        return Eigen::VectorXd(BlockJacobian(*f, v).transpose() * w);
      };
      EXPECT_GT(hessian.cwiseAbs().maxCoeff(), 0.1) << f->name();
      EXPECT_LE(RelativeDifference(hessian, CentralDifferenceJacobian(
                                                weighted_gradient, z, 1e-5)),
                1e-7)
          << f->name();
    }
  }
}

TEST(SparseNlpTest, RejectsInconsistentBlocks) {
  SparseNlp nlp;
  nlp.AddVariables(3, -1, 1, 0);
  auto rosen = MakeNlpFunction("rosenbrock", 2, 1, Rosenbrock{});
  EXPECT_THROW(nlp.AddObjectiveTerm(rosen, {0}), std::invalid_argument);
  EXPECT_THROW(nlp.AddObjectiveTerm(rosen, {1, 1}), std::invalid_argument);
  EXPECT_THROW(nlp.AddObjectiveTerm(rosen, {0, 3}), std::invalid_argument);
  EXPECT_THROW(nlp.AddConstraint(rosen, {0, 1}, Eigen::VectorXd::Zero(2),
                                 Eigen::VectorXd::Zero(2), "c"),
               std::invalid_argument);
}

// Hock & Schittkowski problem 71 (Hock, Schittkowski, "Test Examples for
// Nonlinear Programming Codes", 1981; Ipopt's own C++ example):
// f* = 17.0140173 at x* = (1, 4.7429994, 3.8211503, 1.3794082).
struct Hs071Objective {
  template <typename T>
  void operator()(const T* x, T* f) const {
    f[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
};
struct Hs071Constraints {
  template <typename T>
  void operator()(const T* x, T* c) const {
    c[0] = x[0] * x[1] * x[2] * x[3];
    c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
};

SparseNlp MakeHs071() {
  SparseNlp nlp;
  nlp.AddVariables(4, 1.0, 5.0, 1.0);
  nlp.SetInitial(1, 5.0);
  nlp.SetInitial(2, 5.0);
  nlp.AddObjectiveTerm(MakeNlpFunction("hs071_f", 4, 1, Hs071Objective{}),
                       {0, 1, 2, 3});
  nlp.AddConstraint(MakeNlpFunction("hs071_c", 4, 2, Hs071Constraints{}),
                    {0, 1, 2, 3}, Eigen::Vector2d(25.0, 40.0),
                    Eigen::Vector2d(kInfinity, 40.0), "hs071");
  nlp.Finalize();
  return nlp;
}

TEST(IpoptSolverTest, SolvesHs071WithExactAndQuasiNewtonHessians) {
  const SparseNlp nlp = MakeHs071();
  const Eigen::Vector4d expected(1.0, 4.7429994, 3.8211503, 1.3794082);
  for (bool exact : {true, false}) {
    IpoptSettings settings;
    settings.exact_hessian = exact;
    const IpoptResult result = SolveWithIpopt(nlp, settings);
    ASSERT_TRUE(result.converged) << result.status;
    EXPECT_NEAR(result.objective, 17.0140173, 1e-6);
    EXPECT_LE((result.x - expected).cwiseAbs().maxCoeff(), 1e-6);
    // Ipopt relaxes bounds by bound_relax_factor = 1e-8 relative (25 * 1e-8).
    EXPECT_LE(result.constraint_violation, 1e-6);
    EXPECT_GT(result.iterations, 0);
    if (exact) {
      EXPECT_GT(result.hessian_evaluations, 0);
    } else {
      EXPECT_EQ(result.hessian_evaluations, 0);
    }
  }
}

TEST(IpoptSolverTest, ReportsFailureAsStatus) {
  SparseNlp nlp = MakeHs071();
  IpoptSettings settings;
  settings.max_iterations = 2;
  const IpoptResult result = SolveWithIpopt(nlp, settings);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(result.x.size(), 4);  // the last iterate is kept

  // Infeasible: x1 x2 x3 x4 >= 25 with every x in [1, 2] (product <= 16).
  SparseNlp infeasible;
  infeasible.AddVariables(4, 1.0, 2.0, 1.5);
  infeasible.AddObjectiveTerm(
      MakeNlpFunction("hs071_f", 4, 1, Hs071Objective{}), {0, 1, 2, 3});
  infeasible.AddConstraint(MakeNlpFunction("hs071_c", 4, 2, Hs071Constraints{}),
                           {0, 1, 2, 3}, Eigen::Vector2d(25.0, 0.0),
                           Eigen::Vector2d(kInfinity, 40.0), "hs071");
  infeasible.Finalize();
  const IpoptResult failed = SolveWithIpopt(infeasible, IpoptSettings{});
  EXPECT_FALSE(failed.converged);
  EXPECT_EQ(failed.status, "Infeasible_Problem_Detected");
}

TEST(IpoptSolverTest, RejectsUnknownOption) {
  const SparseNlp nlp = MakeHs071();
  IpoptSettings settings;
  settings.options = {{"no_such_option", "3"}};
  EXPECT_THROW(SolveWithIpopt(nlp, settings), InputError);
  settings.options = {{"mu_strategy", "adaptive"}, {"max_iter", "50"}};
  EXPECT_TRUE(SolveWithIpopt(nlp, settings).converged);
}

// f(x) = sum_i (x_i^2 - 1)^2 + 0.3 x_i: f'' = 12 x^2 - 4 < 0 near x = 0, so
// Ipopt's inertia correction acts on the first iterations from x = 0.1.
struct TiltedDoubleWell {
  template <typename T>
  void operator()(const T* x, T* f) const {
    const T w = x[0] * x[0] - T(1.0);
    f[0] = w * w + T(0.3) * x[0];
  }
};

TEST(IpoptSolverTest, CarriedHessianShiftSavesInertiaCorrections) {
  SparseNlp nlp;
  const int n = 30;
  nlp.AddVariables(n, -3.0, 3.0, 0.1);
  auto well = MakeNlpFunction("tilted_double_well", 1, 1, TiltedDoubleWell{});
  for (int i = 0; i < n; ++i) nlp.AddObjectiveTerm(well, {i});
  nlp.Finalize();
  int corrections[2] = {0, 0};
  for (bool carry : {false, true}) {
    IpoptSettings settings;
    settings.carry_hessian_shift = carry;
    const IpoptResult result = SolveWithIpopt(nlp, settings);
    ASSERT_TRUE(result.converged) << result.status;
    for (int i = 0; i < n; ++i) {
      const double x = result.x[i];
      // A local minimum: f' = 4 x (x^2 - 1) + 0.3 = 0 and f'' > 0.
      EXPECT_NEAR(4.0 * x * (x * x - 1.0) + 0.3, 0.0, 1e-6) << carry;
      EXPECT_GT(12.0 * x * x - 4.0, 0.0) << carry;
    }
    corrections[carry] = result.inertia_corrections;
  }
  EXPECT_GT(corrections[false], 0);
  EXPECT_LT(corrections[true], corrections[false]);
}

// 0.1 (x_0 x_1)^2: couples neighbouring wells with an off-diagonal
// Hessian entry 0.4 x_0 x_1 that changes with the iterate.
struct ProductCoupling {
  template <typename T>
  void operator()(const T* x, T* f) const {
    const T p = x[0] * x[1];
    f[0] = T(0.1) * p * p;
  }
};

// The inertia forecast (ipopt_ldl_bridge.h) on coupled tilted double wells
// from x = 0.1, where the first iterations need Ipopt's inertia correction:
// the same local minimum, with fewer factorizations.
TEST(IpoptSolverTest, InertiaForecastSavesUnshiftedFactorizations) {
  SparseNlp nlp;
  const int n = 30;
  nlp.AddVariables(n, -3.0, 3.0, 0.1);
  auto well = MakeNlpFunction("tilted_double_well", 1, 1, TiltedDoubleWell{});
  auto coupling = MakeNlpFunction("product_coupling", 2, 1, ProductCoupling{});
  for (int i = 0; i < n; ++i) nlp.AddObjectiveTerm(well, {i});
  for (int i = 0; i + 1 < n; ++i) nlp.AddObjectiveTerm(coupling, {i, i + 1});
  nlp.Finalize();
  IpoptResult results[2];
  for (bool forecast : {false, true}) {
    IpoptSettings settings;
    settings.inertia_forecast = forecast;
    results[forecast] = SolveWithIpopt(nlp, settings);
    ASSERT_TRUE(results[forecast].converged) << results[forecast].status;
  }
  EXPECT_EQ(results[false].ldl_forecasts, 0);
  EXPECT_GT(results[true].ldl_forecasts, 0);
  EXPECT_LT(results[true].ldl_factorizations,
            results[false].ldl_factorizations);
  // The same minimum: the gradient vanishes at both (the wells' and the
  // couplings' terms, f' of TiltedDoubleWell and ProductCoupling).
  for (const IpoptResult& result : results) {
    const Eigen::VectorXd& x = result.x;
    for (int i = 0; i < n; ++i) {
      double gradient = 4.0 * x[i] * (x[i] * x[i] - 1.0) + 0.3;
      if (i > 0) gradient += 0.2 * x[i] * x[i - 1] * x[i - 1];
      if (i + 1 < n) gradient += 0.2 * x[i] * x[i + 1] * x[i + 1];
      EXPECT_NEAR(gradient, 0.0, 1e-6) << i;
    }
  }
  EXPECT_LE((results[true].x - results[false].x).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace workbench
