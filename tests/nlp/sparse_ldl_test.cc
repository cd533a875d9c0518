// Tests of the sparse LDLᵀ factorization and its use as Ipopt's linear
// solver. References: dense LU and eigenvalues of the same matrices from
// Eigen (an independent code path), and Ipopt with MUMPS.
#include "workbench/nlp/sparse_ldl.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "workbench/nlp/ipopt_solver.h"
#include "workbench/nlp/ruiz_scaling.h"
#include "workbench/nlp/sparse_nlp.h"

namespace workbench {
namespace {

// A KKT matrix [H Jᵀ; J 0]: a sparse random J (m × n, full row rank with
// probability one) and a dense symmetric H with eigenvalues
// `h_eigenvalues` (a random rotation of their diagonal).
struct KktMatrix {
  Eigen::MatrixXd dense;
  std::vector<int> rows, cols;  // lower triangle, with a duplicate split
  std::vector<double> values;
};

KktMatrix MakeKkt(const Eigen::VectorXd& h_eigenvalues, int m, unsigned seed) {
  const int n = static_cast<int>(h_eigenvalues.size());
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd q = Eigen::MatrixXd::NullaryExpr(
      n, n, [&](Eigen::Index, Eigen::Index) { return normal(rng); });
  q = Eigen::HouseholderQR<Eigen::MatrixXd>(q).householderQ();
  const Eigen::MatrixXd h = q * h_eigenvalues.asDiagonal() * q.transpose();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(m, n);
  std::uniform_int_distribution<int> column(0, n - 1);
  for (int r = 0; r < m; ++r) {
    j(r, r % n) = 1.0 + std::abs(normal(rng));
    for (int t = 0; t < 2; ++t) j(r, column(rng)) += normal(rng);
  }
  KktMatrix kkt;
  kkt.dense = Eigen::MatrixXd::Zero(n + m, n + m);
  kkt.dense.topLeftCorner(n, n) = h;
  kkt.dense.bottomLeftCorner(m, n) = j;
  kkt.dense.topRightCorner(n, m) = j.transpose();
  for (int c = 0; c < n + m; ++c) {
    for (int r = c; r < n + m; ++r) {
      const double v = kkt.dense(r, c);
      if (v == 0.0 && r != c) continue;
      if (r == c) {  // the diagonal in two parts, as Ipopt gives W and Σ
        kkt.rows.insert(kkt.rows.end(), {r, r});
        kkt.cols.insert(kkt.cols.end(), {c, c});
        kkt.values.insert(kkt.values.end(), {0.25 * v, 0.75 * v});
      } else if ((r + c) % 2 == 0) {  // either triangle is accepted
        kkt.rows.push_back(c);
        kkt.cols.push_back(r);
        kkt.values.push_back(v);
      } else {
        kkt.rows.push_back(r);
        kkt.cols.push_back(c);
        kkt.values.push_back(v);
      }
    }
  }
  return kkt;
}

int NegativeEigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  return static_cast<int>((lambda.array() < 0.0).count());
}

TEST(SparseLdlTest, SolvesQuasiDefiniteKktLikeDenseLu) {
  const int n = 12, m = 5;
  Eigen::VectorXd eig = Eigen::VectorXd::LinSpaced(n, 0.5, 40.0);
  const KktMatrix kkt = MakeKkt(eig, m, 7);
  SparseLdl ldl;
  ASSERT_TRUE(ldl.Analyze(n + m, n, static_cast<int>(kkt.rows.size()),
                          kkt.rows.data(), kkt.cols.data()));
  const SparseLdl::FactorInfo info = ldl.Factorize(kkt.values.data());
  EXPECT_TRUE(ldl.complete());
  EXPECT_EQ(info.negative_pivots, m);  // H ≻ 0: inertia (n, m, 0)
  EXPECT_EQ(NegativeEigenvalues(kkt.dense), m);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n + m, -1.0, 2.0);
  Eigen::VectorXd x = b;
  ldl.Solve(x.data());
  const Eigen::VectorXd reference = kkt.dense.partialPivLu().solve(b);
  EXPECT_LE((x - reference).cwiseAbs().maxCoeff(),
            1e-10 * reference.cwiseAbs().maxCoeff());
}

