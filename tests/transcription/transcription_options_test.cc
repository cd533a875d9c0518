// TranscriptionOptions::IsValid checks every option up front and names the
// key; Transcription's constructor reports the same problem as an
// InputError.

#include "workbench/transcription/transcription_options.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "workbench/common/input_error.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_file.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

struct Case {
  const char* name;
  std::function<void(TranscriptionOptions*)> change;
  const char* key;  // expected at the start of `why`
};

class TranscriptionOptionsTest : public ::testing::TestWithParam<Case> {};

std::shared_ptr<const DynamicsModel> Walker() {
  return std::make_shared<const MultibodyDynamics>(LoadModel("walker"));
}

TEST(TranscriptionOptionsDefaultsTest, AreValidForTheWalker) {
  std::string why = "untouched";
  EXPECT_TRUE(TranscriptionOptions().IsValid(*Walker(), &why));
  EXPECT_EQ(why, "untouched");
}

TEST_P(TranscriptionOptionsTest, NamesTheKey) {
  const auto model = Walker();
  TranscriptionOptions options;
  GetParam().change(&options);
  std::string why;
  EXPECT_FALSE(options.IsValid(*model, &why));
  EXPECT_EQ(why.rfind(std::string(GetParam().key) + ": ", 0), 0u) << why;
  try {
    const Transcription transcription(model, options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().key), std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Problems, TranscriptionOptionsTest,
    ::testing::Values(
        Case{"scheme", [](TranscriptionOptions* o) { o->scheme = "euler"; },
             "scheme"},
        Case{"strategy",
             [](TranscriptionOptions* o) { o->contact.strategy = "lcp"; },
             "contact.strategy"},
        Case{"tolerance",
             [](TranscriptionOptions* o) {
               o->contact.complementarity_tolerance = 0.0;
             },
             "contact.tolerance"},
        Case{"duration", [](TranscriptionOptions* o) { o->duration = -1.0; },
             "duration"},
        Case{"knots", [](TranscriptionOptions* o) { o->knots = 1; }, "knots"},
        Case{"mesh",
             [](TranscriptionOptions* o) {
               o->mesh = {0.0, 0.6, 0.5, 1.0};
             },
             "mesh"},
        Case{"degrees",
             [](TranscriptionOptions* o) {
               o->scheme = "radau";
               o->knots = 3;
               o->degrees = {2};
             },
             "degrees"},
        Case{"box",
             [](TranscriptionOptions* o) {
               o->initial_lower = Eigen::VectorXd::Zero(3);
             },
             "initial.lower"},
        Case{"disabled",
             [](TranscriptionOptions* o) { o->contact.disabled = {"tail"}; },
             "contact.disabled"},
        Case{"push",
             [](TranscriptionOptions* o) {
               o->perturbations = {Perturbation{"wing", {}, {}, 0.0, 0.1}};
             },
             "perturbation.body"},
        Case{"weights",
             [](TranscriptionOptions* o) {
               o->objective.contact_weights = {1.0, 2.0};
             },
             "objective.contact_weights"}),
    [](const ::testing::TestParamInfo<Case>& entry) {
      return std::string(entry.param.name);
    });

}  // namespace
}  // namespace workbench
