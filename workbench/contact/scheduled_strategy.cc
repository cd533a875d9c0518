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

#include <stdexcept>

#include "workbench/contact/contact_strategy.h"
#include "workbench/model/model_spec.h"

namespace workbench {
namespace {

class ScheduledStrategy final : public ContactStrategy {
 public:
  const std::string& name() const override { return name_; }
  std::string homotopy_meaning() const override { return ""; }
  std::vector<double> DefaultHomotopy() const override { return {}; }

  PairRows AddPairBlock(const ContactOptions& /*options*/,
                        const StrategyVariables& /*shared*/,
                        const PairBlock& block, SparseNlp* nlp) const override {
    if (!block.mode.has_value()) {
      throw std::logic_error("scheduled strategy: a pair block without mode");
    }
    const PointContactMode& at = *block.mode;
    const std::vector<int>& vars = block.variables;
    if (block.normal) return AddNormalRows(at, block, nlp);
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
    bool gamma_zero = false;
    switch (at.mode) {
      case ScheduledMode::kFlight:
        for (int v : {plus, minus}) nlp->SetBounds(v, 0.0, 0.0);
        gamma_zero = true;
        break;
      case ScheduledMode::kSticking:
        lo[0] = 0.0;
        gamma_zero = true;
        break;
      case ScheduledMode::kSlidingForward:
        nlp->SetBounds(plus, 0.0, 0.0);
        equal(0);
        equal(2);
        break;
      case ScheduledMode::kSlidingBackward:
        nlp->SetBounds(minus, 0.0, 0.0);
        equal(0);
        equal(1);
        break;
    }
    if (gamma_zero) nlp->SetBounds(gamma, 0.0, 0.0);
    // v_t = 0 on the state: gamma + v_t = 0 with gamma = 0, else both slip
    // rows (gamma = +-v_t).
    if (at.velocity_rows && at.state_mode == ScheduledMode::kSticking &&
        !at.tangent_implied) {
      equal(1);
      if (!gamma_zero) equal(2);
    }
    PairRows rows{nlp->num_constraints(), 0};
    if ((lo.array() > -kInfinity).any()) {
      rows.first_row =
          nlp->AddConstraint(block.factors, vars, lo, hi, "contact_mode");
      rows.count = 3;
    }
    if (!at.state_rows || !at.touchdown) return rows;
    if (block.normal_velocity == nullptr) {
      throw std::logic_error("scheduled strategy: touchdown without J_perp v");
    }
    const int inputs = block.normal_velocity->input_size();
    const int row = nlp->AddConstraint(
        block.normal_velocity,
        std::vector<int>(vars.begin(), vars.begin() + inputs),
        Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), "touchdown");
    if (rows.count == 0) rows.first_row = row;
    ++rows.count;
    return rows;
  }

 private:
  // lambda_perp = 0 in flight; the gap row of the state's mode.
  static PairRows AddNormalRows(const PointContactMode& at,
                                const PairBlock& block, SparseNlp* nlp) {
    if (at.mode == ScheduledMode::kFlight) {
      nlp->SetBounds(block.variables.back(), 0.0, 0.0);
    }
    if (!at.state_rows) return {nlp->num_constraints(), 0};
    const bool flight = at.state_mode == ScheduledMode::kFlight;
    const int row = nlp->AddConstraint(
        block.factors, block.variables, Eigen::VectorXd::Zero(1),
        Eigen::VectorXd::Constant(1, flight ? kInfinity : 0.0), "contact_mode");
    return {row, 1};
  }

  std::string name_ = kScheduledStrategyName;
};

}  // namespace

std::unique_ptr<const ContactStrategy> MakeScheduledStrategy() {
  return std::make_unique<ScheduledStrategy>();
}

}  // namespace workbench