// The scaling by columns (SparseLdl's) against the scaling of the same
// entries in input order (PivotingLdl's), an independent loop: a maximum
// does not depend on its order, so both give the same S, S K S and row
// maxima, to the bit. Entries of both signs spanning 12 orders of
// magnitude, duplicates, an empty row and a diagonal entry of zero.
TEST(SparseLdlTest, RuizByColumnsEqualsRuizByEntriesToTheBit) {
  const int n = 40;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> index(0, n - 2);  // row n - 1 empty
  std::uniform_real_distribution<double> exponent(-6.0, 6.0), sign(-1.0, 1.0);
  std::vector<int> rows, cols;
  std::vector<double> values;
  for (int e = 0; e < 300; ++e) {
    const int a = index(rng), b = index(rng);
    rows.push_back(std::min(a, b));
    cols.push_back(std::max(a, b));
    values.push_back((sign(rng) < 0.0 ? -1.0 : 1.0) *
                     std::pow(10.0, exponent(rng)));
  }
  rows.push_back(5);
  cols.push_back(5);
  values.push_back(0.0);
  const int nnz = static_cast<int>(values.size());
  // The same entries grouped by columns, input order inside a column.
  std::vector<int> start(n + 1, 0), order;
  for (int e = 0; e < nnz; ++e) ++start[cols[e] + 1];
  for (int j = 0; j < n; ++j) start[j + 1] += start[j];
  for (int j = 0; j < n; ++j) {
    for (int e = 0; e < nnz; ++e) {
      if (cols[e] == j) order.push_back(e);
    }
  }
  std::vector<int> column_rows;
  std::vector<double> column_values;
  for (int e : order) {
    column_rows.push_back(rows[e]);
    column_values.push_back(values[e]);
  }
  std::vector<double> s1, scaled1, max1, s2, scaled2, max2;
  RuizEquilibrate(n, nnz, rows.data(), cols.data(), values.data(), 3, &s1,
                  &scaled1, &max1);
  RuizEquilibrateByColumns(n, start.data(), column_rows.data(),
                           column_values.data(), 3, &s2, &scaled2, &max2);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(s1[k], s2[k]) << k;
    EXPECT_EQ(max1[k], max2[k]) << k;
  }
  for (int p = 0; p < nnz; ++p) EXPECT_EQ(scaled1[order[p]], scaled2[p]) << p;
  EXPECT_EQ(max2[n - 1], 0.0);  // the empty row
  EXPECT_EQ(s2[n - 1], 1.0);
  // Equilibrated: every nonempty row's largest entry near 1 (three passes
  // from 12 orders of magnitude).
  for (int k = 0; k + 1 < n; ++k) {
    if (max2[k] > 0.0) {
      EXPECT_GT(max2[k], 1e-2) << k;
      EXPECT_LT(max2[k], 1e2) << k;
    }
  }
}

TEST(SparseLdlTest, CountsNegativeCurvatureOfAnIndefiniteHessian) {
  // Two negative eigenvalues of H: with J of rank m the KKT matrix has
  // m + (negative curvature off the constraints' null space) negative
  // eigenvalues; the pivots must count exactly what Eigen counts.
  const int n = 10, m = 3;
  Eigen::VectorXd eig = Eigen::VectorXd::LinSpaced(n, 1.0, 10.0);
  eig[2] = -3.0;
  eig[7] = -0.7;
  int with_negative_curvature = 0;
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    const KktMatrix kkt = MakeKkt(eig, m, seed);
    SparseLdl ldl;
    ASSERT_TRUE(ldl.Analyze(n + m, n, static_cast<int>(kkt.rows.size()),
                            kkt.rows.data(), kkt.cols.data()));
    const int expected = NegativeEigenvalues(kkt.dense);
    if (expected > m) ++with_negative_curvature;
    EXPECT_EQ(ldl.Factorize(kkt.values.data()).negative_pivots, expected)
        << seed;
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(n + m);
    Eigen::VectorXd x = b;
    ldl.Solve(x.data());
    EXPECT_LE((kkt.dense * x - b).cwiseAbs().maxCoeff(), 1e-10) << seed;

    // Stopping past m negative pivots (the inertia Ipopt asks for): only
    // the matrices with negative curvature on J's null space stop.
    const SparseLdl::FactorInfo stopped = ldl.Factorize(kkt.values.data(), m);
    EXPECT_EQ(stopped.stopped_early, expected > m) << seed;
    EXPECT_EQ(stopped.negative_pivots, std::min(expected, m + 1)) << seed;
    EXPECT_EQ(ldl.complete(), expected == m) << seed;
  }
  // Both branches ran: some seeds put negative curvature on the null space.
  EXPECT_GE(with_negative_curvature, 2);
  EXPECT_LT(with_negative_curvature, 6);
}

