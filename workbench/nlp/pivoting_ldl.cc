#include "workbench/nlp/pivoting_ldl.h"

#include <algorithm>
#include <cmath>

#include "workbench/nlp/amd_order.h"
#include "workbench/nlp/ruiz_scaling.h"

namespace workbench {

namespace {

// The elimination tree of the pattern with pivot positions `position`
// (Liu's algorithm with path compression): parent[k], -1 at a root.
std::vector<int> EliminationTree(int n, int nnz, const int* rows,
                                 const int* cols,
                                 const std::vector<int>& position) {
  std::vector<std::vector<int>> above(n);  // row i < k of column k
  for (int e = 0; e < nnz; ++e) {
    const int a = position[rows[e]], b = position[cols[e]];
    if (a != b) above[std::max(a, b)].push_back(std::min(a, b));
  }
  std::vector<int> parent(n, -1), ancestor(n, -1);
  for (int k = 0; k < n; ++k) {
    for (int i : above[k]) {
      while (i != -1 && i < k) {
        const int up = ancestor[i];
        ancestor[i] = k;
        if (up == -1) parent[i] = k;
        i = up;
      }
    }
  }
  return parent;
}

// The children of each node of a forest given by `parent`, in order.
std::vector<std::vector<int>> Children(const std::vector<int>& parent) {
  std::vector<std::vector<int>> children(parent.size());
  for (size_t k = 0; k < parent.size(); ++k) {
    if (parent[k] >= 0) children[parent[k]].push_back(static_cast<int>(k));
  }
  return children;
}

// The nodes of the forest in postorder (children before parents, every
// subtree a range).
std::vector<int> Postorder(const std::vector<int>& parent) {
  const std::vector<std::vector<int>> children = Children(parent);
  std::vector<int> post;
  post.reserve(parent.size());
  std::vector<std::pair<int, size_t>> stack;
  for (size_t root = 0; root < parent.size(); ++root) {
    if (parent[root] >= 0) continue;
    stack.push_back({static_cast<int>(root), 0});
    while (!stack.empty()) {
      auto& [node, child] = stack.back();
      if (child < children[node].size()) {
        const int c = children[node][child++];
        stack.push_back({c, 0});
      } else {
        post.push_back(node);
        stack.pop_back();
      }
    }
  }
  return post;
}

// The strictly lower column patterns of L (symbolic factorization): column
// j's own rows `below[j]` and its children's patterns below j, sorted.
std::vector<std::vector<int>> ColumnPatterns(
    const std::vector<std::vector<int>>& below,
    const std::vector<std::vector<int>>& children) {
  const int n = static_cast<int>(below.size());
  std::vector<std::vector<int>> pattern(n);
  std::vector<int> mark(n, -1);
  for (int j = 0; j < n; ++j) {
    std::vector<int>& p = pattern[j];
    mark[j] = j;
    auto add = [&](int i) {
      if (mark[i] != j) {
        mark[i] = j;
        p.push_back(i);
      }
    };
    for (int i : below[j]) add(i);
    for (int c : children[j]) {
      for (int i : pattern[c]) add(i);
    }
    std::sort(p.begin(), p.end());
  }
  return pattern;
}

}  // namespace

bool PivotingLdl::Analyze(int n, int nnz, const int* rows, const int* cols) {
  if (n < 0 || nnz < 0) return false;
  for (int e = 0; e < nnz; ++e) {
    if (rows[e] < 0 || rows[e] >= n || cols[e] < 0 || cols[e] >= n) {
      return false;
    }
  }
  n_ = n;
  nnz_ = nnz;
  // AMD's order, relabelled by its elimination tree's postorder, so that
  // every subtree is a range of pivots and children come before parents.
  std::vector<int> amd;
  if (!AmdOrder(n, nnz, rows, cols, &amd)) return false;
  std::vector<int> position(n);
  for (int k = 0; k < n; ++k) position[amd[k]] = k;
  const std::vector<int> post =
      Postorder(EliminationTree(n, nnz, rows, cols, position));
  order_.resize(n);
  for (int k = 0; k < n; ++k) order_[k] = amd[post[k]];
  for (int k = 0; k < n; ++k) position[order_[k]] = k;
  const std::vector<int> parent = EliminationTree(n, nnz, rows, cols, position);

  // Entries in the final order, lower triangle.
  entry_row_.resize(nnz);
  entry_col_.resize(nnz);
  std::vector<std::vector<int>> below(n);  // rows i > j of column j
  for (int e = 0; e < nnz; ++e) {
    const int a = position[rows[e]], b = position[cols[e]];
    entry_row_[e] = std::max(a, b);
    entry_col_[e] = std::min(a, b);
    if (a != b) below[entry_col_[e]].push_back(entry_row_[e]);
  }
  BuildSupernodes(parent, ColumnPatterns(below, Children(parent)));
  fronts_.assign(supernodes_.size(), Front{});
  // The column order, each column's entries in input order.
  EntriesByColumn grouped =
      GroupEntriesByColumn(n, nnz, entry_row_.data(), entry_col_.data());
  col_start_ = std::move(grouped.start);
  col_entries_ = std::move(grouped.entries);
  col_rows_ = std::move(grouped.row_of);
  std::vector<int> slot(nnz);  // each input entry's place
  for (int p = 0; p < nnz; ++p) slot[col_entries_[p]] = p;
  column_values_.assign(nnz, 0.0);
  LocateEntries(slot);
  scaling_.assign(n, 1.0);
  scaled_.assign(nnz, 0.0);
  return true;
}

void PivotingLdl::LocateEntries(const std::vector<int>& slot) {
  // Local position of each index in its supernode's front, and in its
  // parent's.
  std::vector<int> local(n_, -1);
  auto set_local = [&](const Supernode& node, bool set) {
    for (int c = 0; c < node.columns; ++c) {
      local[node.first + c] = set ? c : -1;
    }
    for (size_t r = 0; r < node.rows.size(); ++r) {
      local[node.rows[r]] = set ? node.columns + static_cast<int>(r) : -1;
    }
  };
  for (Supernode& node : supernodes_) {
    set_local(node, true);
    // In the column order: a stable sort keeps duplicates in input order,
    // so each place of the front sums the same terms in the same order.
    std::vector<int> entries = node.entries;
    std::stable_sort(entries.begin(), entries.end(),
                     [&](int e, int f) { return slot[e] < slot[f]; });
    node.places.clear();
    for (int e : entries) {
      node.places.push_back(
          {slot[e], local[entry_row_[e]], local[entry_col_[e]]});
    }
    set_local(node, false);
  }
  for (Supernode& node : supernodes_) {
    node.rows_in_parent.clear();
    if (node.parent < 0) continue;
    const Supernode& parent = supernodes_[node.parent];
    set_local(parent, true);
    for (int r : node.rows) node.rows_in_parent.push_back(local[r]);
    set_local(parent, false);
  }
}

void PivotingLdl::BuildSupernodes(
    const std::vector<int>& parent,
    const std::vector<std::vector<int>>& pattern) {
  const std::vector<std::vector<int>> children = Children(parent);
  // Fundamental supernodes: j joins j - 1's when j is j - 1's parent, its
  // only child, and L's columns nest.
  const int n = static_cast<int>(parent.size());
  supernodes_.clear();
  std::vector<int> supernode_of(n);
  for (int j = 0; j < n; ++j) {
    const bool joins = j > 0 && parent[j - 1] == j && children[j].size() == 1 &&
                       pattern[j - 1].size() == pattern[j].size() + 1;
    if (!joins) {
      supernodes_.push_back(Supernode{});
      supernodes_.back().first = j;
    }
    ++supernodes_.back().columns;
    supernode_of[j] = static_cast<int>(supernodes_.size()) - 1;
  }
  // Relaxed amalgamation: a supernode merges into its parent when it ends
  // right before it (the parent's last child in the postorder) and the two
  // hold at most kMergedColumns columns. The merged columns carry the
  // parent's rows: a few explicit zeros for far fewer, larger fronts.
  constexpr int kMergedColumns = 16;
  std::vector<Supernode> merged;
  for (const Supernode& node : supernodes_) {
    const int last = node.first + node.columns - 1;
    if (!merged.empty()) {
      Supernode& before = merged.back();
      const int before_last = before.first + before.columns - 1;
      if (before_last + 1 == node.first && parent[before_last] == node.first &&
          before.columns + node.columns <= kMergedColumns) {
        before.columns += node.columns;
        for (int j = node.first; j <= last; ++j) {
          supernode_of[j] = static_cast<int>(merged.size()) - 1;
        }
        continue;
      }
    }
    merged.push_back(node);
    for (int j = node.first; j <= last; ++j) {
      supernode_of[j] = static_cast<int>(merged.size()) - 1;
    }
  }
  supernodes_ = std::move(merged);
  for (size_t s = 0; s < supernodes_.size(); ++s) {
    Supernode& node = supernodes_[s];
    const int last = node.first + node.columns - 1;
    node.rows = pattern[last];
    if (parent[last] >= 0) {
      node.parent = supernode_of[parent[last]];
      supernodes_[node.parent].children.push_back(static_cast<int>(s));
    }
  }
  for (int e = 0; e < nnz_; ++e) {
    supernodes_[supernode_of[entry_col_[e]]].entries.push_back(e);
  }
}

void PivotingLdl::Scale(const double* values) {
  // Symmetric Ruiz equilibration, in pivot order, of the entries by
  // columns.
  for (int p = 0; p < nnz_; ++p) column_values_[p] = values[col_entries_[p]];
  RuizEquilibrateByColumns(n_, col_start_.data(), col_rows_.data(),
                           column_values_.data(), settings_.scaling_passes,
                           &scaling_, &scaled_, &row_max_);
}

PivotingLdl::FactorInfo PivotingLdl::Factorize(const double* values) {
  Scale(values);
  FactorInfo info;
  for (size_t s = 0; s < supernodes_.size(); ++s) {
    const Supernode& node = supernodes_[s];
    Front& front = fronts_[s];
    // The front's indices: the children's delayed columns and this
    // supernode's (fully summed), then the rows below.
    std::vector<int>& index = front.index;
    index.clear();
    for (int c : node.children) {
      const Front& child = fronts_[c];
      index.insert(index.end(), child.index.begin() + child.eliminated,
                   child.index.begin() + child.eliminated + child.delayed);
    }
    const int delayed = static_cast<int>(index.size());
    for (int j = node.first; j < node.first + node.columns; ++j) {
      index.push_back(j);
    }
    const int summed = static_cast<int>(index.size());
    index.insert(index.end(), node.rows.begin(), node.rows.end());
    const int size = static_cast<int>(index.size());
    std::vector<double>& f = front.f;
    f.assign(static_cast<size_t>(size) * size, 0.0);
    for (const Supernode::Place& place : node.places) {
      const size_t a = delayed + place.row, b = delayed + place.col;
      const double v = scaled_[place.slot];
      f[a + b * size] += v;
      if (a != b) f[b + a * size] += v;
    }
    int child_delayed_at = 0;      // where the child's delayed columns sit
    for (int c : node.children) {  // extend-add of the trailing block
      const Front& child = fronts_[c];
      const Supernode& child_node = supernodes_[c];
      const int child_size = static_cast<int>(child.index.size());
      const int k = child.eliminated;
      const int m = child_size - k;
      map_.resize(m);
      for (int a = 0; a < child.delayed; ++a) map_[a] = child_delayed_at + a;
      child_delayed_at += child.delayed;
      for (int a = child.delayed; a < m; ++a) {
        map_[a] = delayed + child_node.rows_in_parent[a - child.delayed];
      }
      // Runs of rows consecutive in the parent, each one contiguous add.
      runs_.clear();
      for (int a = 0; a < m; ++a) {
        if (a == 0 || map_[a] != map_[a - 1] + 1) runs_.push_back(a);
      }
      runs_.push_back(m);
      for (int b = 0; b < m; ++b) {
        double* column = &f[static_cast<size_t>(map_[b]) * size];
        const double* from =
            &child.f[k + static_cast<size_t>(k + b) * child_size];
        for (size_t r = 0; r + 1 < runs_.size(); ++r) {
          const int begin = runs_[r], length = runs_[r + 1] - begin;
          double* to = column + map_[begin];
          for (int t = 0; t < length; ++t) to[t] += from[begin + t];
        }
      }
    }
    const bool root = node.parent < 0;
    FactorFront(root ? size : summed, root, &front, &info);
  }
  return info;
}

namespace {

// A front being factorized: n × n, column-major, both triangles; columns
// before the current pivot hold L.
struct DenseFront {
  int n;
  double* a;
  std::vector<int>* index;
  double& at(int i, int j) { return a[i + static_cast<size_t>(j) * n]; }
  // Symmetric interchange of rows and columns p and q (and their indices).
  void Swap(int p, int q) {
    if (p == q) return;
    for (int c = 0; c < n; ++c) std::swap(at(p, c), at(q, c));
    for (int r = 0; r < n; ++r) std::swap(at(r, p), at(r, q));
    std::swap((*index)[p], (*index)[q]);
  }
  // The first pivot of columns [k, summed) passing the tests of the header
  // with threshold u: {j, -1} for a 1×1 pivot, {j, r} for a 2×2 pivot on
  // (j, r), {-1, -1} when none passes.
  std::pair<int, int> FindPivot(int k, int summed, double u, double zero) {
    for (int j = k; j < summed; ++j) {
      double gamma = 0.0, best = 0.0;
      int r = -1;  // the largest entry's row among the fully summed
      for (int i = k; i < n; ++i) {
        if (i == j) continue;
        const double v = std::abs(at(i, j));
        gamma = std::max(gamma, v);
        if (i < summed && v > best) {
          best = v;
          r = i;
        }
      }
      const double ajj = std::abs(at(j, j));
      if (ajj > zero && ajj >= u * gamma) return {j, -1};
      if (r < 0) continue;
      const double p = at(j, j), b = at(r, j), c = at(r, r);
      const double det = p * c - b * b;
      if (!(std::abs(det) > zero * zero)) continue;
      double gamma_j = 0.0, gamma_r = 0.0;
      for (int i = k; i < n; ++i) {
        if (i == j || i == r) continue;
        gamma_j = std::max(gamma_j, std::abs(at(i, j)));
        gamma_r = std::max(gamma_r, std::abs(at(i, r)));
      }
      const double bound = std::abs(det) / u;
      if (std::abs(c) * gamma_j + std::abs(b) * gamma_r <= bound &&
          std::abs(b) * gamma_j + std::abs(p) * gamma_r <= bound) {
        return {j, r};
      }
    }
    return {-1, -1};
  }
  // Eliminates the 1×1 pivot d at k: L's column k, and the Schur
  // complement of the trailing block. `w` holds n scratch entries.
  void EliminateOne(int k, double d, double* w) {
    for (int i = k + 1; i < n; ++i) {
      w[i] = at(i, k);
      at(i, k) = w[i] / d;
    }
    const double* l = &at(0, k);
    for (int j = k + 1; j < n; ++j) {
      if (w[j] == 0.0) continue;
      double* column = &at(0, j);
      for (int i = k + 1; i < n; ++i) column[i] -= l[i] * w[j];
    }
  }
  // Eliminates the 2×2 pivot at (k, k + 1) with determinant det.
  void EliminateTwo(int k, double det, double* w1, double* w2) {
    const double p = at(k, k), b = at(k + 1, k), c = at(k + 1, k + 1);
    const double ia = c / det, ib = -b / det, ic = p / det;
    for (int i = k + 2; i < n; ++i) {
      w1[i] = at(i, k);
      w2[i] = at(i, k + 1);
      at(i, k) = w1[i] * ia + w2[i] * ib;
      at(i, k + 1) = w1[i] * ib + w2[i] * ic;
    }
    at(k + 1, k) = 0.0;  // L is unit lower triangular; D holds b
    const double* l1 = &at(0, k);
    const double* l2 = &at(0, k + 1);
    for (int j = k + 2; j < n; ++j) {
      const double x = w1[j], y = w2[j];
      if (x == 0.0 && y == 0.0) continue;
      double* column = &at(0, j);
      for (int i = k + 2; i < n; ++i) column[i] -= l1[i] * x + l2[i] * y;
    }
  }
};

}  // namespace

void PivotingLdl::FactorFront(int summed, bool force, Front* front,
                              FactorInfo* info) const {
  DenseFront dense{static_cast<int>(front->index.size()), front->f.data(),
                   &front->index};
  const int n = dense.n;
  const double zero = settings_.zero_pivot;
  front->d.clear();
  front->d_off.clear();
  front->block_two.clear();
  std::vector<double>& w1 = scratch_[0];
  std::vector<double>& w2 = scratch_[1];
  if (static_cast<int>(w1.size()) < n) {
    w1.resize(n);
    w2.resize(n);
  }
  int k = 0;
  while (k < summed) {
    auto [pivot, partner] =
        dense.FindPivot(k, summed, settings_.pivot_threshold, zero);
    if (pivot < 0) {
      if (!force) break;  // the rest is delayed to the parent
      pivot = k;
    }
    dense.Swap(k, pivot);
    if (partner < 0) {
      double d = dense.at(k, k);
      if (!(std::abs(d) > zero)) {  // also NaN
        ++info->zero_pivots;
        d = d < 0.0 ? -zero : zero;
      }
      if (d < 0.0) ++info->negative_pivots;
      dense.EliminateOne(k, d, w1.data());
      front->d.push_back(d);
      front->d_off.push_back(0.0);
      front->block_two.push_back(0);
      k += 1;
      continue;
    }
    if (partner == k) partner = pivot;
    dense.Swap(k + 1, partner);
    const double p = dense.at(k, k), b = dense.at(k + 1, k);
    const double c = dense.at(k + 1, k + 1);
    const double det = p * c - b * b;
    // Inertia of the block: one negative eigenvalue when det < 0, two
    // when det > 0 and its trace is negative.
    info->negative_pivots += det < 0.0 ? 1 : (p < 0.0 ? 2 : 0);
    ++info->two_by_two;
    dense.EliminateTwo(k, det, w1.data(), w2.data());
    front->d.insert(front->d.end(), {p, c});
    front->d_off.insert(front->d_off.end(), {b, 0.0});
    front->block_two.insert(front->block_two.end(), {1, 0});
    k += 2;
  }
  front->eliminated = k;
  front->delayed = summed - k;
  info->delayed_pivots += front->delayed;
}

void PivotingLdl::Solve(double* rhs) const {
  work_.resize(n_);
  std::vector<double>& w = work_;
  for (int k = 0; k < n_; ++k) w[k] = scaling_[k] * rhs[order_[k]];
  for (const Front& front : fronts_) {  // L
    const int n = static_cast<int>(front.index.size());
    for (int k = 0; k < front.eliminated; ++k) {
      const double x = w[front.index[k]];
      if (x == 0.0) continue;
      const double* l = &front.f[static_cast<size_t>(k) * n];
      for (int i = k + 1; i < n; ++i) w[front.index[i]] -= l[i] * x;
    }
  }
  for (const Front& front : fronts_) {  // D
    for (int k = 0; k < front.eliminated; ++k) {
      if (front.block_two[k]) {
        const double p = front.d[k], b = front.d_off[k], c = front.d[k + 1];
        const double det = p * c - b * b;
        double& x = w[front.index[k]];
        double& y = w[front.index[k + 1]];
        const double x0 = x, y0 = y;
        x = (c * x0 - b * y0) / det;
        y = (p * y0 - b * x0) / det;
        ++k;
      } else {
        w[front.index[k]] /= front.d[k];
      }
    }
  }
  for (auto it = fronts_.rbegin(); it != fronts_.rend(); ++it) {  // Lᵀ
    const Front& front = *it;
    const int n = static_cast<int>(front.index.size());
    for (int k = front.eliminated - 1; k >= 0; --k) {
      const double* l = &front.f[static_cast<size_t>(k) * n];
      double sum = w[front.index[k]];
      for (int i = k + 1; i < n; ++i) sum -= l[i] * w[front.index[i]];
      w[front.index[k]] = sum;
    }
  }
  for (int k = 0; k < n_; ++k) rhs[order_[k]] = scaling_[k] * w[k];
}

}  // namespace workbench
