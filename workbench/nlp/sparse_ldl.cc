#include "workbench/nlp/sparse_ldl.h"

#include <algorithm>
#include <cmath>

#include "workbench/nlp/amd_order.h"
#include "workbench/nlp/ruiz_scaling.h"

namespace workbench {

bool SparseLdl::Analyze(int n, int num_primal, int nnz, const int* rows,
                        const int* cols) {
  if (n < 0 || num_primal < 0 || num_primal > n || nnz < 0) return false;
  for (int e = 0; e < nnz; ++e) {
    if (rows[e] < 0 || rows[e] >= n || cols[e] < 0 || cols[e] >= n) {
      return false;
    }
  }
  n_ = n;
  num_primal_ = num_primal;
  nnz_ = nnz;

  // Fill-reducing order of the symmetric pattern.
  if (!AmdOrder(n, nnz, rows, cols, &order_)) return false;
  position_.assign(n, 0);
  for (int k = 0; k < n; ++k) position_[order_[k]] = k;

  // Upper triangle of the permuted matrix, by columns.
  entry_row_.resize(nnz);
  entry_col_.resize(nnz);
  for (int e = 0; e < nnz; ++e) {
    const int a = position_[rows[e]], b = position_[cols[e]];
    entry_row_[e] = std::min(a, b);
    entry_col_[e] = std::max(a, b);
  }
  EntriesByColumn grouped =
      GroupEntriesByColumn(n, nnz, entry_row_.data(), entry_col_.data());
  col_start_ = std::move(grouped.start);
  col_entries_ = std::move(grouped.entries);
  col_rows_ = std::move(grouped.row_of);
  column_values_.assign(nnz, 0.0);

  AnalyzeFactor();
  pivots_.assign(n, 0.0);
  scaling_.assign(n, 1.0);
  scaled_.assign(nnz, 0.0);
  zero_row_.assign(n, 0);

  AnalyzeRows();
  return true;
}

void SparseLdl::AnalyzeFactor() {
  // Elimination tree and the column counts of L (Davis 2006, §4.1).
  std::vector<int> parent(n_, -1);  // elimination tree
  std::vector<int> flag(n_), count(n_, 0);
  for (int k = 0; k < n_; ++k) {
    flag[k] = k;
    for (int p = col_start_[k]; p < col_start_[k + 1]; ++p) {
      for (int i = col_rows_[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++count[i];
        flag[i] = k;
      }
    }
  }
  l_start_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) l_start_[j + 1] = l_start_[j] + count[j];
  l_rows_.assign(l_start_[n_], 0);
  l_values_.assign(l_start_[n_], 0.0);

  // The rows of L in the order the numeric factorization visits them: the
  // reach of column k's pattern in the tree, in topological order (Davis
  // 2006, §4.4), each with the slot L(k, i) takes in column i.
  row_start_.assign(n_ + 1, 0);
  row_columns_.resize(l_start_[n_]);
  row_slots_.resize(l_start_[n_]);
  std::vector<int> filled(n_, 0), stack(n_);
  for (int k = 0; k < n_; ++k) {
    int top = n_;
    flag[k] = -1 - k;  // a mark distinct from the tree pass's
    for (int p = col_start_[k]; p < col_start_[k + 1]; ++p) {
      int length = 0;
      for (int i = col_rows_[p]; i < k && flag[i] != -1 - k; i = parent[i]) {
        stack[length++] = i;
        flag[i] = -1 - k;
      }
      while (length > 0) stack[--top] = stack[--length];
    }
    row_start_[k + 1] = row_start_[k] + (n_ - top);
    for (int q = row_start_[k]; top < n_; ++top, ++q) {
      const int i = stack[top];
      row_columns_[q] = i;
      row_slots_[q] = l_start_[i] + filled[i]++;
      l_rows_[row_slots_[q]] = k;
    }
  }
}

void SparseLdl::AnalyzeRows() {
  // Both triangles by rows, each row's entries in input order (an entry
  // off the diagonal in its row and in its column), each named by its
  // place in the column order.
  std::vector<int> column_slot(nnz_);
  for (int p = 0; p < nnz_; ++p) column_slot[col_entries_[p]] = p;
  kkt_row_start_.assign(n_ + 1, 0);
  for (int e = 0; e < nnz_; ++e) {
    ++kkt_row_start_[entry_row_[e] + 1];
    if (entry_row_[e] != entry_col_[e]) ++kkt_row_start_[entry_col_[e] + 1];
  }
  for (int k = 0; k < n_; ++k) kkt_row_start_[k + 1] += kkt_row_start_[k];
  kkt_row_entry_.resize(kkt_row_start_[n_]);
  kkt_row_column_.resize(kkt_row_start_[n_]);
  kkt_row_value_.assign(kkt_row_start_[n_], 0.0);
  std::vector<int> next(kkt_row_start_.begin(), kkt_row_start_.end() - 1);
  for (int e = 0; e < nnz_; ++e) {
    const int i = entry_row_[e], j = entry_col_[e];
    kkt_row_entry_[next[i]] = column_slot[e];
    kkt_row_column_[next[i]++] = j;
    if (i != j) {
      kkt_row_entry_[next[j]] = column_slot[e];
      kkt_row_column_[next[j]++] = i;
    }
  }
}

void SparseLdl::Scale(const double* values) {
  // Symmetric Ruiz equilibration, in pivot order, of the entries by
  // columns.
  for (int p = 0; p < nnz_; ++p) column_values_[p] = values[col_entries_[p]];
  RuizEquilibrateByColumns(n_, col_start_.data(), col_rows_.data(),
                           column_values_.data(), settings_.scaling_passes,
                           &scaling_, &scaled_, &row_max_);
  for (int k = 0; k < n_; ++k) zero_row_[k] = row_max_[k] == 0.0;
  for (size_t p = 0; p < kkt_row_entry_.size(); ++p) {
    kkt_row_value_[p] = scaled_[kkt_row_entry_[p]];
  }
}

SparseLdl::FactorInfo SparseLdl::Factorize(const double* values,
                                           int stop_above) {
  FactorInfo info;
  complete_ = false;
  Scale(values);
  std::vector<double> y(n_, 0.0);
  for (int k = 0; k < n_; ++k) {
    // Row k of L, by sparse triangular solves with the rows above it.
    for (int p = col_start_[k]; p < col_start_[k + 1]; ++p) {
      y[col_rows_[p]] += scaled_[p];
    }
    double d = y[k];
    double magnitude = std::abs(d);  // of the terms d sums
    y[k] = 0.0;
    for (int q = row_start_[k]; q < row_start_[k + 1]; ++q) {
      const int i = row_columns_[q];
      const double yi = y[i];
      y[i] = 0.0;
      const int slot = row_slots_[q];
      for (int p = l_start_[i]; p < slot; ++p) {
        y[l_rows_[p]] -= l_values_[p] * yi;
      }
      const double lki = yi / pivots_[i];
      d -= lki * yi;
      magnitude += std::abs(lki * yi);
      l_values_[slot] = lki;
    }
    // A dual zero row, or a dual pivot lost to cancellation: K is
    // singular, with a dependent constraint row (e.g. a complementarity
    // product's gradient at φ = λ = 0). Reported, so Ipopt regularizes the
    // constraint block itself.
    const bool dual = order_[k] >= num_primal_;
    if (dual &&
        (zero_row_[k] || (magnitude > 0.0 &&
                          std::abs(d) <= settings_.cancellation * magnitude))) {
      ++info.singular_pivots;
    }
    if (dual) d -= settings_.dual_regularization;
    if (!(std::abs(d) >= settings_.tiny_pivot)) {  // also NaN
      d = dual ? -settings_.tiny_pivot : settings_.tiny_pivot;
      ++info.perturbed_pivots;
    }
    pivots_[k] = d;
    if (d < 0.0 && ++info.negative_pivots > stop_above && stop_above >= 0) {
      info.stopped_early = true;
      return info;
    }
  }
  complete_ = true;
  return info;
}

void SparseLdl::SolveFactored(double* x) const {
  for (int j = 0; j < n_; ++j) {
    const double xj = x[j];
    for (int p = l_start_[j]; p < l_start_[j + 1]; ++p) {
      x[l_rows_[p]] -= l_values_[p] * xj;
    }
  }
  for (int j = 0; j < n_; ++j) x[j] /= pivots_[j];
  for (int j = n_ - 1; j >= 0; --j) {
    double xj = x[j];
    for (int p = l_start_[j]; p < l_start_[j + 1]; ++p) {
      xj -= l_values_[p] * x[l_rows_[p]];
    }
    x[j] = xj;
  }
}

void SparseLdl::Residual(const double* x, const double* b, double* r) const {
  // By rows, each row's terms in input order.
  for (int k = 0; k < n_; ++k) {
    double sum = b[k];
    for (int p = kkt_row_start_[k]; p < kkt_row_start_[k + 1]; ++p) {
      sum -= kkt_row_value_[p] * x[kkt_row_column_[p]];
    }
    r[k] = sum;
  }
}

double SparseLdl::Solve(double* rhs) const {
  // Work vectors kept between solves (every entry is written before read).
  std::vector<double>& b = work_[0];
  std::vector<double>& x = work_[1];
  std::vector<double>& r = work_[2];
  std::vector<double>& dx = work_[3];
  for (std::vector<double>* v : {&b, &x, &r, &dx}) v->resize(n_);
  double b_norm = 0.0;
  for (int k = 0; k < n_; ++k) {
    b[k] = scaling_[k] * rhs[order_[k]];
    b_norm = std::max(b_norm, std::abs(b[k]));
  }
  auto residual_norm = [&] {
    Residual(x.data(), b.data(), r.data());
    double norm = 0.0;
    for (double v : r) norm = std::max(norm, std::abs(v));
    return norm;
  };
  std::copy(b.begin(), b.end(), x.begin());
  SolveFactored(x.data());
  double r_norm = residual_norm();
  for (int step = 0; step < settings_.refinement_steps &&
                     r_norm > settings_.refinement_tolerance * b_norm;
       ++step) {
    std::copy(r.begin(), r.end(), dx.begin());
    SolveFactored(dx.data());
    for (int k = 0; k < n_; ++k) x[k] += dx[k];
    const double previous = r_norm;
    r_norm = residual_norm();
    if (!(r_norm < 0.5 * previous)) {  // stalled: keep the better x
      if (!(r_norm < previous)) {
        for (int k = 0; k < n_; ++k) x[k] -= dx[k];
        r_norm = previous;
      }
      break;
    }
  }
  for (int k = 0; k < n_; ++k) rhs[order_[k]] = scaling_[k] * x[k];
  return b_norm > 0.0 ? r_norm / b_norm : 0.0;
}

}  // namespace workbench
