#ifndef WORKBENCH_NLP_SPARSE_NLP_H_
#define WORKBENCH_NLP_SPARSE_NLP_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "workbench/nlp/nlp_function.h"

namespace workbench {

// A nonlinear program assembled from small blocks:
//
//   minimize    sum_t  w_t f_t(x[I_t])
//   subject to  c_lower <= c_b(x[I_b]) <= c_upper   for every block b,
//               x_lower <= x <= x_upper.
//
// Finalize() builds the sparsity of the constraint Jacobian and of the
// lower triangle of the Hessian of the Lagrangian once, from the blocks'
// variable lists and declared structure. Derivatives are exact: a block's
// own closed form where it supplies one (NlpFunction::
// HasAnalyticDerivatives), else Jacobians by ceres::Jet chunks and Hessians
// by forward over reverse (taped_dual.h) with second-order directions on
// each block's nonlinear inputs only.
class SparseNlp {
 public:
  struct Block {
    std::shared_ptr<const NlpFunction> function;
    std::vector<int> variables;  // global index of each function input
    int first_row = -1;          // constraints only
    double weight = 1.0;         // objective terms only
    std::string group;           // label for reports, e.g. "defect"
    std::vector<int> rows;       // explicit rows of a term (else contiguous)
  };

  // Adds `count` variables with common bounds and initial value; returns the
  // index of the first.
  int AddVariables(int count, double lower, double upper, double initial);
  void SetBounds(int index, double lower, double upper);
  void SetInitial(int index, double value);

  void AddObjectiveTerm(std::shared_ptr<const NlpFunction> function,
                        std::vector<int> variables, double weight = 1.0,
                        std::string group = "objective");
  // lower <= c(x[variables]) <= upper; returns the block's first row.
  int AddConstraint(std::shared_ptr<const NlpFunction> function,
                    std::vector<int> variables, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, std::string group);
  // Adds another function's outputs into existing rows
  // [first_row, first_row + outputs): a constraint written as a sum of
  // terms with their own variables, so each term's derivatives cost only
  // its own inputs (e.g. the contact forces of each point separately).
  void AddConstraintTerm(int first_row,
                         std::shared_ptr<const NlpFunction> function,
                         std::vector<int> variables);
  // The same into arbitrary existing rows, one per output.
  void AddConstraintTerm(std::vector<int> rows,
                         std::shared_ptr<const NlpFunction> function,
                         std::vector<int> variables);

  // Builds the derivative structures; no blocks may be added afterwards.
  // Throws std::invalid_argument on inconsistent blocks (wrong sizes,
  // out-of-range or repeated variables).
  void Finalize();
  bool finalized() const { return finalized_; }

  int num_variables() const { return static_cast<int>(x_lower_.size()); }
  int num_constraints() const { return static_cast<int>(c_lower_.size()); }
  const Eigen::VectorXd& variable_lower() const { return x_lower_; }
  const Eigen::VectorXd& variable_upper() const { return x_upper_; }
  const Eigen::VectorXd& initial() const { return x_initial_; }
  const Eigen::VectorXd& constraint_lower() const { return c_lower_; }
  const Eigen::VectorXd& constraint_upper() const { return c_upper_; }
  const std::vector<Block>& constraints() const { return constraints_; }
  const std::vector<Block>& objective_terms() const { return objective_; }

  // Sparsity: (row, col) triplets of the constraint Jacobian and of the
  // lower triangle (row >= col) of the Lagrangian Hessian.
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  const std::vector<int>& hessian_rows() const { return hes_rows_; }
  const std::vector<int>& hessian_cols() const { return hes_cols_; }

  double Objective(const double* x) const;
  void ObjectiveGradient(const double* x, double* gradient) const;
  void Constraints(const double* x, double* c) const;
  void JacobianValues(const double* x, double* values) const;
  // Lower triangle of sigma * Hessian(objective) + sum_i y_i Hessian(c_i).
  void HessianValues(const double* x, double sigma, const double* y,
                     double* values) const;
  // One block's share of JacobianValues / HessianValues, added into
  // `values` (what those loops do per block; for per-block profiles).
  void AddBlockJacobian(int constraint, const double* x, double* values) const;
  void AddBlockHessian(int constraint, const double* x, const double* y,
                       double* values) const;
  void AddObjectiveTermHessian(int term, const double* x, double sigma,
                               double* values) const;

 private:
  struct JacobianEntry {
    int output, input, value_index;
  };
  struct HessianEntry {
    int input_a, input_b, value_index;  // local inputs, H(a, b)
  };
  struct BlockStructure {
    std::vector<int> nonlinear;             // local inputs, nonlinear first...
    std::vector<int> linear;                // ...then the rest
    std::vector<int> ordered;               // nonlinear, then linear
    std::vector<double> constant_jacobian;  // per entry, affine blocks only
    std::vector<JacobianEntry> jacobian;
    std::vector<HessianEntry> hessian;
    // Quadratic blocks only: H_r(entry) per output r, entry fastest.
    std::vector<double> constant_hessian;
  };

  void CheckBlock(const Block& block) const;
  static int Row(const Block& block, int output) {
    return block.rows.empty() ? block.first_row + output : block.rows[output];
  }
  // Adds sum_r w_r Hessian(c_r) of the block at x into its entries.
  void AccumulateHessian(const Block& block, const BlockStructure& structure,
                         const double* x, const double* weights,
                         double* values) const;
  BlockStructure BuildStructure(
      const Block& block, bool is_constraint,
      std::vector<long long>* hessian_keys,
      std::unordered_map<long long, int>* jacobian_index);

  Eigen::VectorXd x_lower_, x_upper_, x_initial_;
  Eigen::VectorXd c_lower_, c_upper_;
  std::vector<Block> constraints_;
  std::vector<Block> objective_;
  std::vector<BlockStructure> constraint_structure_;
  std::vector<BlockStructure> objective_structure_;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> hes_rows_, hes_cols_;
  bool finalized_ = false;
};

// Dense derivatives of one block at z by AD, whether or not the block has a
// closed form (exposed for tests):
// jacobian (m x n) by Jet1 chunks, and the Hessian (n x n) of
// sum_r w_r c_r(z), exact on every pair with a declared nonlinear input
// (zero elsewhere).
Eigen::MatrixXd BlockJacobian(const NlpFunction& function,
                              const Eigen::VectorXd& z,
                              Eigen::VectorXd* value = nullptr);
Eigen::MatrixXd BlockWeightedHessian(const NlpFunction& function,
                                     const Eigen::VectorXd& z,
                                     const Eigen::VectorXd& weights);

}  // namespace workbench

#endif  // WORKBENCH_NLP_SPARSE_NLP_H_
