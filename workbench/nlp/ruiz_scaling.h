#ifndef WORKBENCH_NLP_RUIZ_SCALING_H_
#define WORKBENCH_NLP_RUIZ_SCALING_H_

#include <vector>

namespace workbench {

// Symmetric Ruiz equilibration of the symmetric matrix K given by `nnz`
// entries (rows[e], cols[e], values[e]), one triangle, 0-based (D. Ruiz,
// "A scaling algorithm to equilibrate both rows and columns norms in
// matrices", RAL-TR-2001-034, 2001): S starts at I, and each of `passes`
// passes divides row and column k by the square root of row k's largest
// |entry| of S K S. Writes S (size n) to `scaling`, the entries of S K S
// (size nnz) to `scaled` and each row's largest |entry| of S K S (size n;
// 0 for a row without a nonzero value) to `row_max`.
void RuizEquilibrate(int n, int nnz, const int* rows, const int* cols,
                     const double* values, int passes,
                     std::vector<double>* scaling, std::vector<double>* scaled,
                     std::vector<double>* row_max);

// The `nnz` entries (rows[e], cols[e]) of a matrix with n columns grouped
// by column (a counting sort), each column's in input order: column j's
// are places p = start[j] .. start[j + 1] - 1, input entry entries[p] in
// row row_of[p]. The layout RuizEquilibrateByColumns reads.
struct EntriesByColumn {
  std::vector<int> start, entries, row_of;
};
EntriesByColumn GroupEntriesByColumn(int n, int nnz, const int* rows,
                                     const int* cols);

// The same equilibration of the entries of one triangle grouped by
// columns: column j's entries are p = column_start[j] ..
// column_start[j + 1] - 1, in rows rows[p], with values[p]; `scaled` is
// written in that order. Every entry's |S K S| value is the same product
// as RuizEquilibrate's with rows[e] its row and cols[e] = j, and a maximum
// does not depend on the order it is taken in, so S, S K S and the row
// maxima equal RuizEquilibrate's for the same entries, to the bit. Column
// j's own maximum is kept in a register while its entries are read in
// sequence.
void RuizEquilibrateByColumns(int n, const int* column_start, const int* rows,
                              const double* values, int passes,
                              std::vector<double>* scaling,
                              std::vector<double>* scaled,
                              std::vector<double>* row_max);

}  // namespace workbench

#endif  // WORKBENCH_NLP_RUIZ_SCALING_H_
