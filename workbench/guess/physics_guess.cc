#include "workbench/guess/physics_guess.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "workbench/common/input_error.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Ceres parameter blocks: maximal runs of consecutive NLP variables that
// belong to one point (or to the free horizon).
struct VariableLayout {
  std::vector<int> block_start, block_size;
  std::vector<int> block_of;  // per variable
};

VariableLayout BuildLayout(const Transcription& tr) {
  const int n = tr.nlp().num_variables();
  std::vector<int> owner(n, -1);
  const int nx = tr.model().state_size();
  const int nu = tr.model().control_size();
  const int na =
      tr.model().position_size() > 0 ? tr.model().position_size() : nx;
  auto mark = [&](int first, int count, int id) {
    if (first < 0) return;
    for (int i = 0; i < count; ++i) owner[first + i] = id;
  };
  for (size_t p = 0; p < tr.points().size(); ++p) {
    const Transcription::PointLayout& pt = tr.points()[p];
    const int id = static_cast<int>(p);
    mark(pt.x, nx, id);
    mark(pt.u, nu, id);
    mark(pt.contact, tr.contact_variables_per_point(), id);
    mark(pt.a, na, id);
  }
  if (tr.duration_variable() >= 0) {
    owner[tr.duration_variable()] = static_cast<int>(tr.points().size());
  }
  VariableLayout layout;
  layout.block_of.resize(n);
  for (int v = 0; v < n; ++v) {
    if (v == 0 || owner[v] != owner[v - 1]) {
      layout.block_start.push_back(v);
      layout.block_size.push_back(0);
    }
    ++layout.block_size.back();
    layout.block_of[v] = static_cast<int>(layout.block_start.size()) - 1;
  }
  return layout;
}

// A residual of a few NLP variables: maps each to its parameter block and
// offset, and gathers their values.
class VariableCost : public ceres::CostFunction {
 public:
  VariableCost(std::vector<int> variables, const VariableLayout& layout,
               int residuals)
      : variables_(std::move(variables)) {
    for (int v : variables_) {
      const int block = layout.block_of[v];
      auto it = std::find(blocks_.begin(), blocks_.end(), block);
      if (it == blocks_.end()) {
        blocks_.push_back(block);
        mutable_parameter_block_sizes()->push_back(layout.block_size[block]);
        it = blocks_.end() - 1;
      }
      slot_.push_back(static_cast<int>(it - blocks_.begin()));
      offset_.push_back(v - layout.block_start[block]);
    }
    set_num_residuals(residuals);
  }

  // The parameter pointers of AddResidualBlock into the NLP vector `z`.
  std::vector<double*> Parameters(double* z,
                                  const VariableLayout& layout) const {
    std::vector<double*> pointers;
    for (int b : blocks_) pointers.push_back(z + layout.block_start[b]);
    return pointers;
  }

 protected:
  int variable_count() const { return static_cast<int>(variables_.size()); }
  double Value(double const* const* parameters, int i) const {
    return parameters[slot_[i]][offset_[i]];
  }
  // Zeroes every requested Jacobian block.
  void ClearJacobians(double** jacobians) const {
    if (jacobians == nullptr) return;
    for (size_t k = 0; k < blocks_.size(); ++k) {
      if (jacobians[k] == nullptr) continue;
      const int size = parameter_block_sizes()[k];
      std::fill(jacobians[k], jacobians[k] + num_residuals() * size, 0.0);
    }
  }
  // d residual_r / d variable_i += value.
  void AddJacobian(double** jacobians, int r, int i, double value) const {
    double* block = jacobians[slot_[i]];
    if (block == nullptr) return;
    block[r * parameter_block_sizes()[slot_[i]] + offset_[i]] += value;
  }

 private:
  std::vector<int> variables_;
  std::vector<int> blocks_;  // parameter blocks, in AddResidualBlock order
  std::vector<int> slot_;    // per variable: index into blocks_
  std::vector<int> offset_;  // per variable: offset inside its block
};

