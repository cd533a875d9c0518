// Conformance of every registered contact strategy (contact_strategy.h):
// its registry entry, exact NLP derivatives against central finite
// differences on the walker, and the sliding block (closed form: it
// decelerates at mu g and stops) solved through its default homotopy (the
// scheduled strategy: from a schedule given here).

#include "workbench/contact/contact_strategy.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "tests/support/nlp_derivative_check.h"
#include "tests/support/random_state.h"
#include "tests/support/sliding_block.h"
#include "workbench/common/input_error.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/model/model_file.h"
#include "workbench/task/solve.h"
#include "workbench/transcription/multiplier_tracks.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

class ContactStrategyTest : public ::testing::TestWithParam<std::string> {};

// The scheduled strategies impose a schedule instead of complementarity:
// two phases split at knot fraction 0.5, every contact point cycling
// through the modes so that each mode, each boundary rule and a touchdown
// appear (contact_schedule.h), with free phase durations.
ContactSchedule CyclingSchedule(const MultibodyModel& model) {
  const ScheduledMode modes[] = {
      ScheduledMode::kFlight, ScheduledMode::kSticking,
      ScheduledMode::kSlidingForward, ScheduledMode::kSlidingBackward};
  ContactSchedule schedule;
  schedule.boundaries = {0.0, 0.5, 1.0};
  schedule.modes.resize(2);
  for (int c = 0; c < model.contact_count(); ++c) {
    schedule.contacts.push_back(model.contacts()[c].name);
    schedule.modes[0].push_back(modes[c % 4]);
    schedule.modes[1].push_back(modes[(c + 1 + c / 4) % 4]);
  }
  return schedule;
}

void UseScheduleIfScheduled(const ContactSchedule& schedule,
                            ContactOptions* contact) {
  const ContactStrategy* strategy = FindContactStrategy(contact->strategy);
  if (strategy == nullptr || !strategy->imposes_schedule()) return;
  contact->schedule = schedule;
  contact->gap_shift = false;
}

TEST_P(ContactStrategyTest, IsRegisteredUnderItsName) {
  const ContactStrategy* strategy = FindContactStrategy(GetParam());
  ASSERT_NE(strategy, nullptr);
  EXPECT_EQ(strategy->name(), GetParam());
  // A homotopy value has a meaning exactly when a schedule is offered.
  EXPECT_EQ(strategy->has_homotopy(), !strategy->DefaultHomotopy().empty());
  for (double value : strategy->DefaultHomotopy()) EXPECT_GT(value, 0.0);
}

TEST_P(ContactStrategyTest, DerivativesMatchFiniteDifferences) {
  auto multibody = LoadModel("walker");
  auto model = std::make_shared<const MultibodyDynamics>(multibody);
  TranscriptionOptions options;
  options.scheme = "trapezoidal";
  options.form = DynamicsForm::kImplicit;
  options.knots = 3;
  options.duration = 0.5;
  options.objective.control_weight = 0.5;
  options.objective.force_weight = 0.25;
  options.contact.strategy = GetParam();
  UseScheduleIfScheduled(CyclingSchedule(*multibody), &options.contact);
  const ContactStrategy& strategy = ContactStrategyOf(options.contact);
  if (strategy.has_homotopy()) {
    options.contact.homotopy_value = strategy.DefaultHomotopy().front();
  }
  const Transcription transcription(model, options);
  const SparseNlp& nlp = transcription.nlp();
  std::mt19937 rng(7);
  Eigen::VectorXd x = testing::RandomVector(nlp.num_variables(), 0.5, &rng);
  for (const Transcription::PointLayout& p : transcription.points()) {
    x.segment(p.x, multibody->dof()) =
        testing::RandomConfiguration(*multibody, &rng);
  }
  const Eigen::VectorXd y =
      testing::RandomVector(nlp.num_constraints(), 1.0, &rng);
  const testing::NlpDerivativeErrors errors =
      testing::CheckNlpDerivatives(nlp, x, 0.7, y);
  EXPECT_LE(errors.jacobian, 1e-6);
  EXPECT_LE(errors.gradient, 1e-6);
  EXPECT_LE(errors.hessian, 1e-6);
  // The multipliers survive multipliers.csv (each row key keeps one width,
  // boundary copies and touchdowns included) and import onto this NLP.
  const Transcription::Multipliers duals{
      testing::RandomVector(nlp.num_variables(), 1.0, &rng),
      testing::RandomVector(nlp.num_variables(), 1.0, &rng), y};
  const std::string csv =
      MultiplierTracksCsv(transcription.ExportMultipliers(duals));
  MultiplierTracks read;
  ASSERT_NO_THROW(read = ParseMultiplierTracksCsv(csv, "multipliers.csv"));
  EXPECT_EQ(MultiplierTracksCsv(read), csv);
  EXPECT_EQ(transcription.ImportMultipliers(read).constraints.size(),
            nlp.num_constraints());
}

TEST_P(ContactStrategyTest, SlidingBlockStopsAtMuG) {
  TaskSpec task = testing::SlidingBlockTask(
      "trapezoidal", 16, DynamicsForm::kImplicit, GetParam());
  // Scheduled: sliding, then sticking from knot 6 of 16 (0.24 s, not the
  // stop); the free phase durations move the switch to the stop.
  ContactSchedule slide_then_stick;
  slide_then_stick.boundaries = {0.0, 0.4, 1.0};
  slide_then_stick.contacts = {"bottom"};
  slide_then_stick.modes = {{ScheduledMode::kSlidingForward},
                            {ScheduledMode::kSticking}};
  UseScheduleIfScheduled(slide_then_stick, &task.transcription.contact);
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged) << solution.stages.back().result.status;
  // The closed-form stop, v0 / (mu g) after the start, at x = v0^2 / (2 mu g).
  const double stop_distance =
      testing::kBlockInitialSpeed * testing::kBlockInitialSpeed /
      (2.0 * testing::kBlockFriction * testing::kBlockGravity);
  const TrajectoryPoint& last = solution.trajectory->points().back();
  EXPECT_NEAR(last.x[0], stop_distance, 0.02 * stop_distance);  // m
  EXPECT_NEAR(last.x[3], 0.0, 1e-3);                            // m/s
  EXPECT_LE(solution.transcription->Complementarity(solution.z).max_scaled,
            1e-5);
}

INSTANTIATE_TEST_SUITE_P(
    Registry, ContactStrategyTest, ::testing::ValuesIn(ContactStrategyNames()),
    [](const ::testing::TestParamInfo<std::string>& entry) {
      return entry.param;
    });

TEST(ContactStrategyRegistryTest, UnknownNameNamesTheRegisteredOnes) {
  ContactOptions options;
  options.strategy = "lcp";
  try {
    ContactStrategyOf(options, "task.toml", "contact.strategy");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("task.toml"), std::string::npos) << message;
    EXPECT_NE(message.find("'lcp'"), std::string::npos) << message;
    EXPECT_NE(message.find(ContactStrategyList()), std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace workbench
