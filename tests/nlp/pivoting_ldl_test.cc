// Tests of the multifrontal LDLᵀ with threshold pivoting. References: the
// eigenvalues (inertia) and a dense LU solve of the same matrices from
// Eigen, an independent code path.
#include "workbench/nlp/pivoting_ldl.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace workbench {
namespace {

struct SparseSymmetric {
  Eigen::MatrixXd dense;
  std::vector<int> rows, cols;  // either triangle, diagonal split in two
  std::vector<double> values;
};

// The entries of `dense` (symmetric) as Ipopt hands them over: one
// triangle per entry, picked at random, and the diagonal in two parts.
SparseSymmetric FromDense(const Eigen::MatrixXd& dense, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution coin;
  SparseSymmetric m;
  m.dense = dense;
  for (int c = 0; c < dense.cols(); ++c) {
    for (int r = c; r < dense.rows(); ++r) {
      const double v = dense(r, c);
      if (r == c) {
        m.rows.insert(m.rows.end(), {r, r});
        m.cols.insert(m.cols.end(), {c, c});
        m.values.insert(m.values.end(), {0.25 * v, 0.75 * v});
      } else if (v != 0.0) {
        const bool upper = coin(rng);
        m.rows.push_back(upper ? c : r);
        m.cols.push_back(upper ? r : c);
        m.values.push_back(v);
      }
    }
  }
  return m;
}

// A KKT matrix [H Jᵀ; J −δI] of a trajectory-like problem: `knots` blocks
// of `per_knot` variables, H block diagonal (each block random symmetric,
// its first `zero_diagonal` variables without a diagonal entry), J with
// `rows_per_knot` rows coupling each knot to the next (defect-like), so
// the matrix is banded and sparse. δ = 0 gives the exact KKT matrix.
Eigen::MatrixXd TrajectoryKkt(int knots, int per_knot, int rows_per_knot,
                              int zero_diagonal, double delta, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  const int n = knots * per_knot;
  const int m = (knots - 1) * rows_per_knot;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n + m, n + m);
  for (int b = 0; b < knots; ++b) {
    for (int i = 0; i < per_knot; ++i) {
      for (int j = 0; j <= i; ++j) {
        if (i == j && i < zero_diagonal) continue;
        if (i != j && (i + j) % 3 != 0) continue;
        const double v = normal(rng);
        k(b * per_knot + i, b * per_knot + j) = v;
        k(b * per_knot + j, b * per_knot + i) = v;
      }
    }
  }
  for (int b = 0; b + 1 < knots; ++b) {
    for (int r = 0; r < rows_per_knot; ++r) {
      const int row = n + b * rows_per_knot + r;
      for (int t = 0; t < 3; ++t) {
        const int col = b * per_knot + (r + 5 * t) % (2 * per_knot);
        const double v = normal(rng);
        k(row, col) += v;
        k(col, row) += v;
      }
      k(row, row) = -delta;
    }
  }
  return k;
}

int NegativeEigenvalues(const Eigen::MatrixXd& dense) {
  const Eigen::VectorXd ev =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues();
  return static_cast<int>((ev.array() < 0.0).count());
}

// Factorizes and solves `m`, checking the inertia against Eigen's
// eigenvalues and the solution against the residual of K x = b.
PivotingLdl::FactorInfo CheckMatrix(const SparseSymmetric& m, unsigned seed) {
  const int n = static_cast<int>(m.dense.rows());
  PivotingLdl ldl;
  EXPECT_TRUE(ldl.Analyze(n, static_cast<int>(m.rows.size()), m.rows.data(),
                          m.cols.data()));
  const PivotingLdl::FactorInfo info = ldl.Factorize(m.values.data());
  EXPECT_EQ(info.zero_pivots, 0);
  EXPECT_EQ(info.negative_pivots, NegativeEigenvalues(m.dense));
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(
      n, [&](Eigen::Index) { return normal(rng); });
  Eigen::VectorXd x = b;
  ldl.Solve(x.data());
  const Eigen::VectorXd reference = m.dense.fullPivLu().solve(b);
  const double scale = m.dense.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff();
  EXPECT_LE((m.dense * x - b).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LE((x - reference).cwiseAbs().maxCoeff(),
            1e-8 * reference.cwiseAbs().maxCoeff());
  return info;
}

TEST(PivotingLdlTest, RandomSparseIndefiniteMatrices) {
  int checked = 0, two_by_two = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    std::bernoulli_distribution sparse(0.08), zero_diagonal(0.3);
    const int n = 40 + static_cast<int>(seed);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int c = 0; c < n; ++c) {
      for (int r = c; r < n; ++r) {
        if (r == c ? zero_diagonal(rng) : !sparse(rng)) continue;
        a(r, c) = a(c, r) = normal(rng);
      }
    }
    a(n - 1, 0) = a(0, n - 1) = 1.0;  // connected ends
    if (std::abs(a.determinant()) < 1e-8) continue;
    SCOPED_TRACE(seed);
    two_by_two += CheckMatrix(FromDense(a, seed), seed).two_by_two;
    ++checked;
  }
  EXPECT_GE(checked, 15);
  EXPECT_GT(two_by_two, 0);
  RecordProperty("matrices", checked);
  RecordProperty("two_by_two_pivots", two_by_two);
}

TEST(PivotingLdlTest, TrajectoryKktMatricesNeedTwoByTwoPivots) {
  int two_by_two = 0, delayed = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(seed);
    const Eigen::MatrixXd k = TrajectoryKkt(12, 9, 6, 4, 0.0, seed);
    const PivotingLdl::FactorInfo info = CheckMatrix(FromDense(k, seed), seed);
    two_by_two += info.two_by_two;
    delayed += info.delayed_pivots;
  }
  // Zero diagonals make 1×1 pivots fail the threshold test: the 2×2 and
  // delayed paths ran.
  EXPECT_GT(two_by_two, 0);
  EXPECT_GT(delayed, 0);
  RecordProperty("two_by_two_pivots", two_by_two);
  RecordProperty("delayed_pivots", delayed);
}

TEST(PivotingLdlTest, RegularizedDualBlock) {
  const Eigen::MatrixXd k = TrajectoryKkt(20, 7, 5, 2, 1e-8, 3);
  CheckMatrix(FromDense(k, 3), 3);
}

TEST(PivotingLdlTest, SingularMatrixHasZeroPivots) {
  Eigen::MatrixXd k = TrajectoryKkt(6, 5, 3, 0, 0.0, 5);
  const int last = static_cast<int>(k.rows()) - 1;
  k.row(last).setZero();  // a dependent (empty) constraint row
  k.col(last).setZero();
  const SparseSymmetric m = FromDense(k, 5);
  PivotingLdl ldl;
  ASSERT_TRUE(ldl.Analyze(static_cast<int>(k.rows()),
                          static_cast<int>(m.rows.size()), m.rows.data(),
                          m.cols.data()));
  EXPECT_GE(ldl.Factorize(m.values.data()).zero_pivots, 1);
}

TEST(PivotingLdlTest, IndexOutOfRangeIsRejected) {
  const std::vector<int> rows = {0, 3}, cols = {0, 1};
  PivotingLdl ldl;
  EXPECT_FALSE(ldl.Analyze(3, 2, rows.data(), cols.data()));
}

}  // namespace
}  // namespace workbench
