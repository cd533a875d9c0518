#ifndef PLOTS_CONTACT_MODES_H_
#define PLOTS_CONTACT_MODES_H_

// Contact mode of each contact point over time (thesis Fig. 5.1b), read
// from the gap phi [m], normal force lambda_perp [N] and slip velocity
// J_par qdot [m/s] of a solution (trajectory.csv columns gap.<point>,
// lambda_n.<point>, slip.<point>).
//
// A point is in contact when it touches the floor (phi <= gap threshold)
// or the floor pushes it (lambda_perp >= force threshold). The force test
// matters for the thesis's shifted pairing (eq. 4.3.1g: the force at a
// knot is complementary to the gap at the next knot, so a loaded point may
// still be above the floor at its own knot). A point in contact slides
// when |slip| exceeds the slip threshold, else it sticks. Every other
// point is in flight. NaN values fail every test (a NaN gap and force read
// as flight, a NaN slip as sticking).

#include <string>
#include <vector>

namespace workbench::plots {

enum class ContactMode { kFlight, kSticking, kSliding };

// "in flight", "in contact (sticking)", "sliding".
const char* ContactModeName(ContactMode mode);

struct ContactModeThresholds {
  double gap = 1e-3;          // m
  double normal_force = 1.0;  // N
  double slip_speed = 1e-2;   // m/s
};

ContactMode ClassifyContactMode(double gap, double normal_force, double slip,
                                const ContactModeThresholds& thresholds);

// A time interval of one mode.
struct ContactModeSpan {
  double t_start = 0.0, t_end = 0.0;  // s
  ContactMode mode = ContactMode::kFlight;
};

// The modes of one point at `times` (sorted) as spans: the mode of sample
// i holds from the midpoint with sample i-1 to the midpoint with sample
// i+1 (from the first time, to the last); neighbouring spans of the same
// mode are merged. All vectors have the size of `times`.
std::vector<ContactModeSpan> ContactModeSpans(
    const std::vector<double>& times, const std::vector<double>& gaps,
    const std::vector<double>& normal_forces, const std::vector<double>& slips,
    const ContactModeThresholds& thresholds);

}  // namespace workbench::plots

#endif  // PLOTS_CONTACT_MODES_H_
