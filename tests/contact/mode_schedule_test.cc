// Contact-mode classification and the mode schedule
// (workbench/contact/mode_schedule.h). References: the rules stated in the
// header applied by hand to synthetic meshes (every expected switch knot
// and phase below is derived in the comment beside it), and for a solved
// result the closed-form stop of the sliding block, t = v0 / (mu g) =
// 0.408 s (tests/support/sliding_block.h), and its own forces and gaps.

#include "workbench/contact/mode_schedule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/sliding_block.h"
#include "workbench/analysis/contact_phases.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/solve.h"

namespace workbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- classification ------------------------------------------------------

TEST(ContactModeTest, ClassifiesByTheStatedThresholds) {
  const ContactModeThresholds th;  // 1 mm, 1 N, 0.01 m/s
  // On the floor, no force, no slip: sticking.
  EXPECT_EQ(ClassifyContactMode(0.0, 0.0, 0.0, th), ContactMode::kSticking);
  // Exactly at the gap threshold still touches.
  EXPECT_EQ(ClassifyContactMode(1e-3, 0.0, 0.0, th), ContactMode::kSticking);
  EXPECT_EQ(ClassifyContactMode(1.1e-3, 0.0, 0.0, th), ContactMode::kFlight);
  // Above the floor but loaded (shifted pairing, eq. 4.3.1g): in contact.
  EXPECT_EQ(ClassifyContactMode(0.02, 683.0, 0.0, th), ContactMode::kSticking);
  EXPECT_EQ(ClassifyContactMode(0.02, 1.0, 0.0, th), ContactMode::kSticking);
  EXPECT_EQ(ClassifyContactMode(0.02, 0.99, 0.0, th), ContactMode::kFlight);
  // Slip decides between sticking and sliding, either sign.
  EXPECT_EQ(ClassifyContactMode(0.0, 50.0, 1.29, th), ContactMode::kSliding);
  EXPECT_EQ(ClassifyContactMode(0.0, 50.0, -0.011, th), ContactMode::kSliding);
  EXPECT_EQ(ClassifyContactMode(0.0, 50.0, 0.01, th), ContactMode::kSticking);
  // Slip in flight does not matter.
  EXPECT_EQ(ClassifyContactMode(0.3, 0.0, 5.0, th), ContactMode::kFlight);
  // NaN: gap and force fail their tests, slip fails the sliding test.
  EXPECT_EQ(ClassifyContactMode(kNaN, kNaN, 0.0, th), ContactMode::kFlight);
  EXPECT_EQ(ClassifyContactMode(kNaN, 10.0, 0.0, th), ContactMode::kSticking);
  EXPECT_EQ(ClassifyContactMode(0.0, 10.0, kNaN, th), ContactMode::kSticking);
  // Other thresholds.
  ContactModeThresholds loose;
  loose.gap = 0.05;
  EXPECT_EQ(ClassifyContactMode(0.02, 0.0, 0.0, loose), ContactMode::kSticking);
  ContactModeThresholds slow;
  slow.slip_speed = 2.0;
  EXPECT_EQ(ClassifyContactMode(0.0, 50.0, 1.29, slow), ContactMode::kSticking);
}

TEST(ContactModeTest, NamesAndKeys) {
  EXPECT_STREQ(ContactModeName(ContactMode::kSticking),
               "in contact (sticking)");
  EXPECT_STREQ(ContactModeKey(ContactMode::kFlight), "flight");
  EXPECT_STREQ(ContactModeKey(ContactMode::kSticking), "sticking");
  EXPECT_STREQ(ContactModeKey(ContactMode::kSliding), "sliding");
}

