#include "workbench/meshrefine/refinement_strategy.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace workbench::meshrefine {
namespace {

// What happens to one segment of the current mesh.
struct SegmentAction {
  int pieces = 1;
  int degree = 1;
  bool raised = false;  // degree or scheme went up
};

std::shared_ptr<const CollocationScheme> RequireScheme(
    const std::string& name) {
  auto scheme = FindScheme(name);
  if (scheme == nullptr) {
    throw std::invalid_argument("mesh refinement: unknown scheme '" + name +
                                "'");
  }
  return scheme;
}

void CheckSizes(const RefinableMesh& mesh,
                const std::vector<double>& segment_error) {
  const size_t segments = static_cast<size_t>(mesh.segments());
  if (mesh.knots() < 2 || mesh.mesh.degrees.size() != segments ||
      segment_error.size() != segments ||
      (!mesh.origins.empty() && mesh.origins.size() != segments)) {
    throw std::invalid_argument(
        "mesh refinement: expected one degree, error and origin per segment");
  }
}

SegmentOrigin OriginOf(const RefinableMesh& mesh, int k) {
  return mesh.origins.empty() ? SegmentOrigin{} : mesh.origins[k];
}

// The exponent B3 uses on segment k: the nominal q, or B2 where the
// segment was split from a parent on the previous pass.
double EffectiveExponent(const CollocationScheme& scheme,
                         const RefinableMesh& mesh,
                         const std::vector<double>& error, int k) {
  const int nominal = SegmentErrorExponent(scheme, mesh.mesh.degrees[k]);
  const SegmentOrigin origin = OriginOf(mesh, k);
  return ObservedErrorExponent(origin.parent_error, error[k], origin.pieces,
                               nominal);
}

// Builds the next mesh from one action per segment, then merges pairs of
// untouched neighbours far below tolerance when the settings allow it and
// the scheme stays the same.
RefinementPlan Apply(const RefinableMesh& mesh,
                     const std::vector<double>& error,
                     const std::vector<SegmentAction>& actions,
                     const std::string& next_scheme,
                     const StrategySettings& settings) {
  RefinementPlan plan;
  const bool scheme_changed = next_scheme != mesh.mesh.scheme;
  if (scheme_changed) {
    plan.scheme_change = mesh.mesh.scheme + " -> " + next_scheme;
  }
  const auto scheme = RequireScheme(mesh.mesh.scheme);
  TaskMesh& next = plan.next.mesh;
  next.scheme = next_scheme;
  next.fractions.push_back(mesh.mesh.fractions.front());
  const int segments = mesh.segments();
  for (int k = 0; k < segments; ++k) {
    const double f0 = mesh.mesh.fractions[k];
    const double f1 = mesh.mesh.fractions[k + 1];
    const SegmentAction& a = actions[k];
    const bool same_degree = a.degree == mesh.mesh.degrees[k];
    const bool can_merge = settings.merge && !scheme_changed && a.pieces == 1 &&
                           same_degree && k + 1 < segments &&
                           actions[k + 1].pieces == 1 &&
                           actions[k + 1].degree == mesh.mesh.degrees[k + 1] &&
                           mesh.mesh.degrees[k + 1] == a.degree &&
                           error[k] <= settings.merge_ratio * settings.tol &&
                           error[k + 1] <= settings.merge_ratio * settings.tol;
    if (can_merge) {
      const int q = SegmentErrorExponent(*scheme, a.degree);
      const double predicted = std::pow(2.0, q - 1) * (error[k] + error[k + 1]);
      if (predicted <= settings.safety * settings.tol) {
        next.fractions.push_back(mesh.mesh.fractions[k + 2]);
        next.degrees.push_back(a.degree);
        plan.next.origins.push_back({});
        ++plan.segments_merged;
        ++k;
        continue;
      }
    }
    for (int j = 1; j <= a.pieces; ++j) {
      next.fractions.push_back(j == a.pieces ? f1
                                             : f0 + (f1 - f0) * j / a.pieces);
      next.degrees.push_back(a.degree);
      SegmentOrigin origin;
      if (a.pieces > 1 && same_degree && !scheme_changed) {
        origin.parent_error = error[k];
        origin.pieces = a.pieces;
      } else if (a.pieces == 1 && a.raised && !scheme_changed) {
        origin.parent_error = error[k];
        origin.raised_from = mesh.mesh.degrees[k];
      }
      plan.next.origins.push_back(origin);
    }
    if (a.pieces > 1) {
      ++plan.segments_split;
      plan.segments_added += a.pieces - 1;
    }
    if (a.raised) ++plan.segments_raised;
  }
  plan.segments_added -= plan.segments_merged;
  return plan;
}

std::vector<SegmentAction> KeepAll(const RefinableMesh& mesh) {
  std::vector<SegmentAction> actions(mesh.segments());
  for (int k = 0; k < mesh.segments(); ++k) {
    actions[k].degree = mesh.mesh.degrees[k];
  }
  return actions;
}

// Betts' B3 on every segment above tolerance, with `exponent(k)`.
template <typename Exponent>
std::vector<SegmentAction> BettsActions(const RefinableMesh& mesh,
                                        const std::vector<double>& error,
                                        const StrategySettings& settings,
                                        double threshold, Exponent exponent) {
  std::vector<SegmentAction> actions = KeepAll(mesh);
  int added = 0;
  for (int k = 0; k < mesh.segments(); ++k) {
    if (error[k] > threshold) {
      actions[k].pieces = BettsPieces(error[k], settings.tol, exponent(k),
                                      settings.safety, settings.max_pieces);
      added += actions[k].pieces - 1;
    }
  }
  if (settings.max_new_knots > 0 && added > settings.max_new_knots) {
    // B4: the budget's points one at a time, each to the segment of largest
    // predicted error e_k n_k^-q_k, none past its B3 count.
    std::vector<int> wanted(actions.size());
    for (size_t k = 0; k < actions.size(); ++k) {
      wanted[k] = actions[k].pieces;
      actions[k].pieces = 1;
    }
    for (int point = 0; point < settings.max_new_knots; ++point) {
      int best = -1;
      double best_error = 0.0;
      for (int k = 0; k < mesh.segments(); ++k) {
        if (actions[k].pieces >= wanted[k]) continue;
        const double predicted =
            error[k] * std::pow(actions[k].pieces, -exponent(k));
        if (best < 0 || predicted > best_error) {
          best = k;
          best_error = predicted;
        }
      }
      ++actions[best].pieces;
    }
  }
  return actions;
}

class UniformStrategy final : public RefinementStrategy {
 public:
  std::string name() const override { return "uniform"; }
  RefinementPlan Refine(const RefinableMesh& mesh,
                        const std::vector<double>& error,
                        const StrategySettings& settings) const override {
    CheckSizes(mesh, error);
    std::vector<SegmentAction> actions = KeepAll(mesh);
    for (SegmentAction& a : actions) a.pieces = 2;
    StrategySettings no_merge = settings;
    no_merge.merge = false;
    return Apply(mesh, error, actions, mesh.mesh.scheme, no_merge);
  }
};

RefinementPlan RefineH(const RefinableMesh& mesh,
                       const std::vector<double>& error,
                       const StrategySettings& settings) {
  const auto scheme = RequireScheme(mesh.mesh.scheme);
  const std::vector<SegmentAction> actions = BettsActions(
      mesh, error, settings, settings.tol,
      [&](int k) { return EffectiveExponent(*scheme, mesh, error, k); });
  return Apply(mesh, error, actions, mesh.mesh.scheme, settings);
}

class HStrategy final : public RefinementStrategy {
 public:
  std::string name() const override { return "h"; }
  RefinementPlan Refine(const RefinableMesh& mesh,
                        const std::vector<double>& error,
                        const StrategySettings& settings) const override {
    CheckSizes(mesh, error);
    return RefineH(mesh, error, settings);
  }
};

class HpStrategy final : public RefinementStrategy {
 public:
  std::string name() const override { return "hp"; }
  RefinementPlan Refine(const RefinableMesh& mesh,
                        const std::vector<double>& error,
                        const StrategySettings& settings) const override {
    CheckSizes(mesh, error);
    const auto scheme = RequireScheme(mesh.mesh.scheme);
    if (scheme->max_degree() > scheme->min_degree()) {
      return RefineRadau(*scheme, mesh, error, settings);
    }
    const std::string successor = HigherOrderScheme(mesh.mesh.scheme);
    const bool above = std::any_of(error.begin(), error.end(),
                                   [&](double e) { return e > settings.tol; });
    if (successor.empty() || !above) return RefineH(mesh, error, settings);
    // The order raise, on the whole mesh, plus B3 at the successor's
    // exponent where the error is far above tolerance.
    const int q = SegmentErrorExponent(*RequireScheme(successor), 1);
    std::vector<SegmentAction> actions =
        BettsActions(mesh, error, settings, settings.far_ratio * settings.tol,
                     [q](int) { return static_cast<double>(q); });
    for (SegmentAction& a : actions) a.raised = true;
    return Apply(mesh, error, actions, successor, settings);
  }