// r_i = w_i (z[a_i] - z[b_i]) or w_i (z[a_i] - target_i) when b_i < 0.
struct AffineEntry {
  int a = -1, b = -1;
  double target = 0.0, weight = 1.0;
};

std::vector<int> AffineVariables(const std::vector<AffineEntry>& entries) {
  std::vector<int> vars;
  for (const AffineEntry& e : entries) {
    for (int v : {e.a, e.b}) {
      if (v >= 0 && std::find(vars.begin(), vars.end(), v) == vars.end()) {
        vars.push_back(v);
      }
    }
  }
  return vars;
}

class AffineCost final : public VariableCost {
 public:
  AffineCost(std::vector<AffineEntry> entries, const VariableLayout& layout)
      : VariableCost(AffineVariables(entries), layout,
                     static_cast<int>(entries.size())),
        entries_(std::move(entries)),
        vars_(AffineVariables(entries_)) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    ClearJacobians(jacobians);
    for (size_t r = 0; r < entries_.size(); ++r) {
      const AffineEntry& e = entries_[r];
      const int ia = Local(e.a);
      const int ib = e.b >= 0 ? Local(e.b) : -1;
      const double other = ib >= 0 ? Value(parameters, ib) : e.target;
      residuals[r] = e.weight * (Value(parameters, ia) - other);
      if (jacobians == nullptr) continue;
      AddJacobian(jacobians, static_cast<int>(r), ia, e.weight);
      if (ib >= 0) AddJacobian(jacobians, static_cast<int>(r), ib, -e.weight);
    }
    return true;
  }

 private:
  int Local(int v) const {
    return static_cast<int>(std::find(vars_.begin(), vars_.end(), v) -
                            vars_.begin());
  }
  std::vector<AffineEntry> entries_;
  std::vector<int> vars_;
};

// Rows of the NLP written by a set of constraint blocks (a primary block and
// the terms summed into its rows), as weighted residuals: w (c - bound) for
// equality rows, w times the violation of an inequality row (0 inside).
struct RowCluster {
  std::vector<int> blocks;  // indices into SparseNlp::constraints()
  std::vector<int> rows;    // NLP rows, sorted
  std::vector<int> variables;
  std::string group;
};

