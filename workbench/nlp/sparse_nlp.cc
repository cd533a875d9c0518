#include "workbench/nlp/sparse_nlp.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace workbench {
namespace {

// Nonlinear inputs first (as declared, or all), then the linear ones.
void SplitInputs(const NlpFunction& function, std::vector<int>* nonlinear,
                 std::vector<int>* linear) {
  const int n = function.input_size();
  *nonlinear = function.NonlinearInputs();
  if (nonlinear->empty()) {
    nonlinear->resize(n);
    std::iota(nonlinear->begin(), nonlinear->end(), 0);
  }
  std::sort(nonlinear->begin(), nonlinear->end());
  nonlinear->erase(std::unique(nonlinear->begin(), nonlinear->end()),
                   nonlinear->end());
  linear->clear();
  for (int i = 0; i < n; ++i) {
    if (!std::binary_search(nonlinear->begin(), nonlinear->end(), i)) {
      linear->push_back(i);
    }
  }
}

// Per-thread buffers reused by every block evaluation (no allocation once
// they have grown to the largest block).
struct Scratch {
  std::vector<double> z, weights, values, analytic_hessian;
  Eigen::MatrixXd dense;
};
Scratch& LocalScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// The same per scalar type of a derivative pass: inputs z and outputs c of
// one block evaluation, resized to n and m.
template <typename Scalar>
struct PassBuffers {
  std::vector<Scalar> z, c;
};
template <typename Scalar>
PassBuffers<Scalar>& LocalPassBuffers(int n, int m) {
  thread_local PassBuffers<Scalar> buffers;
  buffers.z.resize(n);
  buffers.c.resize(m);
  return buffers;
}

void GatherInto(const double* x, const std::vector<int>& variables,
                std::vector<double>* z) {
  z->resize(variables.size());
  for (size_t i = 0; i < variables.size(); ++i) (*z)[i] = x[variables[i]];
}

// The block's Jacobian (m x n) at z, column major: closed form when the
// function supplies it, else by Jet1 chunks. Returns the entry (r, i) as
// [i * m + r] of a per-thread buffer.
const double* BlockJacobianValues(const NlpFunction& function, const double* z);

// Jacobian (m x n) of the block at z into `jacobian` by Jet1 chunks;
// writes c(z) into `value` when given.
void JacobianInto(const NlpFunction& function, const double* z,
                  Eigen::MatrixXd* jacobian, double* value) {
  const int n = function.input_size();
  const int m = function.output_size();
  auto& [zj, cj] = LocalPassBuffers<Jet1>(n, m);
  if (jacobian->rows() < m || jacobian->cols() < n) {
    jacobian->resize(std::max<Eigen::Index>(m, jacobian->rows()),
                     std::max<Eigen::Index>(n, jacobian->cols()));
  }
  for (int i = 0; i < n; ++i) zj[i] = Jet1(z[i]);
  for (int start = 0; start < std::max(n, 1); start += kJetChunk) {
    const int width = std::min(kJetChunk, n - start);
    for (int k = 0; k < width; ++k) zj[start + k].v[k] = 1.0;
    function.Evaluate(zj.data(), cj.data());
    for (int r = 0; r < m; ++r) {
      for (int k = 0; k < width; ++k) (*jacobian)(r, start + k) = cj[r].v[k];
    }
    for (int k = 0; k < width; ++k) zj[start + k].v[k] = 0.0;
    if (value != nullptr && start == 0) {
      for (int r = 0; r < m; ++r) value[r] = cj[r].a;
    }
  }
}

const double* BlockJacobianValues(const NlpFunction& function,
                                  const double* z) {
  const int n = function.input_size();
  const int m = function.output_size();
  thread_local std::vector<double> c, jacobian;
  if (function.HasAnalyticDerivatives()) {
    jacobian.assign(static_cast<size_t>(m) * n, 0.0);
    c.resize(m);
    function.AnalyticJacobian(z, c.data(), jacobian.data());
    return jacobian.data();
  }
  thread_local Eigen::MatrixXd dense;
  jacobian.resize(static_cast<size_t>(m) * n);
  JacobianInto(function, z, &dense, nullptr);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < m; ++r) jacobian[i * m + r] = dense(r, i);
  }
  return jacobian.data();
}

}  // namespace