 private:
  // The ph rule P1-P2 per segment, pieces capped at max_pieces.
  static RefinementPlan RefineRadau(const CollocationScheme& scheme,
                                    const RefinableMesh& mesh,
                                    const std::vector<double>& error,
                                    const StrategySettings& settings) {
    const int max_degree = std::clamp(settings.max_degree, scheme.min_degree(),
                                      scheme.max_degree());
    const int min_degree =
        std::clamp(settings.min_degree, scheme.min_degree(), max_degree);
    std::vector<SegmentAction> actions = KeepAll(mesh);
    for (int k = 0; k < mesh.segments(); ++k) {
      const int degree = mesh.mesh.degrees[k];
      const SegmentOrigin origin = OriginOf(mesh, k);
      // P3: a raise that did not pay is followed by the split branch.
      const bool split_now = origin.raised_from > 0 &&
                             RaiseDidNotPay(origin.parent_error, error[k],
                                            origin.raised_from, degree);
      const PhDecision d =
          PhRefineSegment(error[k], settings.tol, degree, min_degree,
                          split_now ? degree : max_degree);
      actions[k].degree = d.degree;
      actions[k].pieces = std::min(d.pieces, settings.max_pieces);
      actions[k].raised = d.degree > degree;
    }
    return Apply(mesh, error, actions, mesh.mesh.scheme, settings);
  }
};

}  // namespace