class ConstraintCost final : public VariableCost {
 public:
  ConstraintCost(const SparseNlp& nlp, const RowCluster& cluster, double weight,
                 const VariableLayout& layout)
      : VariableCost(cluster.variables, layout,
                     static_cast<int>(cluster.rows.size())),
        nlp_(&nlp),
        cluster_(cluster),
        weight_(weight) {
    for (int b : cluster_.blocks) {
      const SparseNlp::Block& block = nlp.constraints()[b];
      std::vector<int> local, rows;
      for (int v : block.variables) {
        local.push_back(static_cast<int>(
            std::find(cluster_.variables.begin(), cluster_.variables.end(), v) -
            cluster_.variables.begin()));
      }
      const int m = block.function->output_size();
      for (int r = 0; r < m; ++r) {
        const int row =
            block.rows.empty() ? block.first_row + r : block.rows[r];
        rows.push_back(static_cast<int>(
            std::lower_bound(cluster_.rows.begin(), cluster_.rows.end(), row) -
            cluster_.rows.begin()));
      }
      local_variables_.push_back(std::move(local));
      local_rows_.push_back(std::move(rows));
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int m = num_residuals();
    const int n = variable_count();
    Eigen::VectorXd values = Eigen::VectorXd::Zero(m);
    Eigen::MatrixXd jac;
    if (jacobians != nullptr) jac = Eigen::MatrixXd::Zero(m, n);
    for (size_t k = 0; k < cluster_.blocks.size(); ++k) {
      const SparseNlp::Block& block = nlp_->constraints()[cluster_.blocks[k]];
      const std::vector<int>& local = local_variables_[k];
      Eigen::VectorXd z(local.size());
      for (size_t i = 0; i < local.size(); ++i) {
        z[i] = Value(parameters, local[i]);
      }
      Eigen::VectorXd c;
      if (jacobians != nullptr) {
        const Eigen::MatrixXd jb = BlockJacobian(*block.function, z, &c);
        for (int r = 0; r < jb.rows(); ++r) {
          for (int i = 0; i < jb.cols(); ++i) {
            jac(local_rows_[k][r], local[i]) += jb(r, i);
          }
        }
      } else {
        c.resize(block.function->output_size());
        block.function->Evaluate(z.data(), c.data());
      }
      for (int r = 0; r < c.size(); ++r) values[local_rows_[k][r]] += c[r];
    }
    ClearJacobians(jacobians);
    for (int r = 0; r < m; ++r) {
      const double lo = nlp_->constraint_lower()[cluster_.rows[r]];
      const double hi = nlp_->constraint_upper()[cluster_.rows[r]];
      double bound = 0.0;
      bool active = true;
      if (values[r] < lo || lo == hi) {
        bound = lo;
      } else if (values[r] > hi) {
        bound = hi;
      } else {
        active = false;
      }
      residuals[r] = active ? weight_ * (values[r] - bound) : 0.0;
      if (!std::isfinite(residuals[r])) return false;
      if (jacobians == nullptr || !active) continue;
      for (int i = 0; i < n; ++i) {
        if (jac(r, i) != 0.0) AddJacobian(jacobians, r, i, weight_ * jac(r, i));
      }
    }
    return true;
  }

 private:
  const SparseNlp* nlp_;
  RowCluster cluster_;
  double weight_;
  std::vector<std::vector<int>> local_variables_;
  std::vector<std::vector<int>> local_rows_;
};

// The group of every NLP row: that of the block that created the row (terms
// summed into rows are labelled "term" and do not own rows).
std::vector<std::string> RowGroups(const SparseNlp& nlp) {
  std::vector<std::string> groups(nlp.num_constraints());
  for (const SparseNlp::Block& block : nlp.constraints()) {
    if (block.group == "term" || !block.rows.empty()) continue;
    for (int r = 0; r < block.function->output_size(); ++r) {
      groups[block.first_row + r] = block.group;
    }
  }
  return groups;
}

// Clusters of blocks sharing rows, each with its rows and variables.
std::vector<RowCluster> BuildClusters(const SparseNlp& nlp) {
  const std::vector<SparseNlp::Block>& blocks = nlp.constraints();
  std::vector<int> owner(nlp.num_constraints(), -1);  // row -> primary block
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].group == "term" || !blocks[b].rows.empty()) continue;
    for (int r = 0; r < blocks[b].function->output_size(); ++r) {
      owner[blocks[b].first_row + r] = static_cast<int>(b);
    }
  }
  std::map<int, RowCluster> by_primary;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const SparseNlp::Block& block = blocks[b];
    const int first = block.rows.empty() ? block.first_row : block.rows.front();
    const int primary = owner[first];
    if (primary < 0) {
      throw std::logic_error("physics guess: a constraint row has no owner");
    }
    RowCluster& cluster = by_primary[primary];
    cluster.blocks.push_back(static_cast<int>(b));
    for (int r = 0; r < block.function->output_size(); ++r) {
      const int row = block.rows.empty() ? block.first_row + r : block.rows[r];
      if (owner[row] != primary) {
        throw std::logic_error(
            "physics guess: a constraint term spans two blocks' rows");
      }
      cluster.rows.push_back(row);
    }
    for (int v : block.variables) cluster.variables.push_back(v);
  }
  std::vector<RowCluster> clusters;
  for (auto& [primary, cluster] : by_primary) {
    cluster.group = blocks[primary].group;
    std::sort(cluster.rows.begin(), cluster.rows.end());
    cluster.rows.erase(std::unique(cluster.rows.begin(), cluster.rows.end()),
                       cluster.rows.end());
    std::vector<int> unique;
    for (int v : cluster.variables) {
      if (std::find(unique.begin(), unique.end(), v) == unique.end()) {
        unique.push_back(v);
      }
    }
    cluster.variables = std::move(unique);
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

bool IsCollocationGroup(const std::string& group) {
  return group == "defect" || group == "dynamics";
}

// max(lo - c, c - hi, 0) of each row.
Eigen::VectorXd RowViolations(const SparseNlp& nlp, const Eigen::VectorXd& z) {
  Eigen::VectorXd c(nlp.num_constraints());
  nlp.Constraints(z.data(), c.data());
  Eigen::VectorXd violation(c.size());
  for (int r = 0; r < c.size(); ++r) {
    violation[r] = std::max({nlp.constraint_lower()[r] - c[r],
                             c[r] - nlp.constraint_upper()[r], 0.0});
  }
  return violation;
}

// The simulation's sample at t = fraction * T, from samples at `times`.
Transcription::Sampler SampleLookup(
    std::shared_ptr<const std::vector<double>> times,
    std::shared_ptr<const std::vector<TrajectorySample>> samples,
    double duration) {
  return [times, samples, duration](double fraction) {
    const double t = fraction * duration;
    auto it = std::lower_bound(times->begin(), times->end(), t - 1e-9);
    size_t k = static_cast<size_t>(it - times->begin());
    if (k >= times->size()) k = times->size() - 1;
    return (*samples)[k];
  };
}

}  // namespace

