#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "workbench/transcription/block_terms.h"
#include "workbench/transcription/transcription.h"

namespace workbench {

void Transcription::TagRows(int first_row, int count, std::string key,
                            double fraction, double scale) {
  if (count == 0) return;  // a block without rows (a scheduled flight)
  row_tags_.push_back({first_row, count, std::move(key), fraction, scale});
}

Eigen::VectorXd Transcription::RowExcess(const Eigen::VectorXd& z,
                                         const char* caller) const {
  if (z.size() != nlp_.num_variables()) {
    throw std::invalid_argument(std::string("Transcription::") + caller +
                                ": a vector of another NLP");
  }
  Eigen::VectorXd g(nlp_.num_constraints());
  nlp_.Constraints(z.data(), g.data());
  return (nlp_.constraint_lower() - g).cwiseMax(g - nlp_.constraint_upper());
}

double Transcription::ContactRowViolation(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd excess = RowExcess(z, "ContactRowViolation");
  double largest = 0.0;
  for (const RowTag& tag : row_tags_) {
    const std::string& key = tag.key;
    if (key.rfind("normal.", 0) == 0 || key.rfind("friction.", 0) == 0 ||
        key.rfind("touchdown.", 0) == 0) {
      largest = std::max(largest,
                         excess.segment(tag.first_row, tag.count).maxCoeff());
    }
  }
  return largest;
}

Transcription::RowViolation Transcription::LargestRowViolation(
    const Eigen::VectorXd& z) const {
  const Eigen::VectorXd excess = RowExcess(z, "LargestRowViolation");
  int worst = -1;
  for (int j = 0; j < excess.size(); ++j) {
    if (excess[j] > (worst < 0 ? 0.0 : excess[worst])) worst = j;
  }
  if (worst < 0) return {};
  RowViolation violation = DescribeRow(z, worst);
  violation.amount = excess[worst];
  return violation;
}

Transcription::RowViolation Transcription::DescribeRow(const Eigen::VectorXd& z,
                                                       int row) const {
  if (row < 0 || row >= nlp_.num_constraints()) {
    throw std::invalid_argument("Transcription::DescribeRow: no row " +
                                std::to_string(row));
  }
  RowViolation where;
  where.row = row;
  where.key = "untagged";
  for (const RowTag& tag : row_tags_) {
    if (row >= tag.first_row && row < tag.first_row + tag.count) {
      where.key = tag.key;
      where.offset = row - tag.first_row;
      where.time = TimeAt(z, tag.fraction);
      break;
    }
  }
  return where;
}

std::vector<Transcription::RowViolation> Transcription::SlackHoldingRows(
    const Eigen::VectorXd& z, const Eigen::VectorXd& y, int count) const {
  RowExcess(z, "SlackHoldingRows");  // checks z's size
  if (y.size() != nlp_.num_constraints()) {
    throw std::invalid_argument(
        "Transcription::SlackHoldingRows: multipliers of another NLP");
  }
  const int slack = strategy_variables().slack;
  if (slack < 0) return {};
  std::vector<double> values(nlp_.jacobian_rows().size());
  nlp_.JacobianValues(z.data(), values.data());
  std::map<int, double> pull_of_row;  // -y_j dc_j/ds
  for (size_t e = 0; e < values.size(); ++e) {
    if (nlp_.jacobian_cols()[e] != slack) continue;
    const int row = nlp_.jacobian_rows()[e];
    pull_of_row[row] -= y[row] * values[e];
  }
  std::vector<std::pair<double, int>> pulls;
  double total = 0.0;
  for (const auto& [row, pull] : pull_of_row) {
    total += pull;
    if (pull > 0.0) pulls.push_back({pull, row});
  }
  if (!(total > 0.0)) return {};
  auto larger = [](const std::pair<double, int>& a,
                   const std::pair<double, int>& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  };
  const size_t kept =
      std::min(pulls.size(), static_cast<size_t>(std::max(count, 0)));
  std::partial_sort(pulls.begin(), pulls.begin() + kept, pulls.end(), larger);
  std::vector<RowViolation> rows;
  for (size_t i = 0; i < kept; ++i) {
    RowViolation row = DescribeRow(z, pulls[i].second);
    row.amount = pulls[i].first / total;
    rows.push_back(std::move(row));
  }
  return rows;
}

double Transcription::PointScale(const PointLayout& point) const {
  if (point.quadrature > 0.0) return point.quadrature;
  // A point outside the quadrature (knot 0 of backward Euler / Radau) would
  // leave its u and lambda undetermined: a vanishing weight fixes them
  // without changing the optimum measurably.
  return 1e-6 / static_cast<double>(degrees_.size());
}

// Variables of point `index` by component block: x, u, contact and a, the
// first and last points apart (their bounds are the initial and final
// boxes). (key, (first variable, count)) per block.
std::vector<std::pair<std::string, std::pair<int, int>>>
Transcription::VariableBlocks(size_t index) const {
  const PointLayout& p = points_[index];
  const std::string where = index == 0                    ? "first."
                            : index + 1 == points_.size() ? "last."
                                                          : "";
  std::vector<std::pair<std::string, std::pair<int, int>>> blocks;
  if (p.x >= 0) blocks.push_back({where + "x", {p.x, nx_}});
  if (nu_ > 0) blocks.push_back({where + "u", {p.u, nu_}});
  if (p.contact >= 0) {
    blocks.push_back({where + "contact", {p.contact, contact_width_}});
  }
  if (p.a >= 0) blocks.push_back({where + "a", {p.a, na_}});
  return blocks;
}

std::vector<std::pair<std::string, std::vector<int>>>
Transcription::SingleVariables() const {
  std::vector<std::pair<std::string, std::vector<int>>> groups;
  if (duration_var_ >= 0) groups.push_back({"duration", {duration_var_}});
  if (strategy_variables_.slack >= 0) {
    groups.push_back({"slack", {strategy_variables_.slack}});
  }
  if (!phase_vars_.empty()) groups.push_back({"phases", phase_vars_});
  return groups;
}

MultiplierTracks Transcription::ExportMultipliers(
    const Multipliers& duals) const {
  const int n = nlp_.num_variables();
  if (duals.z_lower.size() != n || duals.z_upper.size() != n ||
      duals.constraints.size() != nlp_.num_constraints()) {
    throw std::invalid_argument(
        "Transcription::ExportMultipliers: multipliers of another NLP");
  }
  MultiplierTracks tracks;
  for (size_t i = 0; i < points_.size(); ++i) {
    const PointLayout& p = points_[i];
    const double scale = PointScale(p);
    for (const auto& [key, block] : VariableBlocks(i)) {
      const auto& [first, count] = block;
      Eigen::VectorXd density(2 * count);
      density << duals.z_lower.segment(first, count),
          duals.z_upper.segment(first, count);
      tracks.Add(key, p.fraction, density / scale);
    }
  }
  for (const auto& [key, variables] : SingleVariables()) {
    Eigen::VectorXd bounds(2 * variables.size());
    for (size_t k = 0; k < variables.size(); ++k) {
      bounds[2 * k] = duals.z_lower[variables[k]];
      bounds[2 * k + 1] = duals.z_upper[variables[k]];
    }
    tracks.Add(key, 0.0, bounds);
  }
  for (const RowTag& tag : row_tags_) {
    tracks.Add("row." + tag.key, tag.fraction,
               duals.constraints.segment(tag.first_row, tag.count) / tag.scale);
  }
  tracks.Sort();
  return tracks;
}

Transcription::Multipliers Transcription::ImportMultipliers(
    const MultiplierTracks& tracks) const {
  const int n = nlp_.num_variables();
  Multipliers out{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n),
                  Eigen::VectorXd::Zero(nlp_.num_constraints())};
  for (size_t i = 0; i < points_.size(); ++i) {
    const PointLayout& p = points_[i];
    const double scale = PointScale(p);
    for (const auto& [key, block] : VariableBlocks(i)) {
      const auto& [first, count] = block;
      const Eigen::VectorXd z = scale * tracks.At(key, p.fraction, 2 * count);
      out.z_lower.segment(first, count) = z.head(count);
      out.z_upper.segment(first, count) = z.tail(count);
    }
  }
  for (const auto& [key, variables] : SingleVariables()) {
    const int count = static_cast<int>(variables.size());
    const Eigen::VectorXd z = tracks.At(key, 0.0, 2 * count);
    for (int k = 0; k < count; ++k) {
      out.z_lower[variables[k]] = z[2 * k];
      out.z_upper[variables[k]] = z[2 * k + 1];
    }
  }
  for (const RowTag& tag : row_tags_) {
    out.constraints.segment(tag.first_row, tag.count) =
        tag.scale * tracks.At("row." + tag.key, tag.fraction, tag.count);
  }
  return out;
}

Transcription::Multipliers Transcription::TransferMultipliers(
    const Transcription& from, const Multipliers& duals) const {
  return ImportMultipliers(from.ExportMultipliers(duals));
}

}  // namespace workbench