bool StrategySettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(tol > 0.0) || !std::isfinite(tol)) {
    return fail("a tolerance > 0 (relative eta)");
  }
  if (!(safety > 0.0 && safety <= 1.0))
    return fail("a safety factor in (0, 1]");
  if (max_pieces < 2) return fail("at most >= 2 pieces per segment");
  if (min_degree < 1 || min_degree > 9 || max_degree < 1 || max_degree > 9) {
    return fail("degrees in 1..9");
  }
  if (!(far_ratio >= 1.0) || !std::isfinite(far_ratio)) {
    return fail("a far ratio >= 1");
  }
  if (!(merge_ratio > 0.0 && merge_ratio < 1.0)) {
    return fail("a merge ratio in (0, 1)");
  }
  if (max_new_knots < 0) return fail("a budget of new knots >= 0");
  return true;
}

std::string RefinementPlan::Describe() const {
  std::string text =
      "split " + std::to_string(segments_split) + " into " +
      std::to_string(segments_split + segments_added + segments_merged) +
      ", raised " + std::to_string(segments_raised) + ", merged " +
      std::to_string(segments_merged);
  if (!scheme_change.empty()) text += ", " + scheme_change;
  return text;
}

std::shared_ptr<const RefinementStrategy> FindRefinementStrategy(
    const std::string& name) {
  if (name == "uniform") return std::make_shared<UniformStrategy>();
  if (name == "h") return std::make_shared<HStrategy>();
  if (name == "hp") return std::make_shared<HpStrategy>();
  return nullptr;
}

int SegmentErrorExponent(const CollocationScheme& scheme, int degree) {
  int collocated = 0;
  for (const CollocationPoint& p : scheme.Points(degree)) {
    collocated += p.collocated ? 1 : 0;
  }
  return collocated + 1;
}

double ObservedErrorExponent(double parent_error, double child_error,
                             int pieces, double nominal) {
  if (pieces < 2 || !(parent_error > 0.0) || !(child_error > 0.0) ||
      !std::isfinite(parent_error) || !std::isfinite(child_error)) {
    return nominal;
  }
  const double observed =
      std::log(parent_error / child_error) / std::log(pieces);
  return std::clamp(observed, 1.0, nominal);
}

int BettsPieces(double error, double tol, double exponent, double safety,
                int max_pieces) {
  if (!(error > tol)) return 1;
  const double n = std::ceil(std::pow(error / (safety * tol), 1.0 / exponent));
  if (!std::isfinite(n)) return max_pieces;
  return std::clamp(static_cast<int>(std::min(n, 1e6)), 2, max_pieces);
}

PhDecision PhRefineSegment(double error, double tol, int degree, int min_degree,
                           int max_degree) {
  if (!(error > tol)) return {degree, 1};
  const double base = std::log(std::max(degree, 2));
  const double ratio = std::isfinite(error) ? error / tol : 1e300;
  const int added = std::max(
      1, static_cast<int>(std::min(std::ceil(std::log(ratio) / base), 1e6)));
  if (degree + added <= max_degree) return {degree + added, 1};
  const int pieces = std::max(
      2, static_cast<int>(
             std::ceil(static_cast<double>(degree + added) / min_degree)));
  return {min_degree, pieces};
}

bool RaiseDidNotPay(double parent_error, double error, int raised_from,
                    int degree) {
  if (raised_from <= 0 || degree <= raised_from || !(parent_error > 0.0) ||
      !(error > 0.0)) {
    return false;
  }
  const double predicted =
      (degree - raised_from) * std::log(std::max(raised_from, 2));
  return std::log(parent_error / error) < 0.5 * predicted;
}

std::string HigherOrderScheme(const std::string& scheme) {
  static const std::map<std::string, std::string> kSuccessor = {
      {"backward_euler", "trapezoidal"},
      {"trapezoidal", "hermite_simpson"},
      {"trapezoidal_2nd", "hermite_simpson_2nd"}};
  const auto it = kSuccessor.find(scheme);
  return it == kSuccessor.end() ? "" : it->second;
}

}  // namespace workbench::meshrefine