TranscriptionOptions FirstSolveOptions(const TaskSpec& task) {
  TranscriptionOptions options = task.transcription;
  options.knots = task.knots.empty() ? options.knots : task.knots.front();
  options.mesh.clear();
  options.degrees.clear();
  if (!task.homotopy.empty()) {
    options.contact.homotopy_value = task.homotopy.front();
  }
  return options;
}

double CollocationResidualNorm(const Transcription& transcription,
                               const Eigen::VectorXd& z) {
  const SparseNlp& nlp = transcription.nlp();
  const std::vector<std::string> groups = RowGroups(nlp);
  const Eigen::VectorXd violation = RowViolations(nlp, z);
  double sum = 0.0;
  for (int r = 0; r < violation.size(); ++r) {
    if (IsCollocationGroup(groups[r])) sum += violation[r] * violation[r];
  }
  return std::sqrt(sum);
}

namespace {

// The residual blocks of the fit, owned here so that several Ceres problems
// (one per active-set round, and one for evaluations) can share them.
struct FitResiduals {
  std::vector<std::unique_ptr<VariableCost>> costs;
  std::vector<std::string> terms;  // the term of each cost
  std::map<std::string, int> residual_count;

  void Add(const std::string& term, VariableCost* cost) {
    residual_count[term] += cost->num_residuals();
    costs.emplace_back(cost);
    terms.push_back(term);
  }
};

ceres::Problem::Options SharedCostOptions() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

// Every parameter block, free and unbounded, with every residual: for
// evaluating costs per term and the gradient in the layout's order.
class FitEvaluator {
 public:
  FitEvaluator(const FitResiduals& residuals, const VariableLayout& layout,
               Eigen::VectorXd* z)
      : problem_(SharedCostOptions()) {
    for (size_t b = 0; b < layout.block_start.size(); ++b) {
      double* block = z->data() + layout.block_start[b];
      problem_.AddParameterBlock(block, layout.block_size[b]);
      blocks_.push_back(block);
    }
    for (size_t k = 0; k < residuals.costs.size(); ++k) {
      VariableCost* cost = residuals.costs[k].get();
      by_term_[residuals.terms[k]].push_back(problem_.AddResidualBlock(
          cost, nullptr, cost->Parameters(z->data(), layout)));
    }
  }

  // 1/2 |r|^2 of one term at the current z.
  double TermCost(const std::string& term) {
    auto it = by_term_.find(term);
    if (it == by_term_.end()) return 0.0;
    ceres::Problem::EvaluateOptions options;
    options.parameter_blocks = blocks_;
    options.residual_blocks = it->second;
    double cost = 0.0;
    problem_.Evaluate(options, &cost, nullptr, nullptr, nullptr);
    return cost;
  }