TEST(ContactModeTest, SpansRunBetweenMidpointsAndMerge) {
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<double> gap = {0.0, 0.0, 0.5, 0.5, 0.0};
  const std::vector<double> force = {100.0, 100.0, 0.0, 0.0, 10.0};
  const std::vector<double> slip = {0.0, 0.0, 0.0, 0.0, 1.0};
  const std::vector<ContactModeSpan> spans =
      ContactModeSpans(t, gap, force, slip, ContactModeThresholds());
  ASSERT_EQ(spans.size(), 3u);
  EXPECT_EQ(spans[0].mode, ContactMode::kSticking);
  EXPECT_DOUBLE_EQ(spans[0].t_start, 0.0);
  EXPECT_DOUBLE_EQ(spans[0].t_end, 1.5);
  EXPECT_EQ(spans[1].mode, ContactMode::kFlight);
  EXPECT_DOUBLE_EQ(spans[1].t_start, 1.5);
  EXPECT_DOUBLE_EQ(spans[1].t_end, 3.5);
  EXPECT_EQ(spans[2].mode, ContactMode::kSliding);
  EXPECT_DOUBLE_EQ(spans[2].t_start, 3.5);
  EXPECT_DOUBLE_EQ(spans[2].t_end, 4.0);
}

// ---- synthetic schedules -------------------------------------------------

// A mesh of `segments` segments of `h` s with `interior` collocation points
// per segment (0: trapezoidal, 1: Hermite-Simpson midpoints).
ContactSamples Mesh(int segments, double h, int interior) {
  ContactSamples s;
  for (int seg = 0; seg < segments; ++seg) {
    s.knot_samples.push_back(static_cast<int>(s.times.size()));
    for (int i = 0; i <= interior; ++i) {
      s.times.push_back(h * (seg + double(i) / (interior + 1)));
    }
  }
  s.knot_samples.push_back(static_cast<int>(s.times.size()));
  s.times.push_back(h * segments);
  return s;
}

// Adds a contact point whose samples are given one letter each, as
// (gap [m], normal force [N], slip [m/s]).
struct SampleLetter {
  char letter;
  double gap, force, slip;
};
const SampleLetter kLetters[] = {
    {'f', 0.05, 0.0, 0.0},    // flight
    {'s', 0.0, 100.0, 0.0},   // sticking
    {'l', 0.0, 100.0, 0.5},   // sliding
    {'g', 0.0, 0.0, 0.0},     // touching unloaded: the lift-off knot of the
                              // shifted pairing (its force sees the next,
                              // open gap)
    {'p', 0.02, 100.0, 0.0},  // loaded above the floor: the knot before
                              // touchdown under the shifted pairing
    {'n', kNaN, kNaN, kNaN},  // NaN gap, force and slip
    {'k', 0.0, 100.0, kNaN},  // loaded on the floor, NaN slip
};

void AddPoint(const std::string& name, const std::string& letters,
              ContactSamples* s) {
  ASSERT_EQ(letters.size(), s->times.size()) << name;
  std::vector<double> gap, force, slip;
  for (char c : letters) {
    const SampleLetter* found =
        std::find_if(std::begin(kLetters), std::end(kLetters),
                     [c](const SampleLetter& l) { return l.letter == c; });
    ASSERT_NE(found, std::end(kLetters)) << "letter " << c;
    gap.push_back(found->gap);
    force.push_back(found->force);
    slip.push_back(found->slip);
  }
  s->names.push_back(name);
  s->gaps.push_back(gap);
  s->normal_forces.push_back(force);
  s->slips.push_back(slip);
}

// The segment modes of point `c` as letters f, s, l.
std::string SegmentLetters(const ModeSchedule& schedule, int c) {
  std::string text;
  for (ContactMode m : schedule.points[c].segment_modes) {
    text += m == ContactMode::kFlight     ? 'f'
            : m == ContactMode::kSticking ? 's'
                                          : 'l';
  }
  return text;
}

