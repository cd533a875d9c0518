#include "workbench/nlp/ipopt_ldl_bridge.h"

#include <gtest/gtest.h>

namespace workbench {
namespace {

// The forecast's decisions (ipopt_ldl_bridge.h), on the sequences of
// factorizations Ipopt's inertia correction makes: an iteration's first
// (unshifted) matrix, then shifted retries with growing δ_w until the
// inertia is right.

TEST(InertiaForecasterTest, FactorizesUntilAnUnshiftedMatrixFails) {
  InertiaForecaster forecaster;
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
  forecaster.Record(/*first_of_iteration=*/true, /*wrong_inertia=*/false);
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
  forecaster.Record(true, true);    // the unshifted matrix fails
  forecaster.Record(false, false);  // its first shift is enough
  EXPECT_TRUE(forecaster.AnswerUnfactorized());
}

TEST(InertiaForecasterTest, AFailedFirstShiftCertifiesTheForecast) {
  InertiaForecaster forecaster;
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
  forecaster.Record(true, true);
  EXPECT_TRUE(forecaster.AnswerUnfactorized());
  // The first shifted attempt fails too: the unshifted one would have.
  forecaster.Record(false, true);
  forecaster.Record(false, false);  // a larger shift succeeds
  EXPECT_TRUE(forecaster.AnswerUnfactorized());
  forecaster.Record(false, true);
  EXPECT_TRUE(forecaster.AnswerUnfactorized());
}

TEST(InertiaForecasterTest, AnUncertifiedForecastFactorizesTheNextIteration) {
  InertiaForecaster forecaster;
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
  forecaster.Record(true, true);
  EXPECT_TRUE(forecaster.AnswerUnfactorized());
  // The first shift succeeds: whether the unshifted matrix would have is
  // unknown, so the next iteration's is factorized.
  forecaster.Record(false, false);
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
  forecaster.Record(true, false);
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
}

TEST(InertiaForecasterTest, LaterRetriesDoNotChangeTheCertificate) {
  InertiaForecaster forecaster;
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
  forecaster.Record(true, true);
  EXPECT_TRUE(forecaster.AnswerUnfactorized());
  forecaster.Record(false, false);  // uncertified
  // A refactorization of the same shifted matrix (Ipopt raised the pivot
  // tolerance) says nothing about the unshifted one.
  forecaster.Record(false, true);
  EXPECT_FALSE(forecaster.AnswerUnfactorized());
}

}  // namespace
}  // namespace workbench
