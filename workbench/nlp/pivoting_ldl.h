#ifndef WORKBENCH_NLP_PIVOTING_LDL_H_
#define WORKBENCH_NLP_PIVOTING_LDL_H_

#include <vector>

namespace workbench {

// Sparse LDLᵀ factorization of a symmetric indefinite matrix with
// threshold pivoting, P S K S Pᵀ = L D Lᵀ, D block diagonal with 1×1 and
// 2×2 blocks: the multifrontal method (Duff and Reid, ACM TOMS 9(3), 1983)
// in SuiteSparse AMD's order (postordered elimination tree, fundamental
// supernodes), each front's fully summed block factorized densely with the
// 1×1 / 2×2 pivot test of MA57 (Duff, ACM TOMS 30(2), 2004):
//
//   1×1 pivot f_jj:        |f_jj| ≥ u max_{i≠j} |f_ij|,
//   2×2 pivot D on (j, r): |D⁻¹| [γ_j; γ_r] ≤ [1/u; 1/u],  γ the columns'
//                          largest entries outside D,
//
// over the whole front (its contribution rows too), so |L| ≤ 1/u. Columns
// no pivot passes for are delayed to the parent's front; at a root every
// remaining column is eliminated. S is a symmetric Ruiz equilibration. The
// inertia is exact (Sylvester's law of inertia on D), up to pivots below
// `zero_pivot`, counted as zero (K singular).
class PivotingLdl {
 public:
  struct Settings {
    double pivot_threshold = 1e-2;  // u
    double zero_pivot = 1e-13;      // |pivot| (scaled) taken as zero
    int scaling_passes = 3;         // Ruiz passes per factorization
  };
  struct FactorInfo {
    int negative_pivots = 0;  // negative eigenvalues of D
    int zero_pivots = 0;      // K singular when > 0
    int delayed_pivots = 0;   // columns passed to a parent front
    int two_by_two = 0;       // 2×2 pivots
  };

  PivotingLdl() = default;
  explicit PivotingLdl(const Settings& settings) : settings_(settings) {}

  // Pattern of K from `nnz` entries (row, column), 0-based, of either
  // triangle; duplicates add up. Returns false for an index out of range.
  bool Analyze(int n, int nnz, const int* rows, const int* cols);
  // Factorizes K with `values` in the order of Analyze's entries.
  FactorInfo Factorize(const double* values);
  // Overwrites `rhs` (size n) with K⁻¹ rhs (zero pivots solved as if they
  // were `zero_pivot`).
  void Solve(double* rhs) const;
  int dimension() const { return n_; }
  // The pivot threshold u of later factorizations (MA27's CNTL(1)).
  void set_pivot_threshold(double u) { settings_.pivot_threshold = u; }

 private:
  // A front's indices are the children's delayed columns, then its own
  // columns and rows (its "local" part, in the order of `first` ..
  // `first + columns - 1` and `rows`), so an index of the local part sits
  // at its local position plus the number of delayed columns.
  struct Supernode {
    int first = 0, columns = 0;  // its columns, in pivot order
    std::vector<int> rows;       // structural rows below its columns
    std::vector<int> children;
    int parent = -1;           // -1 at a root
    std::vector<int> entries;  // input entries of its columns, in order
    // An entry's place in the column order (`scaled_`) and its row's and
    // column's local positions; `places` has the entries in that order.
    struct Place {
      int slot, row, col;
    };
    std::vector<Place> places;
    std::vector<int> rows_in_parent;  // local positions of `rows` there
  };
  // One front: its indices after pivoting (eliminated first) and its
  // dense matrix (column-major, both triangles), whose first `eliminated`
  // columns hold L's and whose trailing block is the contribution to the
  // parent (the delayed columns first); D.
  struct Front {
    std::vector<int> index;
    std::vector<double> f;
    int eliminated = 0;
    int delayed = 0;
    std::vector<double> d;        // diagonal of D
    std::vector<double> d_off;    // D(k+1, k) of a 2×2 block at k, else 0
    std::vector<char> block_two;  // k starts a 2×2 block
  };
  // Fundamental supernodes of the elimination tree `parent` with L's
  // column patterns, amalgamated, and the input entries of each.
  void BuildSupernodes(const std::vector<int>& parent,
                       const std::vector<std::vector<int>>& pattern);
  // Each supernode's entry slots and local positions, and its rows' local
  // positions in its parent, from each input entry's `slot` in the column
  // order.
  void LocateEntries(const std::vector<int>& slot);
  void Scale(const double* values);
  // Eliminates the fully summed columns [0, summed) of `front` with
  // threshold pivoting; all of them when `force`.
  void FactorFront(int summed, bool force, Front* front,
                   FactorInfo* info) const;

  Settings settings_;
  int n_ = 0, nnz_ = 0;
  std::vector<int> order_;      // order_[k]: original index of pivot k
  std::vector<int> entry_row_;  // permuted, row ≥ column
  std::vector<int> entry_col_;
  std::vector<Supernode> supernodes_;  // children before parents
  std::vector<Front> fronts_;
  // The lower triangle by columns: entries sorted by their column (the
  // column order), as indices into the input entries, with their rows and,
  // for each factorization, their values in that order.
  std::vector<int> col_start_, col_entries_, col_rows_;
  std::vector<double> column_values_;
  std::vector<double> scaling_;  // S, in pivot order
  std::vector<double> scaled_;   // S K S entries, in the column order
  std::vector<double> row_max_;  // S K S's largest |entry| per row
  mutable std::vector<double> work_;
  mutable std::vector<double> scratch_[2];  // FactorFront's columns
  std::vector<int> map_;   // a child's contribution rows in its parent
  std::vector<int> runs_;  // where map_'s runs of consecutive rows start
};

}  // namespace workbench

#endif  // WORKBENCH_NLP_PIVOTING_LDL_H_