TEST(SparseLdlTest, RejectsIndicesOutOfRange) {
  SparseLdl ldl;
  const int rows[] = {0, 3}, cols[] = {0, 1};
  EXPECT_FALSE(ldl.Analyze(3, 2, 2, rows, cols));
  const int negative[] = {-1};
  EXPECT_FALSE(ldl.Analyze(3, 2, 1, negative, cols));
  EXPECT_FALSE(ldl.Analyze(3, 4, 0, rows, cols));  // more primal rows than n
}

// min Σ (x_i − i)² + x_i x_{i+1} subject to x_i + x_{i+1} + x_{i+2} = 1 and
// 0 ≤ x_i ≤ 5: equality and bound multipliers, a nonconvex objective
// term (x_i x_{i+1}) the inertia must see.
struct ChainObjective {
  template <typename T>
  void operator()(const T* x, T* f) const {
    f[0] = (x[0] - T(1.0)) * (x[0] - T(1.0)) + T(1.5) * x[0] * x[1];
  }
};
struct ChainConstraint {
  template <typename T>
  void operator()(const T* x, T* c) const {
    c[0] = x[0] + x[1] * x[1] + x[2];
  }
};

SparseNlp MakeChain(int n) {
  SparseNlp nlp;
  nlp.AddVariables(n, 0.0, 5.0, 0.5);
  auto objective = MakeNlpFunction("chain_f", 2, 1, ChainObjective{});
  auto constraint = MakeNlpFunction("chain_c", 3, 1, ChainConstraint{});
  for (int i = 0; i + 1 < n; ++i) nlp.AddObjectiveTerm(objective, {i, i + 1});
  for (int i = 0; i + 2 < n; i += 2) {
    nlp.AddConstraint(constraint, {i, i + 1, i + 2},
                      Eigen::VectorXd::Constant(1, 1.0),
                      Eigen::VectorXd::Constant(1, 1.0), "chain");
  }
  nlp.Finalize();
  return nlp;
}

// Every MA27-interface linear solver (SparseLdl handing over to
// PivotingLdl or to MUMPS, PivotingLdl throughout) reaches Ipopt's optimum
// with MUMPS.
TEST(SparseLdlTest, IpoptWithLdlReachesMumpsOptimum) {
  const SparseNlp nlp = MakeChain(41);
  IpoptSettings mumps;
  mumps.linear_solver = "mumps";
  const IpoptResult reference = SolveWithIpopt(nlp, mumps);
  ASSERT_TRUE(reference.converged) << reference.status;
  EXPECT_EQ(reference.ldl_factorizations, 0);
  for (const char* name : {"ldl", "ldl_mumps", "pivoting_ldl"}) {
    SCOPED_TRACE(name);
    IpoptSettings ldl;
    ldl.linear_solver = name;
    const IpoptResult result = SolveWithIpopt(nlp, ldl);
    ASSERT_TRUE(result.converged) << result.status;
    EXPECT_GT(result.ldl_factorizations, 0);
    EXPECT_NEAR(result.objective, reference.objective, 1e-7);
    EXPECT_LE((result.x - reference.x).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LE(result.constraint_violation, 1e-6);
  }
}

TEST(SparseLdlTest, UnknownLinearSolverIsInvalid) {
  IpoptSettings settings;
  settings.linear_solver = "ma57";
  std::string why;
  EXPECT_FALSE(settings.IsValid(&why));
  EXPECT_NE(why.find("ldl, ldl_mumps, pivoting_ldl or mumps, got 'ma57'"),
            std::string::npos)
      << why;
}

}  // namespace
}  // namespace workbench