Eigen::MatrixXd BlockJacobian(const NlpFunction& function,
                              const Eigen::VectorXd& z,
                              Eigen::VectorXd* value) {
  Eigen::MatrixXd jacobian(function.output_size(), function.input_size());
  if (value != nullptr) value->resize(function.output_size());
  JacobianInto(function, z.data(), &jacobian,
               value != nullptr ? value->data() : nullptr);
  return jacobian;
}

namespace {

// What both Hessian passes below take: the Hessian of sum_r w_r c_r(z) of
// `function` (n inputs, m outputs; `separable`: diagonal), its inputs in
// `ordered` with the nonlinear ones, `nonlinear_count` of them, first.
struct WeightedHessianInputs {
  WeightedHessianInputs(const NlpFunction& f, const double* z_in,
                        const double* w, const std::vector<int>& order,
                        int nonlinear)
      : function(f),
        z(z_in),
        weights(w),
        ordered(order),
        nonlinear_count(nonlinear),
        n(f.input_size()),
        m(f.output_size()),
        separable(f.IsSeparable()) {}
  const NlpFunction& function;
  const double* z;
  const double* weights;
  const std::vector<int>& ordered;
  int nonlinear_count;
  int n, m;
  bool separable;
};

// Hessian of sum_r w_r c_r(z) on every pair with a nonlinear input
// (ordered[0, nonlinear_count)), by forward over reverse (taped_dual.h): per
// chunk of up to kJetChunk nonlinear inputs, one taped evaluation with those
// inputs' tangents seeded and one reverse sweep from the weighted outputs;
// the inputs' adjoints' tangents are the chunk's Hessian columns
// H(all inputs, chunk).
void WeightedHessianForwardOverReverse(const WeightedHessianInputs& in,
                                       Eigen::MatrixXd* dense) {
  const auto& [function, z, weights, ordered, nonlinear_count, n, m,
               separable] = in;
  auto& [zt, ct] = LocalPassBuffers<TapedJet2>(n, m);
  HessianTape<kJetChunk>& tape = HessianTape<kJetChunk>::Local();
  for (int a0 = 0; a0 < nonlinear_count; a0 += kJetChunk) {
    const int width = std::min(kJetChunk, nonlinear_count - a0);
    tape.Clear();
    for (int i = 0; i < n; ++i) zt[i] = TapedJet2::Leaf(Dual1(z[i]), &tape);
    for (int k = 0; k < width; ++k) zt[ordered[a0 + k]].value.v[k] = 1.0;
    function.Evaluate(zt.data(), ct.data());
    std::vector<Dual1>& adjoints = tape.ResetAdjoints();
    for (int r = 0; r < m; ++r) {
      if (ct[r].index >= 0) adjoints[ct[r].index].a += weights[r];
    }
    tape.Reverse();
    for (int k = 0; k < width; ++k) {
      const int j = ordered[a0 + k];
      if (separable) {
        (*dense)(j, j) = adjoints[zt[j].index].v[k];
        continue;
      }
      for (int i = 0; i < n; ++i) {
        const double h = adjoints[zt[i].index].v[k];
        (*dense)(i, j) = h;
        (*dense)(j, i) = h;
      }
    }
  }
}

}  // namespace

Eigen::MatrixXd BlockWeightedHessian(const NlpFunction& function,
                                     const Eigen::VectorXd& z,
                                     const Eigen::VectorXd& weights) {
  std::vector<int> nonlinear, linear;
  SplitInputs(function, &nonlinear, &linear);
  std::vector<int> ordered = nonlinear;
  ordered.insert(ordered.end(), linear.begin(), linear.end());
  const int n = function.input_size();
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(n, n);
  const WeightedHessianInputs inputs(function, z.data(), weights.data(),
                                     ordered,
                                     static_cast<int>(nonlinear.size()));
  WeightedHessianForwardOverReverse(inputs, &hessian);
  return hessian;
}

int SparseNlp::AddVariables(int count, double lower, double upper,
                            double initial) {
  if (finalized_) throw std::logic_error("SparseNlp: already finalized");
  const int first = num_variables();
  const int n = first + count;
  x_lower_.conservativeResize(n);
  x_upper_.conservativeResize(n);
  x_initial_.conservativeResize(n);
  x_lower_.tail(count).setConstant(lower);
  x_upper_.tail(count).setConstant(upper);
  x_initial_.tail(count).setConstant(initial);
  return first;
}

void SparseNlp::SetBounds(int index, double lower, double upper) {
  x_lower_[index] = lower;
  x_upper_[index] = upper;
}

void SparseNlp::SetInitial(int index, double value) {
  x_initial_[index] = value;
}