  // d(1/2 |r|^2)/dz over every variable, in NLP order.
  Eigen::VectorXd Gradient() {
    ceres::Problem::EvaluateOptions options;
    options.parameter_blocks = blocks_;
    double cost = 0.0;
    std::vector<double> gradient;
    problem_.Evaluate(options, &cost, nullptr, &gradient, nullptr);
    return Eigen::Map<const Eigen::VectorXd>(gradient.data(),
                                             static_cast<int>(gradient.size()));
  }

 private:
  ceres::Problem problem_;
  std::vector<double*> blocks_;
  std::map<std::string, std::vector<ceres::ResidualBlockId>> by_term_;
};

ceres::Solver::Options FitSolverOptions(int max_iterations) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = max_iterations;
  solver.num_threads = 1;  // deterministic
  solver.function_tolerance = 1e-10;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-10;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  return solver;
}

// One bounded Levenberg-Marquardt solve with the variables in `fixed` held
// at their values (the equality-bounded ones and the active set).
ceres::Solver::Summary SolveRound(const FitResiduals& residuals,
                                  const VariableLayout& layout,
                                  const SparseNlp& nlp,
                                  const std::vector<bool>& fixed,
                                  int max_iterations, Eigen::VectorXd* z) {
  ceres::Problem problem(SharedCostOptions());
  const Eigen::VectorXd& lower = nlp.variable_lower();
  const Eigen::VectorXd& upper = nlp.variable_upper();
  for (size_t b = 0; b < layout.block_start.size(); ++b) {
    const int first = layout.block_start[b];
    const int size = layout.block_size[b];
    double* block = z->data() + first;
    problem.AddParameterBlock(block, size);
    std::vector<int> held;
    for (int i = 0; i < size; ++i) {
      const int v = first + i;
      if (fixed[v]) {
        held.push_back(i);
        continue;
      }
      if (std::isfinite(lower[v])) {
        problem.SetParameterLowerBound(block, i, lower[v]);
      }
      if (std::isfinite(upper[v])) {
        problem.SetParameterUpperBound(block, i, upper[v]);
      }
    }
    if (static_cast<int>(held.size()) == size) {
      problem.SetParameterBlockConstant(block);
    } else if (!held.empty()) {
      problem.SetManifold(block, new ceres::SubsetManifold(size, held));
    }
  }
  for (const auto& cost : residuals.costs) {
    problem.AddResidualBlock(cost.get(), nullptr,
                             cost->Parameters(z->data(), layout));
  }
  ceres::Solver::Summary summary;
  ceres::Solve(FitSolverOptions(max_iterations), &problem, &summary);
  return summary;
}

}  // namespace

