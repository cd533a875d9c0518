#ifndef WORKBENCH_NLP_AMD_ORDER_H_
#define WORKBENCH_NLP_AMD_ORDER_H_

#include <vector>

namespace workbench {

// A fill-reducing order of a symmetric pattern by approximate minimum
// degree (Amestoy, Davis and Duff, SIAM J. Matrix Anal. Appl. 17(4), 1996;
// SuiteSparse AMD): `order`[k] is the index of pivot k. The pattern is
// `nnz` entries (row, column), 0-based, of either triangle (the diagonal
// and duplicates are ignored). False when AMD fails.
bool AmdOrder(int n, int nnz, const int* rows, const int* cols,
              std::vector<int>* order);

}  // namespace workbench

#endif  // WORKBENCH_NLP_AMD_ORDER_H_
