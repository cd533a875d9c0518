#include "workbench/nlp/ruiz_scaling.h"

#include <algorithm>
#include <cmath>

namespace workbench {
namespace {

// One Ruiz pass's update: S_k /= sqrt(max_j |(S K S)_kj|), rows without a
// finite nonzero maximum left alone.
void DivideByRootOfRowMaxima(const std::vector<double>& row_max,
                             std::vector<double>* scaling) {
  for (size_t k = 0; k < row_max.size(); ++k) {
    if (row_max[k] > 0.0 && std::isfinite(row_max[k])) {
      (*scaling)[k] /= std::sqrt(row_max[k]);
    }
  }
}

// S = I, and room for S K S's entries and the row maxima.
void StartOutputs(int n, int entries, std::vector<double>* scaling,
                  std::vector<double>* scaled, std::vector<double>* row_max) {
  scaling->assign(n, 1.0);
  scaled->resize(entries);
  row_max->resize(n);
}

}  // namespace

void RuizEquilibrate(int n, int nnz, const int* rows, const int* cols,
                     const double* values, int passes,
                     std::vector<double>* scaling_out,
                     std::vector<double>* scaled_out,
                     std::vector<double>* row_max_out) {
  StartOutputs(n, nnz, scaling_out, scaled_out, row_max_out);
  std::vector<double>& scaling = *scaling_out;
  std::vector<double>& scaled = *scaled_out;
  std::vector<double>& row_max = *row_max_out;
  // The entries' two halves go to two arrays of row maxima (independent
  // chains of memory updates; a max is exact in any order).
  std::vector<double> row_max_second(n);
  const int half = nnz / 2;
  auto row_maxima = [&](const auto& magnitude) {
    std::fill(row_max.begin(), row_max.end(), 0.0);
    std::fill(row_max_second.begin(), row_max_second.end(), 0.0);
    for (int e = 0; e < half; ++e) {
      const int i = rows[e], j = cols[e];
      const int f = e + half, i2 = rows[f], j2 = cols[f];
      const double a = magnitude(e, i, j), b = magnitude(f, i2, j2);
      row_max[i] = std::max(row_max[i], a);
      row_max_second[i2] = std::max(row_max_second[i2], b);
      row_max[j] = std::max(row_max[j], a);
      row_max_second[j2] = std::max(row_max_second[j2], b);
    }
    for (int e = 2 * half; e < nnz; ++e) {
      const int i = rows[e], j = cols[e];
      const double a = magnitude(e, i, j);
      row_max[i] = std::max(row_max[i], a);
      row_max[j] = std::max(row_max[j], a);
    }
    for (int k = 0; k < n; ++k) {
      row_max[k] = std::max(row_max[k], row_max_second[k]);
    }
  };
  for (int pass = 0; pass < passes; ++pass) {
    row_maxima([&](int e, int i, int j) {
      return std::abs(scaling[i] * values[e] * scaling[j]);
    });
    DivideByRootOfRowMaxima(row_max, &scaling);
  }
  row_maxima([&](int e, int i, int j) {
    scaled[e] = scaling[i] * values[e] * scaling[j];
    return std::abs(scaled[e]);
  });
}

EntriesByColumn GroupEntriesByColumn(int n, int nnz, const int* rows,
                                     const int* cols) {
  EntriesByColumn grouped;
  grouped.start.assign(n + 1, 0);
  for (int e = 0; e < nnz; ++e) ++grouped.start[cols[e] + 1];
  for (int j = 0; j < n; ++j) grouped.start[j + 1] += grouped.start[j];
  grouped.entries.resize(nnz);
  grouped.row_of.resize(nnz);
  std::vector<int> next(grouped.start.begin(), grouped.start.end() - 1);
  for (int e = 0; e < nnz; ++e) {
    const int p = next[cols[e]]++;
    grouped.entries[p] = e;
    grouped.row_of[p] = rows[e];
  }
  return grouped;
}

void RuizEquilibrateByColumns(int n, const int* column_start, const int* rows,
                              const double* values, int passes,
                              std::vector<double>* scaling_out,
                              std::vector<double>* scaled_out,
                              std::vector<double>* row_max_out) {
  StartOutputs(n, column_start[n], scaling_out, scaled_out, row_max_out);
  std::vector<double>& scaling = *scaling_out;
  std::vector<double>& scaled = *scaled_out;
  std::vector<double>& row_max = *row_max_out;
  // `store` gets each entry's index and S K S value and returns the value.
  auto row_maxima = [&](const auto& store) {
    std::fill(row_max.begin(), row_max.end(), 0.0);
    for (int j = 0; j < n; ++j) {
      const double sj = scaling[j];
      double column_max = 0.0;
      for (int p = column_start[j]; p < column_start[j + 1]; ++p) {
        const int i = rows[p];
        const double a = std::abs(store(p, scaling[i] * values[p] * sj));
        row_max[i] = std::max(row_max[i], a);
        column_max = std::max(column_max, a);
      }
      row_max[j] = std::max(row_max[j], column_max);
    }
  };
  for (int pass = 0; pass < passes; ++pass) {
    row_maxima([](int, double v) { return v; });
    DivideByRootOfRowMaxima(row_max, &scaling);
  }
  row_maxima([&](int p, double v) { return scaled[p] = v; });
}

}  // namespace workbench