void SparseNlp::AddObjectiveTerm(std::shared_ptr<const NlpFunction> function,
                                 std::vector<int> variables, double weight,
                                 std::string group) {
  if (finalized_) throw std::logic_error("SparseNlp: already finalized");
  Block block{std::move(function),
              std::move(variables),
              -1,
              weight,
              std::move(group),
              {}};
  CheckBlock(block);
  if (block.function->output_size() != 1) {
    throw std::invalid_argument("objective term '" + block.function->name() +
                                "' must have one output");
  }
  objective_.push_back(std::move(block));
}

int SparseNlp::AddConstraint(std::shared_ptr<const NlpFunction> function,
                             std::vector<int> variables,
                             const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, std::string group) {
  if (finalized_) throw std::logic_error("SparseNlp: already finalized");
  Block block{std::move(function), std::move(variables),
              num_constraints(),   1.0,
              std::move(group),    {}};
  CheckBlock(block);
  const int m = block.function->output_size();
  if (lower.size() != m || upper.size() != m) {
    throw std::invalid_argument("constraint '" + block.function->name() +
                                "': bounds do not match its outputs");
  }
  c_lower_.conservativeResize(block.first_row + m);
  c_upper_.conservativeResize(block.first_row + m);
  c_lower_.tail(m) = lower;
  c_upper_.tail(m) = upper;
  constraints_.push_back(std::move(block));
  return constraints_.back().first_row;
}

void SparseNlp::AddConstraintTerm(int first_row,
                                  std::shared_ptr<const NlpFunction> function,
                                  std::vector<int> variables) {
  if (finalized_) throw std::logic_error("SparseNlp: already finalized");
  Block block{
      std::move(function), std::move(variables), first_row, 1.0, "term", {}};
  CheckBlock(block);
  if (first_row < 0 ||
      first_row + block.function->output_size() > num_constraints()) {
    throw std::invalid_argument("constraint term '" + block.function->name() +
                                "' adds into rows that do not exist");
  }
  constraints_.push_back(std::move(block));
}

void SparseNlp::AddConstraintTerm(std::vector<int> rows,
                                  std::shared_ptr<const NlpFunction> function,
                                  std::vector<int> variables) {
  if (finalized_) throw std::logic_error("SparseNlp: already finalized");
  if (static_cast<int>(rows.size()) != function->output_size()) {
    throw std::invalid_argument("constraint term '" + function->name() +
                                "': one row per output expected");
  }
  for (int r : rows) {
    if (r < 0 || r >= num_constraints()) {
      throw std::invalid_argument("constraint term '" + function->name() +
                                  "' adds into rows that do not exist");
    }
  }
  Block block{std::move(function), std::move(variables), -1, 1.0, "term",
              std::move(rows)};
  CheckBlock(block);
  constraints_.push_back(std::move(block));
}

void SparseNlp::CheckBlock(const Block& block) const {
  const NlpFunction& f = *block.function;
  if (static_cast<int>(block.variables.size()) != f.input_size()) {
    throw std::invalid_argument("block '" + f.name() + "' has " +
                                std::to_string(block.variables.size()) +
                                " variables for " +
                                std::to_string(f.input_size()) + " inputs");
  }
  std::vector<int> sorted = block.variables;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw std::invalid_argument("block '" + f.name() +
                                "' lists a variable twice");
  }
  if (!sorted.empty() &&
      (sorted.front() < 0 || sorted.back() >= num_variables())) {
    throw std::invalid_argument("block '" + f.name() +
                                "' uses a variable out of range");
  }
}