TEST(ModeScheduleTest, OneFlightKnotInsideAStanceIsAbsorbed) {
  // Trapezoidal, 10 segments of 0.1 s: knot 5 alone in flight holds no
  // complete segment (step 2), both neighbours stick.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "sssssfsssss", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].sample_modes[5], ContactMode::kFlight);
  EXPECT_EQ(schedule.points[0].absorbed_sample_runs, 1);
  EXPECT_EQ(SegmentLetters(schedule, 0), "ssssssssss");
  EXPECT_TRUE(schedule.points[0].switches.empty());
  ASSERT_EQ(schedule.phases.size(), 1u);
  EXPECT_EQ(schedule.phases[0].knot_start, 0);
  EXPECT_EQ(schedule.phases[0].knot_end, 10);
  EXPECT_DOUBLE_EQ(schedule.phases[0].t_end, 1.0);

  // Hermite-Simpson: the same knot in flight between sticking midpoints.
  ContactSamples hs = Mesh(4, 0.1, 1);
  AddPoint("foot", "ssssfssss", &hs);
  const ModeSchedule hs_schedule = BuildModeSchedule(hs, {});
  EXPECT_EQ(hs_schedule.points[0].absorbed_sample_runs, 1);
  EXPECT_EQ(SegmentLetters(hs_schedule, 0), "ssss");
  EXPECT_EQ(hs_schedule.phases.size(), 1u);
}

TEST(ModeScheduleTest, FlickerBetweenDifferentModesStaysInItsContactClass) {
  // Knot 6 alone slides (loaded, on the floor) between flight knots 0-5
  // (held 0.55 s) and sticking knots 7-10 (held 0.3 s): it is in contact,
  // so it joins the sticking neighbour although the flight run is longer.
  // Segment 5 (flight knot 5, loaded knot 6) is then in contact by the tie
  // rule: touchdown at knot 5.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "fffffflssss", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].absorbed_sample_runs, 1);
  EXPECT_EQ(SegmentLetters(schedule, 0), "fffffsssss");
  ASSERT_EQ(schedule.points[0].switches.size(), 1u);
  EXPECT_EQ(schedule.points[0].switches[0].knot, 5);
  EXPECT_EQ(schedule.points[0].switches[0].from, ContactMode::kFlight);
  EXPECT_EQ(schedule.points[0].switches[0].to, ContactMode::kSticking);
}

TEST(ModeScheduleTest, FlickerBetweenTwoClassesGoesToTheLongerNeighbour) {
  // Knot 6 alone in flight between sliding knots 3-5 (held 0.25 s) and
  // sticking knots 7-10 (held 0.35 s), flight knots 0-2 before: neither
  // neighbour is in flight, so the longer one (sticking) takes it.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "ffflllfssss", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].absorbed_sample_runs, 1);
  EXPECT_EQ(schedule.points[0].sample_modes[6], ContactMode::kFlight);
  const std::string segments = SegmentLetters(schedule, 0);
  EXPECT_EQ(segments.substr(6), "ssss");
}

TEST(ModeScheduleTest, OneSampleSlipSpikeInsideStickingIsAbsorbed) {
  // Hermite-Simpson, midpoint of segment 2 sliding: it holds half of that
  // segment but no complete segment.
  ContactSamples s = Mesh(5, 0.1, 1);
  AddPoint("foot", "ssssslsssss", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].sample_modes[5], ContactMode::kSliding);
  EXPECT_EQ(schedule.points[0].absorbed_sample_runs, 1);
  EXPECT_EQ(SegmentLetters(schedule, 0), "sssss");
  EXPECT_TRUE(schedule.points[0].switches.empty());
}

TEST(ModeScheduleTest, ARealSlidingRunSurvivesWithItsTieRule) {
  // Trapezoidal, 6 segments: knots 2 and 3 slide and hold segment 2. The
  // boundary segments 1 and 3 (one sticking and one sliding knot, both
  // loaded) go to sliding.
  ContactSamples s = Mesh(6, 0.1, 0);
  AddPoint("foot", "ssllsss", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].absorbed_sample_runs, 0);
  EXPECT_EQ(SegmentLetters(schedule, 0), "slllss");
  const std::vector<ModeSwitch>& sw = schedule.points[0].switches;
  ASSERT_EQ(sw.size(), 2u);
  EXPECT_EQ(sw[0].knot, 1);
  EXPECT_DOUBLE_EQ(sw[0].time, 0.1);
  EXPECT_EQ(sw[0].from, ContactMode::kSticking);
  EXPECT_EQ(sw[0].to, ContactMode::kSliding);
  EXPECT_EQ(sw[1].knot, 4);
  EXPECT_EQ(sw[1].to, ContactMode::kSticking);
}