namespace {

// The distinct times (s) of the transcription's points, increasing.
std::vector<double> PointTimes(const Transcription& transcription) {
  const double duration = transcription.options().duration;
  std::vector<double> times;
  for (const Transcription::PointLayout& p : transcription.points()) {
    times.push_back(p.fraction * duration);
  }
  std::sort(times.begin(), times.end());
  times.erase(
      std::unique(times.begin(), times.end(),
                  [](double a, double b) { return std::abs(a - b) < 1e-12; }),
      times.end());
  return times;
}

// r_sample per point: W (z - z_sim) over q, v, u and the contact variables.
void AddSampleResiduals(const Transcription& transcription,
                        const PhysicsGuessOptions& options,
                        const Eigen::VectorXd& z_sim,
                        const VariableLayout& layout, FitResiduals* residuals) {
  const DynamicsModel& model = transcription.model();
  const int nx = model.state_size();
  const int nq = model.position_size();
  const int nu = model.control_size();
  const int width = transcription.contact_variables_per_point();
  for (const Transcription::PointLayout& p : transcription.points()) {
    std::vector<AffineEntry> entries;
    if (p.x >= 0) {
      for (int i = 0; i < nx; ++i) {
        const double w = options.sample_weight *
                         (nq > 0 && i >= nq ? options.velocity_time : 1.0);
        entries.push_back({p.x + i, -1, z_sim[p.x + i], w});
      }
    }
    for (int i = 0; i < nu; ++i) {
      entries.push_back(
          {p.u + i, -1, z_sim[p.u + i], options.control_sample_weight});
    }
    if (p.contact >= 0) {
      for (int i = 0; i < width; ++i) {
        entries.push_back({p.contact + i, -1, z_sim[p.contact + i],
                           options.force_sample_weight});
      }
    }
    if (!entries.empty())
      residuals->Add("sample", new AffineCost(entries, layout));
  }
}

// r_smooth between neighbouring points: controls (per 100 N m), forces and
// gamma.
void AddSmoothnessResiduals(const Transcription& transcription,
                            const PhysicsGuessOptions& options,
                            const VariableLayout& layout,
                            FitResiduals* residuals) {
  constexpr double kControlScale = 100.0;  // N m (or N) per unit step
  const int nu = transcription.model().control_size();
  const int width = transcription.contact_variables_per_point();
  const std::vector<Transcription::PointLayout>& points =
      transcription.points();
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    const Transcription::PointLayout& a = points[k];
    const Transcription::PointLayout& b = points[k + 1];
    std::vector<AffineEntry> entries;
    for (int i = 0; i < nu; ++i) {
      entries.push_back(
          {b.u + i, a.u + i, 0.0, options.smoothness_weight / kControlScale});
    }
    if (a.contact >= 0 && b.contact >= 0) {
      for (int i = 0; i < width; ++i) {
        entries.push_back(
            {b.contact + i, a.contact + i, 0.0, options.smoothness_weight});
      }
    }
    if (!entries.empty()) {
      residuals->Add("smoothness", new AffineCost(entries, layout));
    }
  }
}

// r_defect and r_contact: the NLP's constraint rows, cluster by cluster.
void AddConstraintResiduals(const SparseNlp& nlp,
                            const PhysicsGuessOptions& options,
                            const VariableLayout& layout,
                            FitResiduals* residuals) {
  for (const RowCluster& cluster : BuildClusters(nlp)) {
    const bool collocation = IsCollocationGroup(cluster.group);
    const double weight =
        collocation ? options.defect_weight : options.contact_weight;
    if (weight <= 0.0) continue;
    residuals->Add(collocation ? "defect" : "contact",
                   new ConstraintCost(nlp, cluster, weight, layout));
  }
}

// Bounded Levenberg-Marquardt in active-set rounds of at most
// kRoundIterations iterations: Ceres clips each step to the bounds, which
// stalls (trust-region ratio ~0.2, shrinking radius) on variables that
// press against their bound; after each round those (at a bound, with the
// gradient pointing out) are held, and held ones whose gradient points
// back in are freed. The fit ends when a round converges with the active
// set unchanged, or after max_iterations in all.
void RunActiveSetRounds(const Transcription& transcription,
                        const PhysicsGuessOptions& options,
                        const FitResiduals& residuals,
                        const VariableLayout& layout, FitEvaluator* evaluator,
                        Eigen::VectorXd* z, PhysicsGuessReport* report) {
  const SparseNlp& nlp = transcription.nlp();
  const Eigen::VectorXd& lower = nlp.variable_lower();
  const Eigen::VectorXd& upper = nlp.variable_upper();
  const int n = static_cast<int>(z->size());
  std::vector<bool> fixed(n, false);
  for (int v = 0; v < n; ++v) {
    fixed[v] = lower[v] == upper[v] || v == transcription.duration_variable();
  }
  std::vector<bool> active(n, false);
  constexpr int kRoundIterations = 10;
  constexpr int kMaxRounds = 1000;  // a bound on 0-iteration rounds
  report->fit_iterations = 0;
  for (int round = 0; round < kMaxRounds; ++round) {
    std::vector<bool> held = fixed;
    for (int v = 0; v < n; ++v) held[v] = held[v] || active[v];
    const int remaining = options.max_iterations - report->fit_iterations;
    if (remaining <= 0) break;
    const ceres::Solver::Summary summary = SolveRound(
        residuals, layout, nlp, held, std::min(remaining, kRoundIterations), z);
    report->fit_iterations +=
        std::max(0, static_cast<int>(summary.iterations.size()) - 1);
    report->fit_termination =
        std::string(ceres::TerminationTypeToString(summary.termination_type)) +
        ": " + summary.message;
    ++report->fit_rounds;
    const Eigen::VectorXd gradient = evaluator->Gradient();
    bool changed = false;
    for (int v = 0; v < n; ++v) {
      if (fixed[v]) continue;
      const bool presses = ((*z)[v] <= lower[v] && gradient[v] > 0.0) ||
                           ((*z)[v] >= upper[v] && gradient[v] < 0.0);
      if (presses != active[v]) {
        active[v] = presses;
        changed = true;
      }
    }
    if (!changed && summary.termination_type != ceres::NO_CONVERGENCE) break;
  }
}