SparseNlp::BlockStructure SparseNlp::BuildStructure(
    const Block& block, bool is_constraint,
    std::vector<long long>* hessian_keys,
    std::unordered_map<long long, int>* jacobian_index) {
  const NlpFunction& f = *block.function;
  BlockStructure s;
  SplitInputs(f, &s.nonlinear, &s.linear);
  s.ordered = s.nonlinear;
  s.ordered.insert(s.ordered.end(), s.linear.begin(), s.linear.end());
  if (is_constraint) {
    // Terms adding into the same rows share Jacobian entries.
    for (int r = 0; r < f.output_size(); ++r) {
      for (int i = 0; i < f.input_size(); ++i) {
        if (!f.DependsOn(r, i)) continue;
        const long long key =
            static_cast<long long>(Row(block, r)) * num_variables() +
            block.variables[i];
        auto [it, inserted] =
            jacobian_index->emplace(key, static_cast<int>(jac_rows_.size()));
        if (inserted) {
          jac_rows_.push_back(Row(block, r));
          jac_cols_.push_back(block.variables[i]);
        }
        s.jacobian.push_back({r, i, it->second});
      }
    }
  }
  if (f.IsLinear()) {
    // No second derivatives, and a constant Jacobian: evaluate it once.
    if (is_constraint) {
      const Eigen::MatrixXd jac =
          BlockJacobian(f, Eigen::VectorXd::Zero(f.input_size()));
      for (const JacobianEntry& e : s.jacobian) {
        s.constant_jacobian.push_back(jac(e.output, e.input));
      }
    }
    return s;
  }
  // Lower-triangle pairs with at least one nonlinear input.
  std::vector<bool> is_nonlinear(f.input_size(), false);
  for (int i : s.nonlinear) is_nonlinear[i] = true;
  for (int a = 0; a < f.input_size(); ++a) {
    for (int b = 0; b < f.input_size(); ++b) {
      if (f.IsSeparable() && a != b) continue;
      const int ga = block.variables[a], gb = block.variables[b];
      if (ga < gb) continue;  // keep row >= col
      if (!is_nonlinear[a] && !is_nonlinear[b]) continue;
      const long long key = static_cast<long long>(ga) * num_variables() + gb;
      s.hessian.push_back({a, b, -1});
      hessian_keys->push_back(key);
    }
  }
  if (f.IsQuadratic()) {
    // The same Hessian everywhere: each output's, once.
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(f.input_size());
    for (int r = 0; r < f.output_size(); ++r) {
      const Eigen::MatrixXd h =
          BlockWeightedHessian(f, z, Eigen::VectorXd::Unit(f.output_size(), r));
      for (const HessianEntry& e : s.hessian) {
        s.constant_hessian.push_back(h(e.input_a, e.input_b));
      }
    }
  }
  return s;
}

void SparseNlp::Finalize() {
  if (finalized_) return;
  std::vector<std::vector<long long>> constraint_keys(constraints_.size());
  std::vector<std::vector<long long>> objective_keys(objective_.size());
  std::unordered_map<long long, int> jacobian_index;
  for (size_t b = 0; b < constraints_.size(); ++b) {
    constraint_structure_.push_back(BuildStructure(
        constraints_[b], true, &constraint_keys[b], &jacobian_index));
  }
  for (size_t b = 0; b < objective_.size(); ++b) {
    objective_structure_.push_back(BuildStructure(
        objective_[b], false, &objective_keys[b], &jacobian_index));
  }
  // One Hessian value per distinct (row, col), in first-seen order.
  std::unordered_map<long long, int> index;
  auto assign = [&](std::vector<BlockStructure>* structures,
                    std::vector<std::vector<long long>>* keys) {
    for (size_t b = 0; b < structures->size(); ++b) {
      for (size_t e = 0; e < (*keys)[b].size(); ++e) {
        const long long key = (*keys)[b][e];
        auto [it, inserted] =
            index.emplace(key, static_cast<int>(hes_rows_.size()));
        if (inserted) {
          hes_rows_.push_back(static_cast<int>(key / num_variables()));
          hes_cols_.push_back(static_cast<int>(key % num_variables()));
        }
        (*structures)[b].hessian[e].value_index = it->second;
      }
    }
  };
  assign(&objective_structure_, &objective_keys);
  assign(&constraint_structure_, &constraint_keys);
  finalized_ = true;
}

double SparseNlp::Objective(const double* x) const {
  Scratch& scratch = LocalScratch();
  double total = 0.0;
  for (const Block& term : objective_) {
    GatherInto(x, term.variables, &scratch.z);
    double value = 0.0;
    term.function->Evaluate(scratch.z.data(), &value);
    total += term.weight * value;
  }
  return total;
}

void SparseNlp::ObjectiveGradient(const double* x, double* gradient) const {
  std::fill(gradient, gradient + num_variables(), 0.0);
  Scratch& scratch = LocalScratch();
  for (const Block& term : objective_) {
    GatherInto(x, term.variables, &scratch.z);
    const double* jacobian =
        BlockJacobianValues(*term.function, scratch.z.data());
    for (size_t i = 0; i < term.variables.size(); ++i) {
      gradient[term.variables[i]] += term.weight * jacobian[i];
    }
  }
}

