// A contact schedule imposed instead of complementarity
// (contact_schedule.h): every pair block takes the equalities and
// inequalities of its contact's mode at its point, so the NLP is smooth and
// a warm start from the contact-implicit solution it was read from
// converges like a problem without contacts. One solve, no homotopy.
//
// Rows per block (factors of contact_constraints.h: the gap phi for the
// normal pair, [mu lambda_perp - lambda_par+ - lambda_par-, gamma + v_t,
// gamma - v_t] for the friction pairs; a free row is bounded by +-inf),
// by the forces' mode and, where the point carries them, the state rows'
// mode (PointContactMode):
//   forces   flight: lambda = gamma = 0
//            sticking: gamma = 0, cone >= 0
//            sliding +t: lambda_par+ = 0, cone = 0, gamma - v_t = 0
//            sliding -t: lambda_par- = 0, cone = 0, gamma + v_t = 0
//   state    phi >= 0 (flight) or phi = 0 (in contact); sticking: v_t = 0
//            (gamma + v_t = 0 with gamma = 0, or both slip rows = 0);
//            touchdown: J_perp v = 0 after the factor rows.
// A friction block whose rows are all free adds none.
//
// "scheduled_elastic" relaxes every mode row by one slack s shared by the
// whole NLP (the elastic mode of elastic_strategy.cc, Anitescu 2005, on
// the modes instead of the products): a force, friction or gamma set to 0
// becomes 0 <= it <= s; a factor set to 0 becomes 0 <= factor <= s (every
// factor is >= 0 in the contact-implicit problem the schedule was read
// from); the touchdown row |J_perp v| <= s; objective + rho s, s >= tol
// (ContactOptions::complementarity_tolerance), rho raised over the
// homotopy until s reaches tol. A warm start from the contact-implicit
// solution is feasible with s at its largest mode residual, so the polish
// starts without a restoration phase; an s that cannot reach tol says the
// schedule is inconsistent with the motion near the start, by how much.

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "workbench/contact/contact_strategy.h"
#include "workbench/model/model_spec.h"

namespace workbench {
namespace {

// The inputs themselves (a variable's row for its elastic bound).
struct Identity {
  int size;
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int i = 0; i < size; ++i) out[i] = z[i];
  }
};

class ScheduledStrategy final : public ContactStrategy {
 public:
  explicit ScheduledStrategy(bool elastic)
      : name_(elastic ? kScheduledElasticStrategyName : kScheduledStrategyName),
        elastic_(elastic) {}

  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override {
    return elastic_ ? "weight rho of the mode slack (objective units per NLP "
                      "unit: m, m/s or body weights)"
                    : "";
  }
  std::vector<double> DefaultHomotopy() const override {
    if (!elastic_) return {};
    return {1e6, 1e8, 1e10};
  }
  double DefaultValue() const override { return elastic_ ? 1e10 : 0.0; }
  bool imposes_schedule() const override { return true; }
  // The mode rows are bounds and equalities, so at s = tol the NLP keeps
  // an interior (measured: the closing solve of the perturbation's polish
  // against rho = 1e18 at about 11 s per iteration). The contact-implicit
  // elastic strategy does not close: at s = tol it is the relaxed NLP with
  // every active product at its bound, and its closing solve took 583
  // iterations on the perturbation (60 knots) where rho = 1e12 took 266.
  bool closes_slack() const override { return elastic_; }

  StrategyVariables AddSharedVariables(const ContactOptions& options,
                                       SparseNlp* nlp) const override {
    StrategyVariables shared;
    if (elastic_) {
      shared.slack = contact_rows::AddWeightedSlack(
          options, options.complementarity_tolerance, Value(options), nlp);
    }
    return shared;
  }
  void InitializeSharedVariables(const StrategyVariables& shared,
                                 double max_residual,
                                 Eigen::VectorXd* z) const override {
    if (shared.slack < 0) return;
    (*z)[shared.slack] = std::max((*z)[shared.slack], 2.0 * max_residual);
  }
  bool MeetsTarget(const ContactOptions& options,
                   const StrategyVariables& shared,
                   const Eigen::VectorXd& z) const override {
    return contact_rows::SlackAtBound(options, shared, z);
  }
  std::optional<double> ExtraHomotopyValue(
      const std::vector<double>& schedule) const override {
    if (!elastic_) return std::nullopt;
    return contact_rows::GrownSlackWeight(schedule);
  }

