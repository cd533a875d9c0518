#include "workbench/contact/contact_strategy.h"

#include <algorithm>

#include "workbench/common/input_error.h"
#include "workbench/model/model_spec.h"

namespace workbench {

// One factory per strategy file (strategy_list.h).
#define WORKBENCH_CONTACT_STRATEGY(Name) \
  std::unique_ptr<const ContactStrategy> Make##Name##Strategy();
#include "workbench/contact/strategy_list.h"
#undef WORKBENCH_CONTACT_STRATEGY

namespace {

const std::vector<std::unique_ptr<const ContactStrategy>>& Registry() {
  static const std::vector<std::unique_ptr<const ContactStrategy>> registry =
      [] {
        std::vector<std::unique_ptr<const ContactStrategy>> r;
#define WORKBENCH_CONTACT_STRATEGY(Name) r.push_back(Make##Name##Strategy());
#include "workbench/contact/strategy_list.h"
#undef WORKBENCH_CONTACT_STRATEGY
        return r;
      }();
  return registry;
}

}  // namespace

namespace contact_rows {

PairRows AddFactorsAndProducts(const PairBlock& block, double bound,
                               SparseNlp* nlp) {
  if (block.pairs == 0) return AddFactors(block, bound, nlp);
  const NlpFunction& f = *block.factors_and_products;
  const int factors = f.output_size() - block.pairs;
  Eigen::VectorXd lo(f.output_size()), hi(f.output_size());
  lo << Eigen::VectorXd::Zero(factors),
      Eigen::VectorXd::Constant(block.pairs, -kInfinity);
  hi << Eigen::VectorXd::Constant(factors, kInfinity),
      Eigen::VectorXd::Constant(block.pairs, bound);
  const int row = nlp->AddConstraint(
      block.factors_and_products, block.variables, lo, hi, "complementarity");
  return {row, f.output_size()};
}

PairRows AddFactors(const PairBlock& block, double bound, SparseNlp* nlp) {
  const int outputs = block.factors->output_size();
  Eigen::VectorXd lo = Eigen::VectorXd::Zero(outputs);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(outputs, kInfinity);
  if (block.sticking_extras) {
    lo[2] = -bound;  // -bound <= lambda_perp v_t <= bound
    hi[2] = bound;
  }
  const int row =
      nlp->AddConstraint(block.factors, block.variables, lo, hi, "contact");
  return {row, outputs};
}

namespace {

// sign * s in every output (the slack is the only input).
struct SignedSlack {
  int rows;
  double sign;
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int r = 0; r < rows; ++r) out[r] = sign * z[0];
  }
};

}  // namespace

int AddWeightedSlack(const ContactOptions& options, double bound, double weight,
                     SparseNlp* nlp) {
  const double tol = options.complementarity_tolerance;
  const int slack = options.close_slack
                        ? nlp->AddVariables(1, tol, tol, tol)
                        : nlp->AddVariables(1, bound, kInfinity, bound);
  nlp->AddObjectiveTerm(
      MakeNlpFunction("elastic_slack", 1, 1, SignedSlack{1, 1.0}, {},
                      /*linear=*/true),
      {slack}, weight, kComplementarityObjectiveGroup);
  return slack;
}

bool SlackAtBound(const ContactOptions& options,
                  const StrategyVariables& shared, const Eigen::VectorXd& z) {
  return shared.slack >= 0 &&
         z[shared.slack] <=
             kSlackTargetMargin * options.complementarity_tolerance;
}

std::optional<double> GrownSlackWeight(const std::vector<double>& schedule) {
  if (schedule.empty()) return std::nullopt;
  double growth = kMinimumSlackGrowth;
  if (schedule.size() >= 2 && schedule[schedule.size() - 2] > 0.0) {
    growth = std::max(growth, schedule.back() / schedule[schedule.size() - 2]);
  }
  return schedule.back() * growth;
}

void AddSlackTerm(const std::vector<int>& rows, double sign, int slack,
                  SparseNlp* nlp) {
  const int count = static_cast<int>(rows.size());
  nlp->AddConstraintTerm(
      rows,
      MakeNlpFunction("elastic_bound", 1, count, SignedSlack{count, sign}, {},
                      /*linear=*/true),
      {slack});
}

}  // namespace contact_rows

const ContactStrategy* FindContactStrategy(const std::string& name) {
  for (const auto& strategy : Registry()) {
    if (strategy->name() == name) return strategy.get();
  }
  return nullptr;
}

std::vector<std::string> ContactStrategyNames() {
  std::vector<std::string> names;
  for (const auto& strategy : Registry()) names.push_back(strategy->name());
  return names;
}

std::string ContactStrategyList() {
  std::string list;
  for (const std::string& name : ContactStrategyNames()) {
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

const ContactStrategy& ContactStrategyOf(const ContactOptions& options,
                                         const std::string& source,
                                         const std::string& key) {
  const ContactStrategy* strategy = FindContactStrategy(options.strategy);
  if (strategy == nullptr) {
    ThrowInputError(source, 0, key,
                    "unknown complementarity strategy '" + options.strategy +
                        "', expected one of: " + ContactStrategyList());
  }
  return *strategy;
}

}  // namespace workbench
