#ifndef WORKBENCH_NLP_SPARSE_LDL_H_
#define WORKBENCH_NLP_SPARSE_LDL_H_

#include <vector>

namespace workbench {

// Sparse LDLᵀ factorization of a symmetric KKT matrix
//
//   K = [ H   Jᵀ ]   (primal rows first, then the m dual rows),
//       [ J   C  ]
//
// for the interior-point steps of Ipopt (ipopt_ldl_bridge.h). 1×1 pivots
// only, in an approximate minimum degree order (Amestoy, Davis and Duff,
// SIAM J. Matrix Anal. Appl. 17(4), 1996; SuiteSparse AMD), the up-looking
// row-by-row algorithm (Davis, Direct Methods for Sparse Linear Systems,
// SIAM 2006, ch. 4). Without pivoting, a zero dual diagonal would break
// the factorization, so the factorized matrix is the regularized
//
//   K̃ = S K S + diag(0, −δ I),  S a symmetric equilibration scaling,
//
// which is quasi-definite when H is positive definite and then has an
// LDLᵀ factorization in every order (Vanderbei, SIAM J. Optim. 5(1),
// 1995). The inertia is read from the signs of D (Sylvester's law of
// inertia: D is congruent to K̃, whose inertia equals K's when δ is below
// K's smallest singular value). A pivot still below a floor is raised to
// it (static pivoting). Solves refine iteratively against K itself, so δ
// and the floor change the solution only where K is near-singular.
class SparseLdl {
 public:
  struct Settings {
    double dual_regularization = 1e-9;  // δ, on the scaled matrix
    // |pivot| below this (scaled) is replaced by ± the value, with the sign
    // the quasi-definite pattern expects (+ primal, − dual).
    double tiny_pivot = 1e-8;
    // A pivot below this fraction of the terms it sums is taken as zero
    // (K singular).
    double cancellation = 1e-13;
    int scaling_passes = 3;  // Ruiz equilibration passes per factorization
    // Iterative refinement against K: at most this many steps per solve,
    // until the relative residual (∞-norm, scaled) is below the tolerance
    // or stops halving. Ipopt's own refinement of the full step asks for
    // 1e-10 (its residual_ratio_max).
    int refinement_steps = 10;
    double refinement_tolerance = 1e-10;
  };

  struct FactorInfo {
    int negative_pivots = 0;
    int perturbed_pivots = 0;    // pivots replaced under `tiny_pivot`
    int singular_pivots = 0;     // dual pivots found zero or cancelled
                                 // (K singular: a dependent constraint)
    bool stopped_early = false;  // more negative pivots than `stop_above`
  };

  SparseLdl() = default;
  explicit SparseLdl(const Settings& settings) : settings_(settings) {}

  // Pattern of K from `nnz` entries (row, column), 0-based, of either
  // triangle; duplicates add up. Rows num_primal..n-1 are dual rows.
  // Returns false for an index out of range.
  bool Analyze(int n, int num_primal, int nnz, const int* rows,
               const int* cols);

  // Factorizes K with `values` in the order of Analyze's entries. Stops as
  // soon as more than `stop_above` pivots are negative (then the inertia
  // is known to be wrong and the factor unusable); -1 never stops.
  FactorInfo Factorize(const double* values, int stop_above = -1);

  // Overwrites `rhs` (size n) with K⁻¹ rhs; returns the relative residual
  // left (∞-norm, in the scaled space). Uses the object's work vectors: one
  // solve at a time per object.
  double Solve(double* rhs) const;

  int dimension() const { return n_; }
  // False after a factorization that stopped early.
  bool complete() const { return complete_; }
  long factor_entries() const { return static_cast<long>(l_rows_.size()); }

 private:
  // Analyze's symbolic steps: the elimination tree, the pattern of L and
  // its rows (AnalyzeFactor), the rows of K (AnalyzeRows).
  void AnalyzeFactor();
  void AnalyzeRows();
  void Scale(const double* values);
  void SolveFactored(double* x) const;  // K̃⁻¹ in the permuted, scaled space
  // r = b − S K S x in the permuted space (upper-stored, symmetric).
  void Residual(const double* x, const double* b, double* r) const;

  Settings settings_;
  int n_ = 0, num_primal_ = 0, nnz_ = 0;
  bool complete_ = false;
  std::vector<int> order_;      // order_[k]: original row of pivot k
  std::vector<int> position_;   // inverse of order_
  std::vector<int> entry_row_;  // permuted (row ≤ column) of each entry
  std::vector<int> entry_col_;
  // Upper triangle of the permuted K by columns: entries sorted by column
  // (the column order), as indices into the input entries, with their rows
  // and, for each factorization, their values in that order (read in
  // sequence by the scaling and the factorization).
  std::vector<int> col_start_, col_entries_, col_rows_;
  std::vector<double> column_values_;
  // Both triangles of the permuted K by rows: row k's entries are
  // kkt_row_entry_[kkt_row_start_[k] ...] (places in the column order, in
  // input order), with their columns in kkt_row_column_ and their S K S
  // values in kkt_row_value_ (copied by Scale, so the residual reads them
  // in order).
  std::vector<int> kkt_row_start_, kkt_row_entry_, kkt_row_column_;
  std::vector<double> kkt_row_value_;
  std::vector<int> l_start_;  // column starts of L (strictly lower)
  std::vector<int> l_rows_;
  // Rows of L (strictly lower), as Factorize computes them: the columns i
  // of row k at row_columns_[row_start_[k] ...], and the index of L(k, i)
  // in l_rows_ / l_values_.
  std::vector<int> row_start_, row_columns_, row_slots_;
  std::vector<double> l_values_;
  std::vector<double> pivots_;           // D
  std::vector<double> scaling_;          // S, in pivot order
  std::vector<double> scaled_;           // S K S entries, column order
  std::vector<double> row_max_;          // S K S's largest |entry| per row
  std::vector<char> zero_row_;           // rows of K without a nonzero value
  mutable std::vector<double> work_[4];  // Solve's b, x, r, dx
};

}  // namespace workbench

#endif  // WORKBENCH_NLP_SPARSE_LDL_H_
