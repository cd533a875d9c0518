#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include "workbench/contact/contact_constraints.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/transcription/block_terms.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
using transcription_internal::Append;
using transcription_internal::Range;
using transcription_internal::Wrap;

namespace {

// The three views of one NormalPair or FrictionPairs as a PairBlock.
template <typename Pair>
PairBlock MakePairBlock(const Pair& factors, const Pair& both, const Pair& sum,
                        std::vector<int> variables, bool sticking_extras) {
  PairBlock block;
  const int inputs = factors.input_size();
  block.factors = Wrap("contact_factors", inputs, factors.output_size(),
                       factors, factors.NonlinearInputs());
  block.factors_and_products =
      Wrap("complementarity", inputs, both.output_size(), both,
           both.NonlinearInputs());
  block.product_sum =
      Wrap("complementarity_penalty", inputs, 1, sum, sum.NonlinearInputs());
  block.variables = std::move(variables);
  block.pairs = factors.pair_count();
  block.sticking_extras = sticking_extras;
  return block;
}

}  // namespace

void Transcription::AddContacts() {
  const MultibodyModel* mb = model_->multibody();
  if (mb == nullptr || enabled_.empty()) return;
  const int n = mb->dof();
  const int ne = static_cast<int>(enabled_.size());
  const ContactOptions& opt = options_.contact;
  strategy_variables_ = strategy_->AddSharedVariables(opt, &nlp_);
  // Points with a state, in time order, for the gap shift.
  std::vector<int> state_points;
  for (size_t p = 0; p < points_.size(); ++p) {
    if (points_[p].x >= 0) state_points.push_back(static_cast<int>(p));
  }
  // Schedule column of each enabled contact (scheduled strategy only; the
  // options were checked to list every one).
  const ContactSchedule& schedule = opt.schedule;
  const std::vector<int> schedule_column = ScheduleColumns();
  std::vector<bool> gap_covered(points_.size(), false);
  for (size_t k = 0; k < state_points.size(); ++k) {
    const int p = state_points[k];
    const PointLayout& pt = points_[p];
    if (pt.contact < 0) continue;
    const bool shifted = opt.gap_shift && k + 1 < state_points.size();
    const int gap_point = shifted ? state_points[k + 1] : p;
    gap_covered[gap_point] = true;
    std::set<int> sticking_bodies;  // bodies with a v_t = 0 row here
    for (int e = 0; e < ne; ++e) {
      const int c = enabled_[e];
      const std::vector<int>& chain =
          mb->chain_coordinates(mb->contacts()[c].body);
      auto chain_vars = [&](int first) {
        std::vector<int> v;
        for (int i : chain) v.push_back(first + i);
        return v;
      };
      std::optional<PointContactMode> mode;
      std::string mode_key;  // row keys of scheduled rows carry the mode
      if (schedule_column[e] >= 0) {
        mode =
            ModeAtFraction(schedule, schedule_column[e], pt.fraction, pt.side);
        if (mode->velocity_rows &&
            mode->state_mode == ScheduledMode::kSticking) {
          mode->tangent_implied =
              !sticking_bodies.insert(mb->contacts()[c].body).second;
        }
        mode_key = std::string(".") + ScheduledModeKey(mode->mode);
      }
      // Normal pair: phi(q') _|_ lambda_perp.
      std::vector<int> normal_vars = chain_vars(points_[gap_point].x);
      normal_vars.push_back(pt.contact + e);
      PairBlock normal_block = MakePairBlock(
          NormalPair(mb, c, PairOutput::kFactors),
          NormalPair(mb, c, PairOutput::kFactorsAndProducts),
          NormalPair(mb, c, PairOutput::kProductSum), normal_vars, false);
      normal_block.normal = true;
      normal_block.mode = mode;
      const PairRows normal = strategy_->AddPairBlock(opt, strategy_variables_,
                                                      normal_block, &nlp_);
      // Scheduled rows: the block's size joins the key, since one mode's
      // blocks differ in size between a boundary's copies (a track holds
      // one width).
      auto rows_key = [&](int count) {
        return mode.has_value() ? mode_key + "." + std::to_string(count)
                                : std::string();
      };
      TagRows(normal.first_row, normal.count,
              "normal." + std::to_string(c) + rows_key(normal.count),
              pt.fraction, PointScale(pt));
      contact_blocks_.push_back({normal_vars, c, true});
      // Friction pairs at (q, v).
      std::vector<int> friction_vars = chain_vars(pt.x);
      Append(&friction_vars, chain_vars(pt.x + n));
      const int per_contact = opt.slip ? 4 : 2;
      for (int j = 0; j < per_contact; ++j) {
        friction_vars.push_back(pt.contact + j * ne + e);
      }
      PairBlock friction_block = MakePairBlock(
          FrictionPairs(mb, c, opt.slip, PairOutput::kFactors),
          FrictionPairs(mb, c, opt.slip, PairOutput::kFactorsAndProducts),
          FrictionPairs(mb, c, opt.slip, PairOutput::kProductSum),
          friction_vars, !opt.slip);
      friction_block.mode = mode;
      if (mode.has_value() && mode->touchdown) {
        const NormalVelocity rate(mb, c);
        friction_block.normal_velocity = Wrap("touchdown", rate.input_size(), 1,
                                              rate, rate.NonlinearInputs());
      }
      PairRows friction = strategy_->AddPairBlock(opt, strategy_variables_,
                                                  friction_block, &nlp_);
      if (friction.touchdown_rows > 0) {
        // The touchdown rows follow the factor rows.
        friction.count -= friction.touchdown_rows;
        TagRows(friction.first_row + friction.count, friction.touchdown_rows,
                "touchdown." + std::to_string(c), pt.fraction, PointScale(pt));
      }
      TagRows(friction.first_row, friction.count,
              "friction." + std::to_string(c) + rows_key(friction.count),
              pt.fraction, PointScale(pt));
      contact_blocks_.push_back({friction_vars, c, false});
    }
  }
  // phi(q) >= 0 wherever no complementarity block covers the gap.
  for (int p : state_points) {
    if (gap_covered[p]) continue;
    const int row =
        nlp_.AddConstraint(Wrap("gap", n, ne, GapFunction(mb, enabled_)),
                           Range(points_[p].x, n), Eigen::VectorXd::Zero(ne),
                           Eigen::VectorXd::Constant(ne, kInfinity), "gap");
    TagRows(row, ne, "gap", points_[p].fraction, PointScale(points_[p]));
  }
}

