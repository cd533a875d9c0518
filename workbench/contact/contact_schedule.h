#ifndef WORKBENCH_CONTACT_CONTACT_SCHEDULE_H_
#define WORKBENCH_CONTACT_CONTACT_SCHEDULE_H_

// The contact schedule a mode-scheduled (hybrid) transcription imposes: the
// phases of the horizon, as fractions t / T of its knots, and each contact
// point's mode over each phase (DIRCON: Posa, Kuindersma, Tedrake,
// "Optimization and stabilization of trajectories for constrained dynamical
// systems", ICRA 2016). It is read off a contact-implicit solution
// (mode_schedule.h: ScheduleFromModes) and imposed by the "scheduled"
// contact strategy (scheduled_strategy.cc), which replaces every
// complementarity pair by the equalities and inequalities of its mode:
//
//   flight            lambda_perp = lambda_par+- = gamma = 0,  phi(q) >= 0
//   in contact        phi(q) = 0,  lambda_perp >= 0, and
//     sticking        gamma = 0,  v_t = 0,  mu lambda_perp - lambda_par+ -
//                     lambda_par- >= 0 (inside the friction cone)
//     sliding (+t)    lambda_par+ = 0,  gamma = v_t >= 0,
//                     lambda_par- = mu lambda_perp (on the cone's edge,
//                     against the slip); (-t) mirrored
//   touchdown         J_perp(q) v = 0 at the first point in contact after
//                     a flight phase (below)
//
// with v_t = J_par(q) v the slip velocity and phi the gap
// (contact_constraints.h, thesis eqs. 4.3.1g-k). A point on a phase
// boundary takes the mode of both phases that constrains more: in contact
// over flight (it is on the floor at touchdown and at lift-off) and
// sticking over sliding (the slip starts or ends at zero).
//
// Touchdown: J_perp v = 0 at the first point in contact (without it, phi
// = 0 at consecutive trapezoidal knots lets the normal velocity alternate
// in sign, the trapezoidal ringing). With plastic impacts (the default)
// that point is the later copy of its boundary knot, whose velocity v+
// follows from the earlier copy's v- by the impact map M (v+ - v-) = J^T
// Lambda (contact_constraints.h: PlasticImpact), with the impulse Lambda
// of each point touching down in the friction cone, Lambda_perp >= 0 and
// |Lambda_par| <= mu Lambda_perp; a point sliding after the impact slid
// through it, so its impulse is on the cone's edge opposing the slip,
// Lambda_par = -+mu Lambda_perp for sliding forward / backward (Coulomb's
// law for impulses under slip that keeps its direction: W. J. Stronge,
// "Impact Mechanics", Cambridge 2000, ch. 5). Without (plastic_impacts = false)
// the velocity is continuous and the plan lands softly.

#include <optional>
#include <string>
#include <vector>

#include "workbench/contact/mode_schedule.h"

namespace workbench {

enum class ScheduledMode {
  kFlight,
  kSticking,
  kSlidingForward,   // slip velocity v_t > 0: friction acts along -t
  kSlidingBackward,  // v_t < 0: friction along +t
};

// "flight", "sticking", "sliding_forward", "sliding_backward" (files).
const char* ScheduledModeKey(ScheduledMode mode);
std::optional<ScheduledMode> ScheduledModeFromKey(const std::string& key);

struct ContactSchedule {
  // Phase boundaries as fractions t / T: 0 = b_0 < b_1 < ... < b_P = 1.
  // Every boundary must be a knot of the mesh it is imposed on.
  std::vector<double> boundaries;
  // Contact point names (the model's), the columns of `modes`.
  std::vector<std::string> contacts;
  // modes[p][c]: the mode of contact c over phase p (P rows).
  std::vector<std::vector<ScheduledMode>> modes;
  // Phase durations T_p as NLP variables: each phase's knots keep their
  // fractions of the phase, segment lengths become T_p times them, and
  // sum_p T_p = T. Between kMinPhaseScale and kMaxPhaseScale times the
  // phase's length in `boundaries`. False keeps the boundaries fixed.
  bool free_durations = true;
  // Touchdowns through a plastic impact (the velocity jumps, header);
  // false: impact-free touchdowns (the velocity is continuous).
  bool plastic_impacts = true;

