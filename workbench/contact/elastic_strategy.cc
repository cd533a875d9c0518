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

#include <algorithm>
#include <limits>

#include "workbench/contact/contact_strategy.h"

namespace workbench {
namespace {

// -s added into the product rows of one block: a_i b_i - s <= 0.
struct NegatedSlack {
  int rows;
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int r = 0; r < rows; ++r) out[r] = -z[0];
  }
};

// rho s in the objective (the weight is the term's).
struct Slack {
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = z[0];
  }
};

class ElasticStrategy final : public ContactStrategy {
 public:
  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override {
    return "weight rho of the slack (objective units per NLP product unit)";
  }
  std::vector<double> DefaultHomotopy() const override {
    return {1e2, 1e4, 1e6};
  }
  double DefaultValue() const override { return 1e4; }

  StrategyVariables AddSharedVariables(const ContactOptions& options,
                                       SparseNlp* nlp) const override {
    StrategyVariables shared;
    shared.slack = nlp->AddVariables(1, options.complementarity_tolerance,
                                     std::numeric_limits<double>::infinity(),
                                     options.complementarity_tolerance);
    nlp->AddObjectiveTerm(
        MakeNlpFunction("elastic_slack", 1, 1, Slack{}, {}, /*linear=*/true),
        {shared.slack}, Value(options), kComplementarityObjectiveGroup);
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
    nlp->AddConstraintTerm(
        product_rows,
        MakeNlpFunction("elastic_bound", 1, block.pairs,
                        NegatedSlack{block.pairs}, {}, /*linear=*/true),
        {shared.slack});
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

  bool MeetsTarget(const ContactOptions& options,
                   const StrategyVariables& shared,
                   const Eigen::VectorXd& z) const override {
    // At its bound, up to the barrier's last offset.
    return shared.slack >= 0 &&
           z[shared.slack] <= kTargetMargin * options.complementarity_tolerance;
  }

 private:
  // How far above its bound tol the slack may end and meet the target.
  static constexpr double kTargetMargin = 1.01;
  std::string name_ = "elastic";
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakeElasticStrategy() {
  return std::make_unique<ElasticStrategy>();
}

}  // namespace workbench