void Transcription::ProjectContacts(Eigen::VectorXd* z,
                                    double tolerance) const {
  const MultibodyModel* mb = model_->multibody();
  const ContactOptions& opt = options_.contact;
  const double eps = strategy_->RepairRelaxation(opt);
  if (mb == nullptr || enabled_.empty() || !opt.slip || !(eps > 0.0)) {
    return;
  }
  const double mu = mb->friction();
  const int ne = static_cast<int>(enabled_.size());
  std::vector<int> state_points;
  for (size_t p = 0; p < points_.size(); ++p) {
    if (points_[p].x >= 0) state_points.push_back(static_cast<int>(p));
  }
  for (size_t k = 0; k < state_points.size(); ++k) {
    const PointLayout& pt = points_[state_points[k]];
    if (pt.contact < 0) continue;
    // The gap point as in AddContacts (gap shift: the next state point).
    const bool shifted = opt.gap_shift && k + 1 < state_points.size();
    const PointLayout& gap_point = shifted ? points_[state_points[k + 1]] : pt;
    const Eigen::VectorXd phi = Gap<double>(*mb, z->segment(gap_point.x, nq_));
    const Eigen::VectorXd slip = SlipVelocity<double>(
        *mb, z->segment(pt.x, nq_), z->segment(pt.x + nq_, nq_));
    for (int e = 0; e < ne; ++e) {
      const int c = enabled_[e];
      double& normal = (*z)[pt.contact + e];
      double& plus = (*z)[pt.contact + ne + e];
      double& minus = (*z)[pt.contact + 2 * ne + e];
      double& gamma = (*z)[pt.contact + 3 * ne + e];
      const double vt = slip[c];
      if (phi[c] > 0.0 && phi[c] * normal > eps + tolerance) {
        normal = 0.5 * eps / phi[c];
      }
      gamma = std::max(gamma, std::abs(vt));
      if ((gamma + vt) * plus > eps + tolerance) {
        plus = 0.5 * eps / (gamma + vt);
      }
      if ((gamma - vt) * minus > eps + tolerance) {
        minus = 0.5 * eps / (gamma - vt);
      }
      const double cone = mu * normal;
      if (plus + minus > cone + tolerance) {
        const double shrink = cone / (plus + minus);
        plus *= shrink;
        minus *= shrink;
      }
      if (gamma * (cone - plus - minus) > eps + tolerance) {
        // Slipping: the force against the slip at the Coulomb limit.
        double& against = vt > 0.0 ? minus : plus;
        const double other = vt > 0.0 ? plus : minus;
        against = std::max(0.0, cone - other - 0.5 * eps / gamma);
      }
    }
  }
  *z = z->cwiseMax(nlp_.variable_lower()).cwiseMin(nlp_.variable_upper());
}

Transcription::ComplementarityReport Transcription::Complementarity(
    const Eigen::VectorXd& z) const {
  ComplementarityReport report;
  if (strategy_variables_.slack >= 0) {
    report.slack = z[strategy_variables_.slack];
  }
  for (const SparseNlp::Block& term : nlp_.objective_terms()) {
    if (term.group != kComplementarityObjectiveGroup) continue;
    Eigen::VectorXd local(term.variables.size());
    for (size_t i = 0; i < term.variables.size(); ++i) {
      local[i] = z[term.variables[i]];
    }
    double value = 0.0;
    term.function->Evaluate(local.data(), &value);
    report.objective_term += term.weight * value;
  }
  const MultibodyModel* mb = model_->multibody();
  if (mb == nullptr) return report;
  const bool slip = options_.contact.slip;
  for (const ContactBlock& block : contact_blocks_) {
    Eigen::VectorXd zl(block.vars.size());
    for (size_t i = 0; i < block.vars.size(); ++i) zl[i] = z[block.vars[i]];
    Eigen::VectorXd out(3);
    if (block.normal) {
      NormalPair(mb, block.contact, PairOutput::kProducts)(zl.data(),
                                                           out.data());
      const double scaled = std::abs(out[0]);
      report.max_scaled = std::max(report.max_scaled, scaled);
      report.normal = std::max(report.normal, scaled * force_scale_);
      continue;
    }
    // Friction: the products (slip) or the sticking product (no slip).
    const FrictionPairs pairs(
        mb, block.contact, slip,
        slip ? PairOutput::kProducts : PairOutput::kFactors);
    pairs(zl.data(), out.data());
    for (int i = slip ? 0 : 2; i < 3; ++i) {
      const double scaled = std::abs(out[i]);
      report.max_scaled = std::max(report.max_scaled, scaled);
      report.friction = std::max(report.friction, scaled * force_scale_);
    }
  }
  return report;
}

}  // namespace workbench
