// Strict complementarity (thesis eq. 3.2.6): a_i, b_i >= 0 and a_i b_i <= 0,
// in one solve. The NLP has no strictly feasible point at a contact (no
// constraint qualification holds), which is what the other strategies
// relax.

#include "workbench/contact/contact_strategy.h"

namespace workbench {
namespace {

class StrictStrategy final : public ContactStrategy {
 public:
  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override { return ""; }
  std::vector<double> DefaultHomotopy() const override { return {}; }
  PairRows AddPairBlock(const ContactOptions& /*options*/,
                        const StrategyVariables& /*shared*/,
                        const PairBlock& block, SparseNlp* nlp) const override {
    return contact_rows::AddFactorsAndProducts(block, 0.0, nlp);
  }

 private:
  std::string name_ = "strict";
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakeStrictStrategy() {
  return std::make_unique<StrictStrategy>();
}

}  // namespace workbench