  PairRows AddPairBlock(const ContactOptions& /*options*/,
                        const StrategyVariables& shared, const PairBlock& block,
                        SparseNlp* nlp) const override {
    if (!block.mode.has_value()) {
      throw std::logic_error("scheduled strategy: a pair block without mode");
    }
    const PointContactMode& at = *block.mode;
    const std::vector<int>& vars = block.variables;
    if (block.normal) return AddNormalRows(at, block, shared, nlp);
    if (vars.size() < 4 || block.factors->output_size() != 3) {
      throw std::logic_error("scheduled strategy: friction without slip");
    }
    const size_t first = vars.size() - 4;  // lambda_perp
    const int plus = vars[first + 1], minus = vars[first + 2];
    const int gamma = vars[first + 3];
    // Bounds of [cone, gamma + v_t, gamma - v_t], free to start with.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(-kInfinity);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(kInfinity);
    auto equal = [&](int row) { lo[row] = hi[row] = 0.0; };
    std::vector<int> zero;  // variables the mode sets to 0
    switch (at.mode) {
      case ScheduledMode::kFlight:
        zero = {plus, minus, gamma};
        break;
      case ScheduledMode::kSticking:
        lo[0] = 0.0;
        zero = {gamma};
        break;
      case ScheduledMode::kSlidingForward:
        zero = {plus};
        equal(0);
        equal(2);
        break;
      case ScheduledMode::kSlidingBackward:
        zero = {minus};
        equal(0);
        equal(1);
        break;
    }
    const bool gamma_zero = zero.back() == gamma;
    // v_t = 0 on the state: gamma + v_t = 0 with gamma = 0, else both slip
    // rows (gamma = +-v_t).
    if (at.velocity_rows && at.state_mode == ScheduledMode::kSticking &&
        !at.tangent_implied) {
      equal(1);
      if (!gamma_zero) equal(2);
    }
    PairRows rows{nlp->num_constraints(), 0};
    auto add = [&](const PairRows& more) {
      if (more.count == 0) return;
      if (rows.count == 0) rows.first_row = more.first_row;
      rows.count += more.count;
    };
    add(AddFactorRows(block.factors, vars, lo, hi, shared, nlp));
    add(ZeroVariables(zero, shared, nlp));
    if (!at.state_rows || !at.touchdown) return rows;
    if (block.normal_velocity == nullptr) {
      throw std::logic_error("scheduled strategy: touchdown without J_perp v");
    }
    const int inputs = block.normal_velocity->input_size();
    const std::vector<int> chain(vars.begin(), vars.begin() + inputs);
    const Eigen::VectorXd zero_row = Eigen::VectorXd::Zero(1);
    const Eigen::VectorXd free_row = Eigen::VectorXd::Constant(1, kInfinity);
    if (!elastic_) {
      add({nlp->AddConstraint(block.normal_velocity, chain, zero_row, zero_row,
                              "touchdown"),
           1});
      rows.touchdown_rows = 1;
      return rows;
    }
    // -s <= J_perp v <= s.
    const int below = nlp->AddConstraint(block.normal_velocity, chain,
                                         -free_row, zero_row, "touchdown");
    contact_rows::AddSlackTerm({below}, -1.0, shared.slack, nlp);
    const int above = nlp->AddConstraint(block.normal_velocity, chain, zero_row,
                                         free_row, "touchdown");
    contact_rows::AddSlackTerm({above}, 1.0, shared.slack, nlp);
    add({below, 2});
    rows.touchdown_rows = 2;
    return rows;
  }

 private:
  // lambda_perp = 0 in flight; the gap row of the state's mode.
  PairRows AddNormalRows(const PointContactMode& at, const PairBlock& block,
                         const StrategyVariables& shared,
                         SparseNlp* nlp) const {
    PairRows rows = ZeroVariables(at.mode == ScheduledMode::kFlight
                                      ? std::vector<int>{block.variables.back()}
                                      : std::vector<int>{},
                                  shared, nlp);
    if (!at.state_rows) return rows;
    const bool flight = at.state_mode == ScheduledMode::kFlight;
    const PairRows gap = AddFactorRows(
        block.factors, block.variables, Eigen::VectorXd::Zero(1),
        Eigen::VectorXd::Constant(1, flight ? kInfinity : 0.0), shared, nlp);
    if (rows.count == 0) return gap;
    rows.count += gap.count;
    return rows;
  }

  // Variables set to 0 (their lower bound): fixed there, or elastic rows
  // 0 <= v <= s.
  PairRows ZeroVariables(const std::vector<int>& vars,
                         const StrategyVariables& shared,
                         SparseNlp* nlp) const {
    if (vars.empty()) return {nlp->num_constraints(), 0};
    if (!elastic_) {
      for (int v : vars) nlp->SetBounds(v, 0.0, 0.0);
      return {nlp->num_constraints(), 0};
    }
    const int n = static_cast<int>(vars.size());
    const int row = nlp->AddConstraint(
        MakeNlpFunction("mode_zero", n, n, Identity{n}, {}, /*linear=*/true),
        vars, Eigen::VectorXd::Constant(n, -kInfinity),
        Eigen::VectorXd::Zero(n), "contact_mode");
    std::vector<int> rows;
    for (int i = 0; i < n; ++i) rows.push_back(row + i);
    contact_rows::AddSlackTerm(rows, -1.0, shared.slack, nlp);
    return {row, n};
  }

  // lo <= factors <= hi; none when every row is free. Elastic: the rows
  // set to 0 become 0 <= factor <= s.
  PairRows AddFactorRows(const std::shared_ptr<const NlpFunction>& factors,
                         const std::vector<int>& vars, Eigen::VectorXd lo,
                         const Eigen::VectorXd& hi,
                         const StrategyVariables& shared,
                         SparseNlp* nlp) const {
    if (!(lo.array() > -kInfinity).any()) return {nlp->num_constraints(), 0};
    const int k = static_cast<int>(lo.size());
    const int row = nlp->AddConstraint(
        factors, vars, lo,
        elastic_ ? Eigen::VectorXd::Constant(k, kInfinity) : hi,
        "contact_mode");
    if (!elastic_ || !(hi.array() < kInfinity).any()) return {row, k};
    std::vector<int> slack_rows;
    const int second = nlp->AddConstraint(
        factors, vars, Eigen::VectorXd::Constant(k, -kInfinity), hi,
        "contact_mode");
    for (int i = 0; i < k; ++i) {
      if (hi[i] < kInfinity) slack_rows.push_back(second + i);
    }
    contact_rows::AddSlackTerm(slack_rows, -1.0, shared.slack, nlp);
    return {row, 2 * k};
  }

  std::string name_;
  bool elastic_;
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakeScheduledStrategy() {
  return std::make_unique<ScheduledStrategy>(false);
}

std::unique_ptr<const ContactStrategy> MakeScheduledElasticStrategy() {
  return std::make_unique<ScheduledStrategy>(true);
}

}  // namespace workbench
