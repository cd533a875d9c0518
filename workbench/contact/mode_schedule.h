#ifndef WORKBENCH_CONTACT_MODE_SCHEDULE_H_
#define WORKBENCH_CONTACT_MODE_SCHEDULE_H_

// Contact modes of a solved trajectory (thesis Fig. 5.1b) and their
// schedule on the mesh: when each contact point lands, lifts off, starts
// or stops sliding, snapped to knots, and the phases of the whole system
// between those switches: the phases of a mode-scheduled hybrid problem
// (DIRCON: Posa, Kuindersma, Tedrake, "Optimization and stabilization of
// trajectories for constrained dynamical systems", ICRA 2016) read from a
// contact-implicit solution (Posa, Cantu, Tedrake, IJRR 2014).
//
// Classification of one sample, from the gap phi [m], the normal force
// lambda_perp [N] and the slip velocity J_par qdot [m/s] (trajectory.csv
// columns gap.<point>, lambda_n.<point>, slip.<point>):
//   in contact  phi <= gap threshold OR lambda_perp >= force threshold;
//   sliding     in contact and |slip| > slip threshold;
//   sticking    in contact otherwise;
//   flight      every other sample.
// Shifted-gap rule: the force test matters for the thesis's shifted pairing
// (eq. 4.3.1g): the force at a point is complementary to the gap at the
// next point, so a point loaded one step before touchdown is still above
// the floor at its own point; the force classifies it as in contact. NaN
// fails every test: a NaN gap and force read as flight, a NaN slip as
// sticking.
//
// Schedule of one contact point (BuildModeSchedule), on the samples of
// trajectory.csv (knots and collocation points, time order; segment s runs
// from knot s to knot s + 1 and holds the samples between them, both knots
// included). Sample i holds its mode from the midpoint with sample i - 1 to
// the midpoint with sample i + 1 (from the first time, to the last time):
// its held time [s].
//   1. Classify every sample.
//   2. Sample flicker: a run of consecutive samples of one mode that holds
//      no complete segment (no segment has all its samples in the run:
//      shorter than one segment) is absorbed (rule A below).
//   3. Segment modes: each segment takes the mode with the largest held
//      time inside it. Ties (held times within 1e-9 of the segment length):
//      when the floor pushes (lambda_perp >= force
//      threshold) at some sample of the segment, sliding, then sticking,
//      then flight; otherwise flight, then sliding, then sticking. So a
//      trapezoidal segment between a loaded and an unloaded knot is in
//      contact, one between an unloaded touching knot and a flight knot
//      (lift-off under the shifted pairing) is in flight.
//   4. Segment flicker: a run of consecutive segments of one mode shorter
//      than `min_run_duration` [s] is absorbed (rule A, durations the sums
//      of segment lengths).
//   5. Switches: the knots between two segments of different modes, with
//      their index and time [s].
// Rule A (deterministic): while a flicker run remains and there are at
// least two runs, take the shortest flicker run (by held time or duration;
// the earliest on a tie, lengths within 1e-9 of the horizon being equal) and
// give it the mode of its neighbours when both have the same one, else the mode
// of the one neighbour in its contact class (in contact: sticking or sliding;
// flight) when only one is, else the mode of the longer neighbour run (the
// earlier on a tie), the only neighbour's at either end; then merge equal
// neighbouring runs. So a one-knot slip flicker at touchdown stays in contact
// rather than becoming flight.
//
// Phases of the system: the intervals between consecutive switch knots of
// any contact point (and the first and last knot); every point keeps one
// mode over each phase. A model without contact points has one phase.

#include <string>
#include <vector>

#include "workbench/io/csv_table.h"