TEST(ModeScheduleTest, TwoPointsSwitchingAtDifferentKnotsGiveThreePhases) {
  // Trapezoidal, 10 segments of 0.1 s.
  // heel: loaded knots 0-4, flight 5-10. Segment 4 holds a loaded and a
  //   flight knot: the floor pushes, contact wins the tie. Lift-off at
  //   knot 5.
  // toe: flight knots 0-6, loaded 7-10. Segment 6: contact wins. Touchdown
  //   at knot 6.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("heel", "sssssffffff", &s);
  AddPoint("toe", "fffffffssss", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(SegmentLetters(schedule, 0), "sssssfffff");
  EXPECT_EQ(SegmentLetters(schedule, 1), "ffffffssss");
  ASSERT_EQ(schedule.points[0].switches.size(), 1u);
  EXPECT_EQ(schedule.points[0].switches[0].knot, 5);
  ASSERT_EQ(schedule.points[1].switches.size(), 1u);
  EXPECT_EQ(schedule.points[1].switches[0].knot, 6);
  ASSERT_EQ(schedule.phases.size(), 3u);
  const int starts[] = {0, 5, 6}, ends[] = {5, 6, 10};
  const ContactMode heel[] = {ContactMode::kSticking, ContactMode::kFlight,
                              ContactMode::kFlight};
  const ContactMode toe[] = {ContactMode::kFlight, ContactMode::kFlight,
                             ContactMode::kSticking};
  for (int p = 0; p < 3; ++p) {
    const ContactPhase& phase = schedule.phases[p];
    EXPECT_EQ(phase.knot_start, starts[p]) << p;
    EXPECT_EQ(phase.knot_end, ends[p]) << p;
    EXPECT_DOUBLE_EQ(phase.t_start, 0.1 * starts[p]) << p;
    EXPECT_DOUBLE_EQ(phase.t_end, 0.1 * ends[p]) << p;
    ASSERT_EQ(phase.modes.size(), 2u);
    EXPECT_EQ(phase.modes[0], heel[p]) << p;
    EXPECT_EQ(phase.modes[1], toe[p]) << p;
  }
  EXPECT_EQ(PhasesCsv(schedule),
            "phase,t_start [s],t_end [s],knot_start,knot_end,mode.heel,"
            "mode.toe\n"
            "0,0,0.5,0,5,sticking,flight\n"
            "1,0.5,0.60000000000000009,5,6,flight,flight\n"
            "2,0.60000000000000009,1,6,10,flight,sticking\n");
  EXPECT_EQ(ModeScheduleSummary(schedule, {}),
            "3 phases; switches per point: heel 1, toe 1; flicker runs "
            "absorbed: 0 within one segment");
}

TEST(ModeScheduleTest, ShiftedGapRuleAtTouchdownAndLiftOff) {
  // Touchdown under the shifted pairing: knot 3 is loaded 2 cm above the
  // floor (its force sees knot 4's closed gap). The force test makes it a
  // contact knot, and segment 2 (flight knot 2, loaded knot 3) is in
  // contact: the contact force acts in it.
  // Lift-off: knot 8 touches unloaded (its force sees knot 9's open gap);
  // segment 8 (touching knot 8, flight knot 9) has no force: flight.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "fffpssssgff", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].sample_modes[3], ContactMode::kSticking);
  EXPECT_EQ(schedule.points[0].sample_modes[8], ContactMode::kSticking);
  EXPECT_EQ(SegmentLetters(schedule, 0), "ffssssssff");
  ASSERT_EQ(schedule.points[0].switches.size(), 2u);
  EXPECT_EQ(schedule.points[0].switches[0].knot, 2);
  EXPECT_EQ(schedule.points[0].switches[1].knot, 8);
  EXPECT_EQ(schedule.phases.size(), 3u);
  // Without the force test (a threshold no force reaches) knot 3 reads as
  // flight and no segment is pushed: touchdown moves to knot 4, where the
  // gap closes.
  ModeScheduleOptions gap_only;
  gap_only.thresholds.normal_force = 1e9;
  const ModeSchedule by_gap = BuildModeSchedule(s, gap_only);
  EXPECT_EQ(by_gap.points[0].sample_modes[3], ContactMode::kFlight);
  EXPECT_EQ(SegmentLetters(by_gap, 0), "ffffssssff");
}

TEST(ModeScheduleTest, ForceAtNextGapReadsEachGapWithItsOwnForce) {
  // The same foot under ModeScheduleOptions::force_at_next_gap, by force
  // alone (gap threshold -inf, as a polish reads): knot k is classified by
  // knot k - 1's force. Knot 3's 100 N lands on knot 4 (sticking from
  // knot 4, where the gap is 0), knot 8's 0 N on knot 9: knots 4-8 are in
  // contact, knots 0-3 and 9-10 in flight. Ties (segments 3 and 8, between
  // a flight and a contact knot) go to flight: the gap closes in segment 3
  // and opens in segment 8, so the foot touches down at knot 4 and lifts
  // off at knot 8.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "fffpssssgff", &s);
  ModeScheduleOptions shifted;
  shifted.thresholds.gap = -std::numeric_limits<double>::infinity();
  shifted.force_at_next_gap = true;
  const ModeSchedule schedule = BuildModeSchedule(s, shifted);
  EXPECT_EQ(schedule.points[0].sample_modes[3], ContactMode::kFlight);
  EXPECT_EQ(schedule.points[0].sample_modes[4], ContactMode::kSticking);
  EXPECT_EQ(schedule.points[0].sample_modes[8], ContactMode::kSticking);
  EXPECT_EQ(schedule.points[0].sample_modes[9], ContactMode::kFlight);
  EXPECT_EQ(SegmentLetters(schedule, 0), "ffffssssff");
  // The last knot reads the larger of its own and the previous force (eq.
  // 4.3.1h pairs the final force with its own gap): loaded only at knot
  // 10, or only at knot 9, it is in contact either way.
  ContactSamples end_loaded = Mesh(10, 0.1, 0);
  AddPoint("foot", "ffffffffffs", &end_loaded);
  AddPoint("hand", "fffffffffsf", &end_loaded);
  const ModeSchedule at_end = BuildModeSchedule(end_loaded, shifted);
  EXPECT_EQ(at_end.points[0].sample_modes[10], ContactMode::kSticking);
  EXPECT_EQ(at_end.points[1].sample_modes[10], ContactMode::kSticking);
  EXPECT_EQ(at_end.points[1].sample_modes[9], ContactMode::kFlight);
}

TEST(ModeScheduleTest, ThresholdsDecideTheSchedule) {
  // A point hovering 0.5 mm above the floor, unloaded, in segments 3-6:
  // touching for the 1 mm default, in flight for a 0.1 mm threshold.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "fffffffffff", &s);
  for (int k = 3; k <= 7; ++k) s.gaps[0][k] = 5e-4;
  const ModeSchedule by_default = BuildModeSchedule(s, {});
  EXPECT_EQ(SegmentLetters(by_default, 0), "fffssssfff");
  ModeScheduleOptions tight;
  tight.thresholds.gap = 1e-4;
  EXPECT_EQ(SegmentLetters(BuildModeSchedule(s, tight), 0), "ffffffffff");
}

TEST(ModeScheduleTest, RunsShorterThanTheMinimumDurationAreAbsorbed) {
  // Trapezoidal, 12 segments of 0.1 s: knots 5 and 6 slide. Segments 4 and
  // 6 (one sliding and one sticking knot, loaded) go to sliding: runs of
  // 0.4 s sticking, 0.3 s sliding, 0.5 s sticking. The sliding run is kept
  // for a minimum of 0.25 s and absorbed for 0.35 s.
  ContactSamples s = Mesh(12, 0.1, 0);
  AddPoint("foot", "sssssllssssss", &s);
  ModeScheduleOptions options;
  options.min_run_duration = 0.25;
  EXPECT_EQ(SegmentLetters(BuildModeSchedule(s, options), 0), "sssslllsssss");
  options.min_run_duration = 0.35;
  const ModeSchedule merged = BuildModeSchedule(s, options);
  EXPECT_EQ(SegmentLetters(merged, 0), "ssssssssssss");
  EXPECT_EQ(merged.points[0].absorbed_segment_runs, 1);
  EXPECT_EQ(merged.phases.size(), 1u);
  EXPECT_EQ(ModeScheduleSummary(merged, options),
            "1 phase; switches per point: foot 0; flicker runs absorbed: 0 "
            "within one segment, 1 shorter than 0.35 s");
  // Between different modes the longer neighbour takes the run: 0.4 s of
  // flight, 0.3 s sliding, 0.5 s sticking; the sliding run goes to
  // sticking.
  ContactSamples three = Mesh(12, 0.1, 0);
  AddPoint("foot", "fffffllssssss", &three);
  EXPECT_EQ(SegmentLetters(BuildModeSchedule(three, {}), 0), "fffflllsssss");
  EXPECT_EQ(SegmentLetters(BuildModeSchedule(three, options), 0),
            "ffffssssssss");
  // A run at either end takes its only neighbour's mode.
  ContactSamples ends = Mesh(10, 0.1, 0);
  AddPoint("foot", "ssfffffffff", &ends);
  EXPECT_EQ(SegmentLetters(BuildModeSchedule(ends, {}), 0), "ssffffffff");
  options.min_run_duration = 0.25;
  EXPECT_EQ(SegmentLetters(BuildModeSchedule(ends, options), 0), "ffffffffff");
}

TEST(ModeScheduleTest, WithoutContactPointsThereIsOnePhase) {
  const ModeSchedule schedule = BuildModeSchedule(Mesh(4, 0.25, 1), {});
  ASSERT_EQ(schedule.phases.size(), 1u);
  EXPECT_TRUE(schedule.phases[0].modes.empty());
  EXPECT_EQ(PhasesCsv(schedule),
            "phase,t_start [s],t_end [s],knot_start,knot_end\n0,0,1,0,4\n");
  EXPECT_EQ(ModeScheduleSummary(schedule, {}), "1 phase (no contact points)");
}

TEST(ModeScheduleTest, NaNSamplesReadAsFlightOrSticking) {
  // A NaN knot inside a stance reads as flight: one knot of flicker.
  ContactSamples s = Mesh(10, 0.1, 0);
  AddPoint("foot", "sssssnsssss", &s);
  // A NaN slip inside a slide reads as sticking: one knot of flicker.
  AddPoint("toe", "lllllklllll", &s);
  const ModeSchedule schedule = BuildModeSchedule(s, {});
  EXPECT_EQ(schedule.points[0].sample_modes[5], ContactMode::kFlight);
  EXPECT_EQ(schedule.points[1].sample_modes[5], ContactMode::kSticking);
  EXPECT_EQ(SegmentLetters(schedule, 0), "ssssssssss");
  EXPECT_EQ(SegmentLetters(schedule, 1), "llllllllll");
  EXPECT_EQ(schedule.phases.size(), 1u);
  // A NaN time breaks the layout.
  ContactSamples bad = s;
  bad.times[4] = kNaN;
  EXPECT_THROW(BuildModeSchedule(bad, {}), std::invalid_argument);
  ModeScheduleOptions negative;
  negative.min_run_duration = -1.0;
  EXPECT_THROW(BuildModeSchedule(s, negative), std::invalid_argument);
  ContactSamples short_slips = s;
  short_slips.slips[1].pop_back();
  EXPECT_THROW(BuildModeSchedule(short_slips, {}), std::invalid_argument);
}

TEST(ModeScheduleTest, IsDeterministic) {
  // Flicker of several lengths and ties between neighbours, built twice
  // and from a copy: the same schedule.
  ContactSamples s = Mesh(20, 0.05, 1);
  std::string letters;
  const char pattern[] = "sslfsgpfflsssfflls";
  for (size_t i = 0; i < s.times.size(); ++i) {
    letters += pattern[(i * 7 + i / 3) % (sizeof(pattern) - 1)];
  }
  AddPoint("a", letters, &s);
  std::reverse(letters.begin(), letters.end());
  AddPoint("b", letters, &s);
  ModeScheduleOptions options;
  options.min_run_duration = 0.12;
  const ModeSchedule first = BuildModeSchedule(s, options);
  const ContactSamples copy = s;
  const ModeSchedule second = BuildModeSchedule(copy, options);
  EXPECT_EQ(PhasesCsv(first), PhasesCsv(second));
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(first.points[c].segment_modes, second.points[c].segment_modes);
    EXPECT_EQ(first.points[c].absorbed_sample_runs,
              second.points[c].absorbed_sample_runs);
    EXPECT_EQ(first.points[c].absorbed_segment_runs,
              second.points[c].absorbed_segment_runs);
    // Every run left is at least the minimum long.
    const std::vector<ContactMode>& modes = first.points[c].segment_modes;
    int run = 1;
    for (size_t seg = 1; seg <= modes.size(); ++seg) {
      if (seg == modes.size() || modes[seg] != modes[seg - 1]) {
        if (first.points[c].switches.size() > 0) {
          EXPECT_GE(run * 0.05, options.min_run_duration - 1e-12)
              << "point " << c << " run ending at segment " << seg;
        }
        run = 1;
      } else {
        ++run;
      }
    }
  }
  // Phases tile the horizon and every point keeps one mode in each.
  ASSERT_FALSE(first.phases.empty());
  EXPECT_EQ(first.phases.front().knot_start, 0);
  EXPECT_EQ(first.phases.back().knot_end, 20);
  for (size_t p = 1; p < first.phases.size(); ++p) {
    EXPECT_EQ(first.phases[p].knot_start, first.phases[p - 1].knot_end);
  }
  for (const ContactPhase& phase : first.phases) {
    for (int c = 0; c < 2; ++c) {
      for (int seg = phase.knot_start; seg < phase.knot_end; ++seg) {
        EXPECT_EQ(first.points[c].segment_modes[seg], phase.modes[c]);
      }
    }
  }
}

