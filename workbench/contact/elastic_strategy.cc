// Elastic mode, l-infinity form (Anitescu, SIAM J. Optim. 2005; the most
// robust Scholtes variant in NOSBENCH, Nurkanovic et al. 2024): one slack
// s bounds every product,
//
//   a_i, b_i >= 0,   a_i b_i <= s,   s >= tol,   objective + rho s,
//
// rho raised over warm-started solves until s reaches tol (the
// complementarity target, ContactOptions::complementarity_tolerance). The
// relaxation is a variable, so each solve finds its own level: once rho
// exceeds the sum of the product rows' multipliers (the exact-penalty
// threshold) s goes to its bound, and the NLP is the relaxed one at
// epsilon = tol, whose interior is not empty (unlike s = 0, the strict
// MPCC, on which interior-point iterations crawl). Units of rho: objective
// units per NLP product unit. No-slip sticking products (lambda_perp v_t)
// stay exact.
//
// "elastic_relaxed" turns it around: the homotopy value is the bound
// epsilon of s (s >= epsilon, NLP product units) and rho is fixed at
// kRelaxedWeight, so each step is the relaxed NLP at epsilon (as the
// relaxed strategy) whose warm start stays feasible: the previous s is
// above the new bound, where a relaxed step starts with every active
// product violating its new epsilon.

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

#include "workbench/contact/contact_strategy.h"

namespace workbench {
namespace {

class ElasticStrategy final : public ContactStrategy {
 public:
  // `value_is_bound`: the homotopy value is the slack's bound epsilon (rho
  // fixed), else the weight rho (bound at the target).
  ElasticStrategy(std::string name, bool value_is_bound)
      : name_(std::move(name)), value_is_bound_(value_is_bound) {}

  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override {
    return value_is_bound_
               ? "bound epsilon of the slack (NLP product units, m x body "
                 "weights)"
               : "weight rho of the slack (objective units per NLP product "
                 "unit)";
  }
  // Measured on the gait (studies/benchmarks/README.md).
  std::vector<double> DefaultHomotopy() const override {
    if (value_is_bound_) return {0.1, 0.01, 1e-3, 1e-4, 1e-5, 1e-6};
    return {1e6, 1e8, 1e10};
  }
  double DefaultValue() const override { return value_is_bound_ ? 1e-6 : 1e10; }

  StrategyVariables AddSharedVariables(const ContactOptions& options,
                                       SparseNlp* nlp) const override {
    StrategyVariables shared;
    const double bound =
        value_is_bound_ ? Value(options) : options.complementarity_tolerance;
    const double weight = value_is_bound_ ? kRelaxedWeight : Value(options);
    shared.slack = contact_rows::AddWeightedSlack(options, bound, weight, nlp);
    return shared;
  }

  PairRows AddPairBlock(const ContactOptions& /*options*/,
                        const StrategyVariables& shared, const PairBlock& block,
                        SparseNlp* nlp) const override {
    const PairRows rows = contact_rows::AddFactorsAndProducts(block, 0.0, nlp);
    if (block.pairs == 0) return rows;
    std::vector<int> product_rows;
    for (int i = 0; i < block.pairs; ++i) {
      product_rows.push_back(rows.first_row + rows.count - block.pairs + i);
    }
    contact_rows::AddSlackTerm(product_rows, -1.0, shared.slack, nlp);
    return rows;
  }

  void InitializeSharedVariables(const StrategyVariables& shared,
                                 double max_product,
                                 Eigen::VectorXd* z) const override {
    if (shared.slack < 0) return;
    // Above every product of the start (feasible rows), and at least its
    // bound (the NLP's initial value).
    (*z)[shared.slack] = std::max((*z)[shared.slack], 2.0 * max_product);
  }

  // The weight keeps growing by the schedule's last ratio: the
  // exact-penalty threshold scales with the task's objective, which no
  // fixed schedule knows.
  std::optional<double> ExtraHomotopyValue(
      const std::vector<double>& schedule) const override {
    if (value_is_bound_) return std::nullopt;
    return contact_rows::GrownSlackWeight(schedule);
  }

  bool MeetsTarget(const ContactOptions& options,
                   const StrategyVariables& shared,
                   const Eigen::VectorXd& z) const override {
    return contact_rows::SlackAtBound(options, shared, z);
  }

 private:
  // rho of elastic_relaxed (objective units per NLP product unit): above
  // the exact-penalty threshold of the walker's tasks.
  static constexpr double kRelaxedWeight = 1e10;
  std::string name_;
  bool value_is_bound_;
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakeElasticStrategy() {
  return std::make_unique<ElasticStrategy>("elastic", false);
}

std::unique_ptr<const ContactStrategy> MakeElasticRelaxedStrategy() {
  return std::make_unique<ElasticStrategy>("elastic_relaxed", true);
}

}  // namespace workbench
