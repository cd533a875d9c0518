#ifndef WORKBENCH_CONTACT_CONTACT_STRATEGY_H_
#define WORKBENCH_CONTACT_CONTACT_STRATEGY_H_

// How the complementarity pairs 0 <= a_i _|_ b_i >= 0 of the implicit
// contacts (thesis §3.2.2, eqs. 4.3.1g-k; contact_constraints.h) enter the
// NLP. A strategy adds the rows of every pair block, may add variables the
// whole NLP shares, says what a homotopy value means and which schedule it
// takes by default, and how a warm start's contact variables are repaired.
// One file per strategy (strict_strategy.cc, ...), one line each in the
// registry (contact_strategy.cc); FindContactStrategy picks one by the name
// task files, the command line and studies use.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "workbench/contact/contact_schedule.h"
#include "workbench/nlp/sparse_nlp.h"
#include "workbench/transcription/transcription_options.h"

namespace workbench {

// The pairs of one contact point at one mesh point (a NormalPair or a
// FrictionPairs of contact_constraints.h) as three views of one function.
struct PairBlock {
  std::shared_ptr<const NlpFunction> factors;  // a_i (>= 0), extras
  // [a_1..a_k, a_1 b_1..a_k b_k], from one evaluation of the kinematics.
  std::shared_ptr<const NlpFunction> factors_and_products;
  std::shared_ptr<const NlpFunction> product_sum;  // sum_i a_i b_i
  std::vector<int> variables;                      // NLP variable per input
  int pairs = 0;                                   // k
  // No-slip friction: factor 2 is the sticking product lambda_perp v_t,
  // imposed within +-(the strategy's relaxation).
  bool sticking_extras = false;
  // The normal pair (inputs [q' chain, lambda_perp]), else the friction
  // pairs (inputs [q chain, v chain, lambda_perp, lambda_par+,
  // lambda_par-, gamma] with slip).
  bool normal = false;
  // The mode of the block's contact at its point under a contact schedule
  // (the scheduled strategy); none for the contact-implicit strategies.
  std::optional<PointContactMode> mode;
  // Friction pairs: the normal velocity J_perp(q) v [m/s] of the contact
  // point, on the block's first 2 m inputs (chain q, chain v).
  std::shared_ptr<const NlpFunction> normal_velocity;
};

// The strategy that imposes a contact schedule (scheduled_strategy.cc).
inline constexpr const char* kScheduledStrategyName = "scheduled";
// The same schedule with every mode row relaxed by one elastic slack
// (scheduled_strategy.cc): the polish's default.
inline constexpr const char* kScheduledElasticStrategyName =
    "scheduled_elastic";

// The objective group of every term a strategy adds to the objective (the
// penalty's products, the elastic slack), so reports can take it out.
inline constexpr const char* kComplementarityObjectiveGroup = "complementarity";

// NLP variables a strategy shares across every pair block (-1: none).
struct StrategyVariables {
  int slack = -1;  // the elastic mode's bound s on every product
};

// Rows a strategy added for one pair block.
struct PairRows {
  int first_row = -1;
  int count = 0;
  // The last rows of the block that are touchdown rows (J_perp v, the
  // scheduled strategies).
  int touchdown_rows = 0;
};

class ContactStrategy {
 public:
  virtual ~ContactStrategy() = default;

  // The registry name ("strict", "relaxed", ...).
  virtual const std::string& name() const = 0;
  // What a homotopy value is, with its unit (for messages and help); empty
  // when the strategy takes no homotopy (a single solve).
  virtual std::string homotopy_meaning() const = 0;
  bool has_homotopy() const { return !homotopy_meaning().empty(); }
  // The schedule a task without its own `homotopy` gets.
  virtual std::vector<double> DefaultHomotopy() const = 0;
  // The setting of a single solve without a homotopy value.
  virtual double DefaultValue() const { return 0.0; }

