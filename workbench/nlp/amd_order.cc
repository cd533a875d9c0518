#include "workbench/nlp/amd_order.h"

#include <suitesparse/amd.h>

namespace workbench {

bool AmdOrder(int n, int nnz, const int* rows, const int* cols,
              std::vector<int>* order) {
  // Both triangles by columns, no diagonal.
  std::vector<int> start(n + 1, 0);
  for (int e = 0; e < nnz; ++e) {
    if (rows[e] == cols[e]) continue;
    ++start[rows[e] + 1];
    ++start[cols[e] + 1];
  }
  for (int j = 0; j < n; ++j) start[j + 1] += start[j];
  std::vector<int> adjacent(start[n]);
  std::vector<int> next(start.begin(), start.end() - 1);
  for (int e = 0; e < nnz; ++e) {
    if (rows[e] == cols[e]) continue;
    adjacent[next[cols[e]]++] = rows[e];
    adjacent[next[rows[e]]++] = cols[e];
  }
  order->resize(n);
  for (int k = 0; k < n; ++k) (*order)[k] = k;  // a diagonal matrix's order
  if (start[n] == 0) return true;
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  const int status =
      amd_order(n, start.data(), adjacent.data(), order->data(), control, info);
  return status == AMD_OK || status == AMD_OK_BUT_JUMBLED;
}

}  // namespace workbench