namespace workbench {

enum class ContactMode { kFlight, kSticking, kSliding };

// Legend text: "in flight", "in contact (sticking)", "sliding".
const char* ContactModeName(ContactMode mode);
// File value (phases.csv): "flight", "sticking", "sliding".
const char* ContactModeKey(ContactMode mode);

struct ContactModeThresholds {
  double gap = 1e-3;          // m
  double normal_force = 1.0;  // N
  double slip_speed = 1e-2;   // m/s
};

ContactMode ClassifyContactMode(double gap, double normal_force, double slip,
                                const ContactModeThresholds& thresholds);

// A time interval [s] of one mode.
struct ContactModeSpan {
  double t_start = 0.0, t_end = 0.0;  // s
  ContactMode mode = ContactMode::kFlight;
};

// The modes of one point at `times` (sorted) as spans of the samples' held
// times (above); neighbouring spans of the same mode are merged. All
// vectors have the size of `times`.
std::vector<ContactModeSpan> ContactModeSpans(
    const std::vector<double>& times, const std::vector<double>& gaps,
    const std::vector<double>& normal_forces, const std::vector<double>& slips,
    const ContactModeThresholds& thresholds);

// The contact samples of a trajectory: every knot and collocation point in
// time order.
struct ContactSamples {
  std::vector<double> times;  // s, nondecreasing
  // Sample index of knot k, k = 0..N: strictly increasing, from 0 to the
  // last sample; segment s holds samples knot_samples[s]..knot_samples[s+1].
  std::vector<int> knot_samples;
  std::vector<std::string> names;  // contact points
  // [point][sample]: gap [m], normal force [N], slip velocity [m/s].
  std::vector<std::vector<double>> gaps, normal_forces, slips;
};

// The samples of a trajectory.csv table (workbench/io/trajectory_file.h):
// columns t, point (knot | collocation) and, per contact point c found by
// its gap.c column, lambda_n.c and slip.c. Of two knot rows at one time
// (a phase boundary's end and start copies) the later is the sample.
// Throws InputError naming the table's source, line and column for a
// missing column, a time that is not finite or does not increase (but for
// those copies), a point that is neither knot nor collocation, a first or
// last row that is not a knot, or fewer than two knots.
ContactSamples ReadContactSamples(const CsvTable& trajectory);

struct ModeScheduleOptions {
  ContactModeThresholds thresholds;
  // The samples come from a plan with the thesis's shifted pairing (eq.
  // 4.3.1g: the force at sample i is complementary to the gap at sample
  // i + 1). Step 1 then classifies sample i by the force complementary to
  // its own gap: sample i - 1's (sample 0 its own; the last sample the
  // larger of its own and the previous one's, eq. 4.3.1h). Step 3 breaks
  // ties flight first, then sliding, then sticking: a segment between a
  // flight and a contact sample is where the gap opens or closes, so the
  // point touches down (or lifts off) at its contact end.
  bool force_at_next_gap = false;
  // Segment runs shorter than this are absorbed (step 4) [s]; 0 keeps every
  // run of at least one segment.
  double min_run_duration = 0.0;
};

struct ModeSwitch {
  int knot = 0;       // knot index
  double time = 0.0;  // s
  ContactMode from = ContactMode::kFlight, to = ContactMode::kFlight;
};

struct PointModeSchedule {
  std::string name;
  std::vector<ContactMode> sample_modes;   // step 1, per sample
  std::vector<ContactMode> segment_modes;  // after step 4, per segment
  std::vector<ModeSwitch> switches;        // step 5, in time order
  int absorbed_sample_runs = 0;            // step 2
  int absorbed_segment_runs = 0;           // step 4
};

struct ContactPhase {
  int knot_start = 0, knot_end = 0;
  double t_start = 0.0, t_end = 0.0;  // s
  std::vector<ContactMode> modes;     // per contact point
};

struct ModeSchedule {
  std::vector<double> knot_times;  // s
  std::vector<PointModeSchedule> points;
  std::vector<ContactPhase> phases;  // in time order, covering the horizon
};

// Steps 1-5 for every point, then the phases. Throws std::invalid_argument
// when `samples` breaks its stated layout (sizes, knot indices, times) or
// `options.min_run_duration` is negative or not finite.
ModeSchedule BuildModeSchedule(const ContactSamples& samples,
                               const ModeScheduleOptions& options);

}  // namespace workbench

#endif  // WORKBENCH_CONTACT_MODE_SCHEDULE_H_
