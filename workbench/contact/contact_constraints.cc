#include "workbench/contact/contact_constraints.h"

namespace workbench {

ContactPairs::ContactPairs(const MultibodyModel* model,
                           std::vector<int> enabled, bool slip,
                           bool separate_gap_configuration, double force_scale,
                           Output output)
    : model_(model),
      enabled_(std::move(enabled)),
      slip_(slip),
      separate_(separate_gap_configuration),
      force_scale_(force_scale),
      output_(output) {}

int ContactPairs::input_size() const {
  const int n = model_->dof();
  const int ne = static_cast<int>(enabled_.size());
  return (separate_ ? n : 0) + 2 * n + (slip_ ? 4 : 2) * ne;
}

int ContactPairs::pair_count() const {
  return (slip_ ? 4 : 1) * static_cast<int>(enabled_.size());
}

int ContactPairs::extra_count() const {
  return slip_ ? 0 : 3 * static_cast<int>(enabled_.size());
}

int ContactPairs::output_size() const {
  switch (output_) {
    case Output::kFactors:
      return pair_count() + extra_count();
    case Output::kProducts:
      return pair_count();
    case Output::kProductSum:
      return 1;
  }
  return 0;
}

}  // namespace workbench