  // Adds the variables every pair block shares; called once per NLP before
  // the pair blocks.
  virtual StrategyVariables AddSharedVariables(
      const ContactOptions& /*options*/, SparseNlp* /*nlp*/) const {
    return {};
  }
  // Adds the rows (and objective terms) of one pair block.
  virtual PairRows AddPairBlock(const ContactOptions& options,
                                const StrategyVariables& shared,
                                const PairBlock& block,
                                SparseNlp* nlp) const = 0;
  // Sets the shared variables of a start whose largest product is
  // `max_product` (NLP units), so the start satisfies the product rows.
  virtual void InitializeSharedVariables(const StrategyVariables& /*shared*/,
                                         double /*max_product*/,
                                         Eigen::VectorXd* /*z*/) const {}

  // The product bound epsilon a warm start's contact variables are repaired
  // to (Transcription::ProjectContacts); 0 switches the repair off.
  virtual double RepairRelaxation(const ContactOptions& /*options*/) const {
    return 0.0;
  }
  // True when a converged solve at `z` already meets the complementarity
  // target (ContactOptions::complementarity_tolerance), so the rest of the
  // homotopy can be skipped.
  virtual bool MeetsTarget(const ContactOptions& /*options*/,
                           const StrategyVariables& /*shared*/,
                           const Eigen::VectorXd& /*z*/) const {
    return false;
  }

  // The value to solve next when the last step of `schedule` converged
  // without meeting the target (MeetsTarget); none ends the homotopy there.
  virtual std::optional<double> ExtraHomotopyValue(
      const std::vector<double>& /*schedule*/) const {
    return std::nullopt;
  }

  // True for a strategy whose elastic slack, once within reach of its
  // target, is better fixed there (ContactOptions::close_slack) than driven
  // by a larger weight.
  virtual bool closes_slack() const { return false; }

  // True for a strategy that imposes ContactOptions::schedule instead of
  // complementarity pairs.
  virtual bool imposes_schedule() const { return false; }

  // The homotopy value of `options` (its own, or DefaultValue()).
  double Value(const ContactOptions& options) const {
    return options.homotopy_value.value_or(DefaultValue());
  }
};

// Row builders the strategies share.
namespace contact_rows {
// 0 <= a_i and a_i b_i <= bound in one block of factors_and_products (the
// kinematics behind a_i evaluated once for values, Jacobian and Hessian);
// without pairs, the factors alone (sticking extras within +-bound).
PairRows AddFactorsAndProducts(const PairBlock& block, double bound,
                               SparseNlp* nlp);
// 0 <= a_i only (sticking extras within +-bound).
PairRows AddFactors(const PairBlock& block, double bound, SparseNlp* nlp);
// One slack s >= bound shared by every block, weight * s in the objective
// (group kComplementarityObjectiveGroup), starting at `bound`; with
// ContactOptions::close_slack, s fixed at the options' tolerance instead.
// Returns its variable.
int AddWeightedSlack(const ContactOptions& options, double bound, double weight,
                     SparseNlp* nlp);
// True when the shared slack ends at its bound tol
// (ContactOptions::complementarity_tolerance), up to the barrier's last
// offset (kSlackTargetMargin times tol).
inline constexpr double kSlackTargetMargin = 1.01;
bool SlackAtBound(const ContactOptions& options,
                  const StrategyVariables& shared, const Eigen::VectorXd& z);
// The next weight of a slack whose last weight in `schedule` left it above
// its bound: the last times the schedule's last ratio, at least
// kMinimumSlackGrowth; none for an empty schedule.
inline constexpr double kMinimumSlackGrowth = 10.0;
std::optional<double> GrownSlackWeight(const std::vector<double>& schedule);
// sign * s added into each of `rows` (existing rows of `nlp`).
void AddSlackTerm(const std::vector<int>& rows, double sign, int slack,
                  SparseNlp* nlp);
}  // namespace contact_rows

// The registered strategy called `name`, or null.
const ContactStrategy* FindContactStrategy(const std::string& name);
// The strategy of `options`; throws InputError naming `source` and `key`
// (with the registered names) when it is not registered.
const ContactStrategy& ContactStrategyOf(
    const ContactOptions& options, const std::string& source = "task",
    const std::string& key = "contact.strategy");
// Registered names, in registry order.
std::vector<std::string> ContactStrategyNames();
// "strict, relaxed, ..." for messages.
std::string ContactStrategyList();

}  // namespace workbench

#endif  // WORKBENCH_CONTACT_CONTACT_STRATEGY_H_
