// The refinement strategies on hand-made meshes and errors: Betts' piece
// count (B1-B4 of meshrefine/refinement_strategy.h), the ph rule (P1-P3),
// uniform doubling, the hp scheme change, merging and the registry. The
// references are the formulas evaluated by hand in each test's comment.

#include "workbench/meshrefine/refinement_strategy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/task/task.h"

namespace workbench::meshrefine {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RefinableMesh Mesh(const std::string& scheme, std::vector<double> fractions,
                   std::vector<int> degrees) {
  RefinableMesh mesh;
  mesh.mesh.scheme = scheme;
  mesh.mesh.fractions = std::move(fractions);
  mesh.mesh.degrees = std::move(degrees);
  return mesh;
}

// Knot fractions equal to round-off (they are computed as f0 + h j / n).
void ExpectFractions(const std::vector<double>& actual,
                     const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], 1e-15) << "knot " << i;
  }
  EXPECT_EQ(actual.front(), 0.0);
  EXPECT_EQ(actual.back(), 1.0);
}

StrategySettings Settings(double tol) {
  StrategySettings settings;
  settings.tol = tol;
  return settings;
}

TEST(RefinementStrategyTest, ErrorExponents) {
  // q = collocated points + 1 (the slopes of convergence_order_test).
  EXPECT_EQ(SegmentErrorExponent(*FindScheme("backward_euler"), 1), 2);
  EXPECT_EQ(SegmentErrorExponent(*FindScheme("trapezoidal"), 1), 3);
  EXPECT_EQ(SegmentErrorExponent(*FindScheme("trapezoidal_2nd"), 1), 3);
  EXPECT_EQ(SegmentErrorExponent(*FindScheme("hermite_simpson"), 1), 4);
  EXPECT_EQ(SegmentErrorExponent(*FindScheme("hermite_simpson_compressed"), 1),
            4);
  EXPECT_EQ(SegmentErrorExponent(*FindScheme("hermite_simpson_2nd"), 1), 4);
  for (int d = 1; d <= 9; ++d) {
    EXPECT_EQ(SegmentErrorExponent(*FindScheme("radau"), d), d + 1);
  }
}

TEST(RefinementStrategyTest, BettsPiecesIsTheSmallestSufficientCount) {
  // (2e-3 / (0.5 * 1e-6))^(1/3) = 4000^(1/3) = 15.87 -> 16 pieces.
  EXPECT_EQ(BettsPieces(2e-3, 1e-6, 3.0, 0.5, 100), 16);
  EXPECT_EQ(BettsPieces(2e-3, 1e-6, 3.0, 0.5, 6), 6);  // Betts' cap
  // (2e-6 / 5e-7)^(1/5) = 1.32 -> at least 2 above tolerance.
  EXPECT_EQ(BettsPieces(2e-6, 1e-6, 5.0, 0.5, 6), 2);
  EXPECT_EQ(BettsPieces(1e-6, 1e-6, 3.0, 0.5, 6), 1);  // at tolerance
  EXPECT_EQ(BettsPieces(kNaN, 1e-6, 3.0, 0.5, 6), 1);  // not above
  EXPECT_EQ(
      BettsPieces(std::numeric_limits<double>::infinity(), 1e-6, 3.0, 0.5, 6),
      6);
  // Minimal: n meets B1 <= safety tol, n - 1 does not (uncapped).
  for (double error : {3e-6, 1e-5, 7.7e-5, 1e-3, 0.2}) {
    for (double q : {2.0, 3.0, 4.0, 5.0}) {
      const int n = BettsPieces(error, 1e-6, q, 0.5, 1000000);
      SCOPED_TRACE(std::to_string(error) + " q " + std::to_string(q));
      EXPECT_LE(error * std::pow(n, -q), 0.5e-6 * (1 + 1e-12));
      if (n > 2) {
        EXPECT_GT(error * std::pow(n - 1, -q), 0.5e-6);
      }
    }
  }
}