// The largest violation of the defect, dynamics and contact rows at `z`.
void RecordViolations(const SparseNlp& nlp, const Eigen::VectorXd& z,
                      PhysicsGuessReport* report) {
  const std::vector<std::string> groups = RowGroups(nlp);
  const Eigen::VectorXd violation = RowViolations(nlp, z);
  for (int r = 0; r < violation.size(); ++r) {
    double* target = groups[r] == "defect"     ? &report->max_defect
                     : groups[r] == "dynamics" ? &report->max_dynamics
                                               : &report->max_contact;
    *target = std::max(*target, violation[r]);
  }
}

}  // namespace

PhysicsGuess FitPhysicsGuess(const TaskSpec& task,
                             const Transcription& transcription) {
  const PhysicsGuessOptions& options = task.guess.physics;
  const SparseNlp& nlp = transcription.nlp();
  const double duration = transcription.options().duration;
  PhysicsGuess guess;
  PhysicsGuessReport& report = guess.report;

  // 1. Simulate at every point's time.
  auto times = std::make_shared<std::vector<double>>(PointTimes(transcription));
  auto samples = std::make_shared<const std::vector<TrajectorySample>>(
      SimulatePhysics(task, *times, &report));
  const Eigen::VectorXd z_sim =
      transcription.Pack(SampleLookup(times, samples, duration), duration);

  // 2. The residuals on the NLP's variables.
  const auto fit_start = Clock::now();
  guess.z = z_sim;
  Eigen::VectorXd& z = guess.z;
  const VariableLayout layout = BuildLayout(transcription);
  FitResiduals residuals;
  AddSampleResiduals(transcription, options, z_sim, layout, &residuals);
  AddSmoothnessResiduals(transcription, options, layout, &residuals);
  AddConstraintResiduals(nlp, options, layout, &residuals);
  FitEvaluator evaluator(residuals, layout, &z);
  for (const char* name : {"sample", "defect", "contact", "smoothness"}) {
    PhysicsGuessReport::Term term;
    term.name = name;
    term.residuals = residuals.residual_count[name];
    term.initial_cost = evaluator.TermCost(name);
    report.terms.push_back(term);
  }
  report.initial_collocation_norm = CollocationResidualNorm(transcription, z);

  // 3. The fit.
  RunActiveSetRounds(transcription, options, residuals, layout, &evaluator, &z,
                     &report);
  for (PhysicsGuessReport::Term& term : report.terms) {
    term.final_cost = evaluator.TermCost(term.name);
  }
  z = z.cwiseMax(nlp.variable_lower()).cwiseMin(nlp.variable_upper());
  report.fit_time = SecondsSince(fit_start);
  report.final_collocation_norm = CollocationResidualNorm(transcription, z);
  RecordViolations(nlp, z, &report);
  return guess;
}

}  // namespace workbench