  bool empty() const { return boundaries.empty(); }
  int phases() const { return static_cast<int>(modes.size()); }
};

// What one contact point imposes at one point of the mesh. A phase
// boundary knot is two points of the NLP with one state (continuity rows):
// the end of the phase before it and the start of the phase after it, so
// forces and accelerations may jump there (a friction force that vanishes
// when a slide stops, a normal force that starts at touchdown). Rows on
// the forces follow each copy's own mode; rows on the state alone (the gap,
// v_t = 0 while sticking, the touchdown row) are imposed once, on the
// later copy, by the joined mode of both phases (rules above).
struct PointContactMode {
  ScheduledMode mode = ScheduledMode::kFlight;        // the forces' mode
  ScheduledMode state_mode = ScheduledMode::kFlight;  // the state rows' mode
  bool state_rows = true;  // false on the earlier copy of a boundary knot
  // v_t = 0 while the state's mode sticks: with the state rows, and on the
  // earlier copy of an impact knot too (its velocity is not the later's).
  bool velocity_rows = true;
  // J_perp v = 0: the first point in contact after a flight phase, and at
  // an impact knot every point in contact after it (plastic impact).
  bool touchdown = false;
  // Sticking, and another sticking point of the same body at the same mesh
  // point already imposes v_t = 0: two points of one body on the floor
  // move with one tangential velocity (their offset is along the floor),
  // so a second v_t = 0 row would repeat the first (a rank-deficient
  // Jacobian) and is left out.
  bool tangent_implied = false;
};

// Bounds of a free phase duration, relative to its scheduled length.
inline constexpr double kMinPhaseScale = 0.25;
inline constexpr double kMaxPhaseScale = 4.0;

// The phase holding t / T = `fraction` (the later one on a boundary).
int PhaseAtFraction(const ContactSchedule& schedule, double fraction);

// Boundary points of the mesh within this distance of a boundary fraction
// belong to it.
inline constexpr double kScheduleBoundaryTolerance = 1e-9;

// Which copy of a boundary knot a mesh point is.
enum class BoundarySide {
  kJoined,  // one point for both phases (also every point off a boundary)
  kBefore,  // the end of the earlier phase
  kAfter,   // the start of the later phase
};

// The mode of column `contact` at t / T = `fraction` (header rules on
// boundaries) for the copy `side`. `contact` must be a column of the
// schedule.
PointContactMode ModeAtFraction(const ContactSchedule& schedule, int contact,
                                double fraction,
                                BoundarySide side = BoundarySide::kJoined);

// True when `fraction` is a boundary between two phases (not 0 or 1).
bool IsInteriorBoundary(const ContactSchedule& schedule, double fraction);

// True when `fraction` is an impact knot: a boundary where some point
// touches down, with plastic impacts. Every point in contact after it takes
// an impulse there (a foot on the floor is jolted by the other's landing).
bool IsImpactKnot(const ContactSchedule& schedule, double fraction);

// The first problem with `schedule` on knot fractions `mesh` (a message
// saying what was expected), or none: boundaries from 0 to 1 increasing,
// each a knot of the mesh; one row of modes per phase with one entry per
// contact; contact names unique.
std::optional<std::string> ScheduleProblem(const ContactSchedule& schedule,
                                           const std::vector<double>& mesh);

// The schedule of a mode schedule built from `samples` (BuildModeSchedule):
// its phases with boundaries at their knots' times over the horizon, every
// contact point of the samples, sliding split by the sign of the samples'
// slip velocity integrated over the phase (held times, mode_schedule.h).
ContactSchedule ScheduleFromModes(const ModeSchedule& modes,
                                  const ContactSamples& samples);

// A slide that reverses (ScheduleFromModes gives a sliding phase one
// direction) split where it reverses: within each sliding phase of each
// point, the slip samples above `slip_threshold` [m/s] in magnitude that
// change sign, first to last, give a boundary where the piecewise-linear
// slip crosses zero between them; the point slides each way on its side
// (v_t = 0 on the new boundary, the rule above) and every other point
// keeps its mode. A crossing within kReversalSnap of its segment's length
// of a knot moves to the knot. `mesh`: the knot fractions of the samples'
// trajectory; `knots` gets the new boundaries that are not knots of it
// (fractions, sorted), which the mesh the schedule is imposed on must
// gain. Without a reversal the schedule is returned unchanged.
inline constexpr double kReversalSnap = 0.05;
ContactSchedule SplitSlipReversals(const ContactSchedule& schedule,
                                   const ContactSamples& samples,
                                   const std::vector<double>& mesh,
                                   double slip_threshold,
                                   std::vector<double>* knots);

// A point read as sticking at the horizon's first (last) knot while its
// slip there is above `slip_threshold` [m/s] in magnitude contradicts the
// state there, which a task may fix (a push that starts the feet sliding):
// it slides over the first (last) segment instead, in its slip's
// direction, and comes to rest at the segment's other knot (the boundary
// rule above). The first (last) phase splits there when it is longer than
// that segment. `mesh`: the knot fractions of the samples' trajectory
// (every boundary is one of them). Otherwise the schedule is returned
// unchanged.
ContactSchedule SlideWhereTheEndsSlip(const ContactSchedule& schedule,
                                      const ContactSamples& samples,
                                      const std::vector<double>& mesh,
                                      double slip_threshold);

// schedule.csv: one row per phase, phase, t_start [s], t_end [s] (times of
// the fractions over `duration` [s]), then mode.<point> per contact.
std::string ScheduleCsv(const ContactSchedule& schedule, double duration);

// The schedule a schedule.csv table holds (the layout above; a user may
// edit one written by a polish): boundaries as fractions of its horizon,
// the last phase's t_end [s], returned in `horizon`; contacts in column
// order. Throws InputError naming the table's source, line and column for
// a missing column, a phase column that is not 0, 1, ..., a first phase
// not starting at 0 s, a phase not starting where the one before ends
// (within 1e-9 of the horizon) or not longer than 0 s, a mode key that is
// none of flight, sticking, sliding_forward, sliding_backward, or a table
// without a mode column or a row.
ContactSchedule ScheduleFromCsv(const CsvTable& table, double* horizon);

// "5 phases: 0-0.31 s heel_r sticking, ..." style one-line summary: phases
// and switches per contact.
std::string ScheduleSummary(const ContactSchedule& schedule);

}  // namespace workbench

#endif  // WORKBENCH_CONTACT_CONTACT_SCHEDULE_H_