TEST(RefinementStrategyTest, ObservedExponentIsClampedToTheNominal) {
  // 8e-3 -> 1e-3 over 2 pieces: log 8 / log 2 = 3.
  EXPECT_NEAR(ObservedErrorExponent(8e-3, 1e-3, 2, 5.0), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(ObservedErrorExponent(8e-3, 1e-6, 2, 5.0), 5.0);  // > q
  EXPECT_DOUBLE_EQ(ObservedErrorExponent(1e-3, 2e-3, 2, 5.0), 1.0);  // grew
  EXPECT_DOUBLE_EQ(ObservedErrorExponent(kNaN, 1e-3, 2, 4.0), 4.0);
  EXPECT_DOUBLE_EQ(ObservedErrorExponent(1e-2, 1e-3, 1, 4.0), 4.0);
  EXPECT_DOUBLE_EQ(ObservedErrorExponent(1e-2, 0.0, 3, 4.0), 4.0);
}

TEST(RefinementStrategyTest, PhRule) {
  // P = ceil(log(100) / log 3) = ceil(4.19) = 5: degree 3 -> 8 <= 9.
  PhDecision d = PhRefineSegment(1e-4, 1e-6, 3, 3, 9);
  EXPECT_EQ(d.degree, 8);
  EXPECT_EQ(d.pieces, 1);
  // P = ceil(log(1e4) / log 3) = 9: 3 + 9 > 9, B = ceil(12 / 3) = 4.
  d = PhRefineSegment(1e-2, 1e-6, 3, 3, 9);
  EXPECT_EQ(d.degree, 3);
  EXPECT_EQ(d.pieces, 4);
  // N = 1 uses log 2: P = ceil(log(10) / log 2) = 4 -> degree 5.
  d = PhRefineSegment(1e-5, 1e-6, 1, 1, 9);
  EXPECT_EQ(d.degree, 5);
  // B is at least 2: P = 1 from degree 9, ceil(10 / 9) = 2.
  d = PhRefineSegment(2e-6, 1e-6, 9, 9, 9);
  EXPECT_EQ(d.degree, 9);
  EXPECT_EQ(d.pieces, 2);
  d = PhRefineSegment(1e-7, 1e-6, 4, 3, 9);  // below tolerance
  EXPECT_EQ(d.degree, 4);
  EXPECT_EQ(d.pieces, 1);
  // P3: 3 -> 8 predicted 5 log 3 = 5.49 decades (e); a fall from 1e-2 to
  // 1e-3 is log 10 = 2.30 < 2.75: did not pay; to 1e-4 (4.61) it did.
  EXPECT_TRUE(RaiseDidNotPay(1e-2, 1e-3, 3, 8));
  EXPECT_FALSE(RaiseDidNotPay(1e-2, 1e-4, 3, 8));
  EXPECT_FALSE(RaiseDidNotPay(1e-2, 1e-3, 0, 8));
}

TEST(RefinementStrategyTest, RegistryBuildsEveryName) {
  for (const std::string& name : RefinementStrategyNames()) {
    const auto strategy = FindRefinementStrategy(name);
    ASSERT_NE(strategy, nullptr) << name;
    EXPECT_EQ(strategy->name(), name);
  }
  EXPECT_EQ(FindRefinementStrategy("ph"), nullptr);
}

TEST(RefinementStrategyTest, UniformHalvesEverySegmentOfAMixedMesh) {
  const RefinableMesh mesh = Mesh("radau", {0.0, 0.2, 0.5, 1.0}, {2, 5, 3});
  const RefinementPlan plan = FindRefinementStrategy("uniform")->Refine(
      mesh, {1e-9, 1.0, 1e-9}, Settings(1e-3));
  EXPECT_EQ(plan.next.mesh.scheme, "radau");
  ExpectFractions(plan.next.mesh.fractions,
                  {0.0, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0});
  EXPECT_EQ(plan.next.mesh.degrees, (std::vector<int>{2, 2, 5, 5, 3, 3}));
  EXPECT_EQ(plan.segments_split, 3);
  EXPECT_EQ(plan.segments_added, 3);
  ASSERT_EQ(plan.next.origins.size(), 6u);
  EXPECT_EQ(plan.next.origins[2].pieces, 2);
  EXPECT_DOUBLE_EQ(plan.next.origins[2].parent_error, 1.0);
}

TEST(RefinementStrategyTest, HSplitsOnlySegmentsAboveTolerance) {
  const RefinableMesh mesh =
      Mesh("trapezoidal", {0.0, 0.25, 0.5, 0.75, 1.0}, {1, 1, 1, 1});
  // Segment 1: (4e-5 / 5e-7)^(1/3) = 4.31 -> 5 pieces; segment 3:
  // (2e-6 / 5e-7)^(1/3) = 1.59 -> 2.
  const RefinementPlan plan = FindRefinementStrategy("h")->Refine(
      mesh, {1e-7, 4e-5, 9e-7, 2e-6}, Settings(1e-6));
  EXPECT_EQ(plan.next.mesh.scheme, "trapezoidal");
  ExpectFractions(plan.next.mesh.fractions,
                  {0.0, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.75, 0.875, 1.0});
  EXPECT_EQ(plan.segments_split, 2);
  EXPECT_EQ(plan.segments_added, 5);
  EXPECT_EQ(plan.Describe(), "split 2 into 7, raised 0, merged 0");
  // Second pass on segment 2 (one of the five): its error fell from 4e-5
  // to 5e-6, log 8 / log 5 = 1.29 observed instead of 3, so
  // (5e-6 / 5e-7)^(1/1.292) = 5.95 -> 6 pieces (5 with the nominal 3: 2.15
  // -> 3).
  std::vector<double> errors(plan.next.segments(), 1e-8);
  errors[2] = 5e-6;
  const RefinementPlan second =
      FindRefinementStrategy("h")->Refine(plan.next, errors, Settings(1e-6));
  EXPECT_EQ(second.segments_split, 1);
  EXPECT_EQ(second.segments_added, 5);
}

TEST(RefinementStrategyTest, HUnderAKnotBudgetSplitsTheLargestPredictedFirst) {
  const RefinableMesh mesh =
      Mesh("trapezoidal", {0.0, 0.25, 0.5, 0.75, 1.0}, {1, 1, 1, 1});
  const std::vector<double> errors = {1e-7, 4e-5, 9e-7, 2e-6};
  // B3 wants segment 1 in 5 pieces and segment 3 in 2 (the test above):
  // 5 new knots. B4 with 3: e n^-3 at the current pieces n; point 1 to
  // segment 1 (4e-5 > 2e-6, then 5e-6), point 2 to segment 1 (5e-6 >
  // 2e-6, then 4e-5 / 27 = 1.48e-6), point 3 to segment 3 (2e-6 > 1.48e-6).
  StrategySettings settings = Settings(1e-6);
  settings.max_new_knots = 3;
  const RefinementPlan plan =
      FindRefinementStrategy("h")->Refine(mesh, errors, settings);
  ExpectFractions(
      plan.next.mesh.fractions,
      {0.0, 0.25, 0.25 + 0.25 / 3, 0.25 + 0.5 / 3, 0.5, 0.75, 0.875, 1.0});
  EXPECT_EQ(plan.segments_split, 2);
  EXPECT_EQ(plan.segments_added, 3);
  // Point 4 to segment 1 (1.48e-6; segment 3 is at its B3 count of 2).
  settings.max_new_knots = 4;
  EXPECT_EQ(FindRefinementStrategy("h")
                ->Refine(mesh, errors, settings)
                .segments_added,
            4);
  // A budget B3 stays within changes nothing.
  settings.max_new_knots = 5;
  const RefinementPlan within =
      FindRefinementStrategy("h")->Refine(mesh, errors, settings);
  ExpectFractions(within.next.mesh.fractions,
                  {0.0, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.75, 0.875, 1.0});
}

TEST(RefinementStrategyTest, HpOnRadauRaisesNearAndSplitsFar) {
  const RefinableMesh mesh = Mesh("radau", {0.0, 0.5, 0.75, 1.0}, {3, 3, 3});
  StrategySettings settings = Settings(1e-6);
  settings.min_degree = 3;
  settings.max_degree = 9;
  // Segment 0: P = 5 -> degree 8; segment 1 below tolerance; segment 2:
  // P = 9 -> 4 pieces of degree 3.
  const RefinementPlan plan =
      FindRefinementStrategy("hp")->Refine(mesh, {1e-4, 1e-8, 1e-2}, settings);
  EXPECT_EQ(plan.next.mesh.degrees, (std::vector<int>{8, 3, 3, 3, 3, 3}));
  ExpectFractions(plan.next.mesh.fractions,
                  {0.0, 0.5, 0.75, 0.8125, 0.875, 0.9375, 1.0});
  EXPECT_EQ(plan.segments_raised, 1);
  EXPECT_EQ(plan.segments_split, 1);
  ASSERT_EQ(plan.next.origins.size(), 6u);
  EXPECT_EQ(plan.next.origins[0].raised_from, 3);
  // P3 on the next pass: the raised segment only went 1e-4 -> 1e-5, less
  // than half of the predicted 5 log 3: it is split (P2 from degree 8,
  // P = ceil(log 10 / log 8) = 2, B = ceil(10 / 3) = 4) instead of raised.
  std::vector<double> errors(plan.next.segments(), 1e-8);
  errors[0] = 1e-5;
  const RefinementPlan second =
      FindRefinementStrategy("hp")->Refine(plan.next, errors, settings);
  EXPECT_EQ(second.segments_raised, 0);
  EXPECT_EQ(second.segments_split, 1);
  EXPECT_EQ(second.next.mesh.degrees[0], 3);
  EXPECT_EQ(second.next.segments(), plan.next.segments() + 3);
}

TEST(RefinementStrategyTest, HpRaisesTheTrapezoidToHermiteSimpson) {
  const RefinableMesh mesh =
      Mesh("trapezoidal", {0.0, 0.25, 0.5, 0.75, 1.0}, {1, 1, 1, 1});
  // Segment 2 is far above (ratio 2e4 > 1e4): also split by B3 with
  // Hermite-Simpson's q = 4, (2e-2 / 5e-7)^(1/4) = 14.1 -> capped at 6.
  const RefinementPlan plan = FindRefinementStrategy("hp")->Refine(
      mesh, {1e-7, 5e-5, 2e-2, 2e-6}, Settings(1e-6));
  EXPECT_EQ(plan.next.mesh.scheme, "hermite_simpson");
  EXPECT_EQ(plan.scheme_change, "trapezoidal -> hermite_simpson");
  EXPECT_EQ(plan.segments_raised, 4);
  EXPECT_EQ(plan.segments_split, 1);
  EXPECT_EQ(plan.next.segments(), 9);
  EXPECT_EQ(plan.next.mesh.degrees, std::vector<int>(9, 1));
  // Below tolerance everywhere: nothing to do, the scheme stays.
  const RefinementPlan none = FindRefinementStrategy("hp")->Refine(
      mesh, {1e-7, 1e-7, 1e-7, 1e-7}, Settings(1e-6));
  EXPECT_EQ(none.next.mesh.scheme, "trapezoidal");
  EXPECT_EQ(none.next.mesh.fractions, mesh.mesh.fractions);
  // Hermite-Simpson has no successor: hp splits as h does.
  const RefinableMesh hs =
      Mesh("hermite_simpson", {0.0, 0.25, 0.5, 0.75, 1.0}, {1, 1, 1, 1});
  const std::vector<double> errors = {1e-7, 5e-5, 2e-2, 2e-6};
  EXPECT_EQ(FindRefinementStrategy("hp")
                ->Refine(hs, errors, Settings(1e-6))
                .next.mesh.fractions,
            FindRefinementStrategy("h")
                ->Refine(hs, errors, Settings(1e-6))
                .next.mesh.fractions);
  EXPECT_EQ(HigherOrderScheme("trapezoidal_2nd"), "hermite_simpson_2nd");
  EXPECT_EQ(HigherOrderScheme("radau"), "");
}

TEST(RefinementStrategyTest, MergesNeighboursFarBelowTolerance) {
  const RefinableMesh mesh =
      Mesh("hermite_simpson", {0.0, 0.25, 0.5, 0.75, 1.0}, {1, 1, 1, 1});
  StrategySettings settings = Settings(1e-6);
  settings.merge = true;
  // Segments 0 and 1: 2^(4-1) (1e-10 + 2e-10) = 2.4e-9 <= 5e-7: merged.
  // Segment 3 is split in two, segment 2 is kept.
  const RefinementPlan plan = FindRefinementStrategy("h")->Refine(
      mesh, {1e-10, 2e-10, 1e-7, 2e-6}, settings);
  ExpectFractions(plan.next.mesh.fractions, {0.0, 0.5, 0.75, 0.875, 1.0});
  EXPECT_EQ(plan.segments_merged, 1);
  EXPECT_EQ(plan.segments_split, 1);
  EXPECT_EQ(plan.segments_added, 0);
  settings.merge = false;
  EXPECT_EQ(FindRefinementStrategy("h")
                ->Refine(mesh, {1e-10, 2e-10, 1e-7, 2e-6}, settings)
                .segments_merged,
            0);
}

TEST(RefinementStrategyTest, RejectsBadInput) {
  const RefinableMesh mesh = Mesh("trapezoidal", {0.0, 0.5, 1.0}, {1, 1});
  EXPECT_THROW(FindRefinementStrategy("h")->Refine(mesh, {1.0}, Settings(1e-3)),
               std::invalid_argument);
  std::string why;
  StrategySettings settings = Settings(0.0);
  EXPECT_FALSE(settings.IsValid(&why));
  EXPECT_NE(why.find("tolerance"), std::string::npos);
  settings = Settings(1e-3);
  settings.safety = 1.5;
  EXPECT_FALSE(settings.IsValid(&why));
  settings = Settings(1e-3);
  settings.max_new_knots = -1;
  EXPECT_FALSE(settings.IsValid(&why));
  EXPECT_NE(why.find("new knots"), std::string::npos) << why;
  EXPECT_TRUE(Settings(1e-3).IsValid(&why));
}

}  // namespace
}  // namespace workbench::meshrefine
