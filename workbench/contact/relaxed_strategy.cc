// Relaxed complementarity (Scholtes 2001; Posa, Cantu, Tedrake, IJRR 2014):
// a_i, b_i >= 0 and a_i b_i <= epsilon, epsilon driven towards 0 over
// warm-started solves. Units of epsilon: the product's NLP units (gap in m
// times force in body weights, or speed in m/s times force).

#include "workbench/contact/contact_strategy.h"

namespace workbench {
namespace {

class RelaxedStrategy final : public ContactStrategy {
 public:
  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override {
    return "relaxation epsilon (NLP product units, m x body weights)";
  }
  std::vector<double> DefaultHomotopy() const override {
    return {1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8};
  }
  PairRows AddPairBlock(const ContactOptions& options,
                        const StrategyVariables& /*shared*/,
                        const PairBlock& block, SparseNlp* nlp) const override {
    return contact_rows::AddFactorsAndProducts(block, Value(options), nlp);
  }
  double RepairRelaxation(const ContactOptions& options) const override {
    return Value(options);
  }

 private:
  std::string name_ = "relaxed";
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakeRelaxedStrategy() {
  return std::make_unique<RelaxedStrategy>();
}

}  // namespace workbench