void SparseNlp::Constraints(const double* x, double* c) const {
  std::fill(c, c + num_constraints(), 0.0);
  Scratch& scratch = LocalScratch();
  for (const Block& block : constraints_) {
    GatherInto(x, block.variables, &scratch.z);
    scratch.values.resize(block.function->output_size());
    block.function->Evaluate(scratch.z.data(), scratch.values.data());
    for (size_t r = 0; r < scratch.values.size(); ++r) {
      c[Row(block, static_cast<int>(r))] += scratch.values[r];
    }
  }
}

void SparseNlp::AddBlockJacobian(int b, const double* x, double* values) const {
  const Block& block = constraints_[b];
  const BlockStructure& structure = constraint_structure_[b];
  if (!structure.constant_jacobian.empty()) {
    // Affine block: its Jacobian was computed once.
    for (size_t k = 0; k < structure.jacobian.size(); ++k) {
      values[structure.jacobian[k].value_index] +=
          structure.constant_jacobian[k];
    }
    return;
  }
  Scratch& scratch = LocalScratch();
  GatherInto(x, block.variables, &scratch.z);
  const double* jac = BlockJacobianValues(*block.function, scratch.z.data());
  const int m = block.function->output_size();
  for (const JacobianEntry& e : structure.jacobian) {
    values[e.value_index] += jac[e.input * m + e.output];
  }
}

void SparseNlp::JacobianValues(const double* x, double* values) const {
  std::fill(values, values + jac_rows_.size(), 0.0);
  for (size_t b = 0; b < constraints_.size(); ++b) {
    AddBlockJacobian(static_cast<int>(b), x, values);
  }
}

void SparseNlp::AccumulateHessian(const Block& block,
                                  const BlockStructure& structure,
                                  const double* x, const double* weights,
                                  double* values) const {
  if (structure.hessian.empty()) return;
  const int m = block.function->output_size();
  if (std::all_of(weights, weights + m, [](double w) { return w == 0.0; })) {
    return;
  }
  if (!structure.constant_hessian.empty()) {
    const size_t entries = structure.hessian.size();
    for (int r = 0; r < m; ++r) {
      if (weights[r] == 0.0) continue;
      const double* h = &structure.constant_hessian[r * entries];
      for (size_t k = 0; k < entries; ++k) {
        values[structure.hessian[k].value_index] += weights[r] * h[k];
      }
    }
    return;
  }
  Scratch& scratch = LocalScratch();
  const int n = block.function->input_size();
  GatherInto(x, block.variables, &scratch.z);
  if (block.function->HasAnalyticDerivatives()) {
    std::vector<double>& h = scratch.analytic_hessian;
    h.assign(static_cast<size_t>(n) * n, 0.0);
    block.function->AnalyticHessian(scratch.z.data(), weights, h.data());
    for (const HessianEntry& e : structure.hessian) {
      values[e.value_index] += h[e.input_b * n + e.input_a];
    }
    return;
  }
  if (scratch.dense.rows() < n) scratch.dense.resize(n, n);
  WeightedHessianForwardOverReverse(
      WeightedHessianInputs(*block.function, scratch.z.data(), weights,
                            structure.ordered,
                            static_cast<int>(structure.nonlinear.size())),
      &scratch.dense);
  for (const HessianEntry& e : structure.hessian) {
    values[e.value_index] += scratch.dense(e.input_a, e.input_b);
  }
}

void SparseNlp::AddBlockHessian(int b, const double* x, const double* y,
                                double* values) const {
  const Block& block = constraints_[b];
  std::vector<double>& weights = LocalScratch().weights;
  weights.resize(block.function->output_size());
  for (size_t r = 0; r < weights.size(); ++r) {
    weights[r] = y[Row(block, static_cast<int>(r))];
  }
  AccumulateHessian(block, constraint_structure_[b], x, weights.data(), values);
}

void SparseNlp::AddObjectiveTermHessian(int t, const double* x, double sigma,
                                        double* values) const {
  const double weight = sigma * objective_[t].weight;
  AccumulateHessian(objective_[t], objective_structure_[t], x, &weight, values);
}

void SparseNlp::HessianValues(const double* x, double sigma, const double* y,
                              double* values) const {
  std::fill(values, values + hes_rows_.size(), 0.0);
  if (sigma != 0.0) {
    for (size_t t = 0; t < objective_.size(); ++t) {
      AddObjectiveTermHessian(static_cast<int>(t), x, sigma, values);
    }
  }
  for (size_t b = 0; b < constraints_.size(); ++b) {
    AddBlockHessian(static_cast<int>(b), x, y, values);
  }
}

}  // namespace workbench