// ---- trajectory.csv ------------------------------------------------------

std::string InputErrorOf(const std::string& text) {
  try {
    ReadContactSamples(CsvTable::Parse(text, "traj.csv"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadContactSamplesTest, ReadsKnotsAndPointsAndRejectsBrokenTables) {
  const std::string header =
      "t [s],point,segment,lambda_n.foot [N],gap.foot [m],slip.foot [m/s]\n";
  const ContactSamples s =
      ReadContactSamples(CsvTable::Parse(header + "0,knot,0,10,0,0\n"
                                                  "0.05,collocation,0,nan,0,0\n"
                                                  "0.1,knot,1,0,0.2,0\n"
                                                  "0.2,knot,1,0,0.3,0\n",
                                         "traj.csv"));
  EXPECT_EQ(s.knot_samples, (std::vector<int>{0, 2, 3}));
  ASSERT_EQ(s.names, (std::vector<std::string>{"foot"}));
  EXPECT_DOUBLE_EQ(s.gaps[0][2], 0.2);
  EXPECT_TRUE(std::isnan(s.normal_forces[0][1]));
  // A phase boundary's two knot copies (end of segment 0, start of 1): the
  // later one is the sample.
  const ContactSamples copies =
      ReadContactSamples(CsvTable::Parse(header + "0,knot,0,10,0,0\n"
                                                  "0.1,knot,0,5,0.4,0\n"
                                                  "0.1,knot,1,0,0.2,0\n"
                                                  "0.2,knot,1,0,0.3,0\n",
                                         "traj.csv"));
  EXPECT_EQ(copies.times, (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(copies.knot_samples, (std::vector<int>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(copies.gaps[0][1], 0.2);
  EXPECT_NE(InputErrorOf(header + "0,knot,0,1,0,0\n0.1,kn0t,0,1,0,0\n")
                .find("traj.csv:3: key 'point'"),
            std::string::npos);
  EXPECT_NE(
      InputErrorOf(header + "0,knot,0,1,0,0\n0,knot,0,1,0,0\n").find("key 't'"),
      std::string::npos);
  EXPECT_NE(InputErrorOf(header + "0,collocation,0,1,0,0\n0.1,knot,0,1,0,0\n")
                .find("key 'point'"),
            std::string::npos);
  EXPECT_NE(InputErrorOf("t [s],point,gap.foot [m]\n0,knot,0\n0.1,knot,0\n")
                .find("lambda_n.foot"),
            std::string::npos);
}

// ---- a solved result -----------------------------------------------------

// The sliding block (Hermite-Simpson, 31 knots over 0.6 s): it slides until
// t = v0 / (mu g) = 0.408 s, then sticks. Its schedule read back from the
// result folder's trajectory.csv must be one sliding and one sticking phase
// with the switch within a segment of the closed-form stop, and agree with
// the forces and gaps it was classified from.
TEST(ModeScheduleTest, SlidingBlockResultSlidesThenSticks) {
  const TaskSpec task = testing::SlidingBlockTask("hermite_simpson", 31);
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged);
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "mode_schedule_block";
  std::filesystem::remove_all(dir);
  WriteSolution(task, solution, dir.string());
  const ModeScheduleOptions options;
  const ModeSchedule schedule = ResultModeSchedule(dir, options);
  ASSERT_EQ(schedule.points.size(), 1u);
  const PointModeSchedule& block = schedule.points[0];
  ASSERT_EQ(block.switches.size(), 1u) << PhasesCsv(schedule);
  EXPECT_EQ(block.switches[0].from, ContactMode::kSliding);
  EXPECT_EQ(block.switches[0].to, ContactMode::kSticking);
  const double stop = testing::kBlockInitialSpeed /
                      (testing::kBlockFriction * testing::kBlockGravity);
  const double h = 0.6 / 30;
  EXPECT_NEAR(block.switches[0].time, stop, h);
  ASSERT_EQ(schedule.phases.size(), 2u);
  EXPECT_EQ(schedule.phases[0].modes[0], ContactMode::kSliding);
  EXPECT_EQ(schedule.phases[1].modes[0], ContactMode::kSticking);
  // Consistency with the samples: every knot inside a contact run (both
  // neighbouring segments in contact) is loaded or touching, and every knot
  // inside the sliding run slips faster than the threshold.
  const ContactSamples samples =
      ReadContactSamples(CsvTable::Read(dir / "trajectory.csv"));
  const ContactModeThresholds& th = options.thresholds;
  const int knots = static_cast<int>(samples.knot_samples.size());
  for (int k = 1; k + 1 < knots; ++k) {
    const int i = samples.knot_samples[k];
    const ContactMode before = block.segment_modes[k - 1];
    const ContactMode after = block.segment_modes[k];
    if (before != ContactMode::kFlight && after != ContactMode::kFlight) {
      EXPECT_TRUE(samples.normal_forces[0][i] >= th.normal_force ||
                  samples.gaps[0][i] <= th.gap)
          << "knot " << k;
    }
    if (before == ContactMode::kSliding && after == ContactMode::kSliding) {
      EXPECT_GT(std::abs(samples.slips[0][i]), th.slip_speed) << "knot " << k;
    }
    if (before == ContactMode::kSticking && after == ContactMode::kSticking) {
      EXPECT_LE(std::abs(samples.slips[0][i]), th.slip_speed) << "knot " << k;
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace workbench
