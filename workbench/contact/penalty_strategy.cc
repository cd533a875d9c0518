// Penalty (l1) complementarity (Ralph, Wright 2004): a_i, b_i >= 0 with
// rho sum_i a_i b_i added to the objective, rho raised over warm-started
// solves. Units of rho: objective units per NLP product unit.

#include "workbench/contact/contact_strategy.h"

namespace workbench {
namespace {

class PenaltyStrategy final : public ContactStrategy {
 public:
  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override {
    return "penalty weight rho (objective units per NLP product unit)";
  }
  std::vector<double> DefaultHomotopy() const override {
    return {1.0, 10.0, 100.0, 1000.0};
  }
  double DefaultValue() const override { return 1e3; }
  PairRows AddPairBlock(const ContactOptions& options,
                        const StrategyVariables& /*shared*/,
                        const PairBlock& block, SparseNlp* nlp) const override {
    const PairRows rows = contact_rows::AddFactors(block, 0.0, nlp);
    if (block.pairs > 0) {
      nlp->AddObjectiveTerm(block.product_sum, block.variables, Value(options),
                            kComplementarityObjectiveGroup);
    }
    return rows;
  }

 private:
  std::string name_ = "penalty";
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakePenaltyStrategy() {
  return std::make_unique<PenaltyStrategy>();
}

}  // namespace workbench
