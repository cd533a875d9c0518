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

}  // namespace workbench

#endif  // WORKBENCH_NLP_RUIZ_SCALING_H_
