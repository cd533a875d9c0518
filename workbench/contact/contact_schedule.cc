#include "workbench/contact/contact_schedule.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "workbench/common/input_error.h"
#include "workbench/common/name_table.h"
#include "workbench/common/number_format.h"

namespace workbench {
namespace {

const NameTable<ScheduledMode>& ScheduledModeKeys() {
  static const NameTable<ScheduledMode> keys(
      {{ScheduledMode::kFlight, "flight"},
       {ScheduledMode::kSticking, "sticking"},
       {ScheduledMode::kSlidingForward, "sliding_forward"},
       {ScheduledMode::kSlidingBackward, "sliding_backward"}});
  return keys;
}

bool InContact(ScheduledMode mode) { return mode != ScheduledMode::kFlight; }

// True when `fraction` is a knot of `mesh` (within the boundary tolerance).
bool IsKnot(const std::vector<double>& mesh, double fraction) {
  return std::any_of(mesh.begin(), mesh.end(), [&](double knot) {
    return std::abs(knot - fraction) <= kScheduleBoundaryTolerance;
  });
}

// The mode of a boundary point between phases of modes `before` and
// `after`: in contact over flight, sticking over sliding (and between
// opposite slips, which pass through v_t = 0).
ScheduledMode BoundaryMode(ScheduledMode before, ScheduledMode after) {
  if (!InContact(before)) return after;
  if (!InContact(after)) return before;
  return before == after ? before : ScheduledMode::kSticking;
}

// Integral of the piecewise-linear slip velocity of `point` over samples
// [first, last] (m).
double SlipIntegral(const ContactSamples& samples, int point, int first,
                    int last) {
  double integral = 0.0;
  for (int i = first; i < last; ++i) {
    integral += 0.5 * (samples.times[i + 1] - samples.times[i]) *
                (samples.slips[point][i] + samples.slips[point][i + 1]);
  }
  return integral;
}

}  // namespace

const char* ScheduledModeKey(ScheduledMode mode) {
  return ScheduledModeKeys().Name(mode, "flight");
}

std::optional<ScheduledMode> ScheduledModeFromKey(const std::string& key) {
  return ScheduledModeKeys().Find(key);
}

int PhaseAtFraction(const ContactSchedule& schedule, double fraction) {
  // The last phase starting at or before the fraction.
  int phase = 0;
  while (phase + 1 < schedule.phases() &&
         fraction >=
             schedule.boundaries[phase + 1] - kScheduleBoundaryTolerance) {
    ++phase;
  }
  return phase;
}

bool IsInteriorBoundary(const ContactSchedule& schedule, double fraction) {
  const std::vector<double>& b = schedule.boundaries;
  for (size_t p = 1; p + 1 < b.size(); ++p) {
    if (std::abs(fraction - b[p]) <= kScheduleBoundaryTolerance) return true;
  }
  return false;
}

bool IsImpactKnot(const ContactSchedule& schedule, double fraction) {
  if (!schedule.plastic_impacts || !IsInteriorBoundary(schedule, fraction)) {
    return false;
  }
  const int phase = PhaseAtFraction(schedule, fraction);
  for (size_t c = 0; c < schedule.contacts.size(); ++c) {
    if (!InContact(schedule.modes[phase - 1][c]) &&
        InContact(schedule.modes[phase][c])) {
      return true;
    }
  }
  return false;
}

PointContactMode ModeAtFraction(const ContactSchedule& schedule, int contact,
                                double fraction, BoundarySide side) {
  const int phase = PhaseAtFraction(schedule, fraction);
  PointContactMode point;
  point.mode = point.state_mode = schedule.modes[phase][contact];
  if (phase == 0 || !IsInteriorBoundary(schedule, fraction)) return point;
  const ScheduledMode before = schedule.modes[phase - 1][contact];
  const ScheduledMode joined = BoundaryMode(before, point.mode);
  point.state_mode = joined;
  switch (side) {
    case BoundarySide::kJoined:
      point.mode = joined;
      break;
    case BoundarySide::kBefore:
      point.mode = point.state_mode = before;
      point.state_rows = false;
      point.velocity_rows = IsImpactKnot(schedule, fraction);
      return point;
    case BoundarySide::kAfter:
      if (IsImpactKnot(schedule, fraction)) {
        // The velocity rows of the later phase only.
        point.state_mode = point.mode;
        point.touchdown = InContact(point.mode);
        return point;
      }
      break;
  }
  point.touchdown = !InContact(before) && InContact(point.mode);
  return point;
}

std::optional<std::string> ScheduleProblem(const ContactSchedule& schedule,
                                           const std::vector<double>& mesh) {
  const std::vector<double>& b = schedule.boundaries;
  if (b.size() < 2 || b.front() != 0.0 || b.back() != 1.0) {
    return "expected phase boundaries from 0 to 1 (fractions t / T)";
  }
  for (size_t p = 1; p < b.size(); ++p) {
    if (!(b[p] > b[p - 1])) return "expected increasing phase boundaries";
  }
  if (schedule.modes.size() + 1 != b.size()) {
    return "expected one row of modes per phase (" +
           std::to_string(b.size() - 1) + "), got " +
           std::to_string(schedule.modes.size());
  }
  for (const std::vector<ScheduledMode>& row : schedule.modes) {
    if (row.size() != schedule.contacts.size()) {
      return "expected one mode per contact point (" +
             std::to_string(schedule.contacts.size()) + ") in every phase";
    }
  }
  const std::set<std::string> names(schedule.contacts.begin(),
                                    schedule.contacts.end());
  if (names.size() != schedule.contacts.size()) {
    return "expected each contact point once";
  }
  for (double boundary : b) {
    if (!IsKnot(mesh, boundary)) {
      return "expected every phase boundary at a knot; " +
             FormatSignificant(boundary, 12) + " (t / T) is not one";
    }
  }
  return std::nullopt;
}

ContactSchedule ScheduleFromModes(const ModeSchedule& modes,
                                  const ContactSamples& samples) {
  ContactSchedule schedule;
  const double t0 = modes.knot_times.front();
  const double span = modes.knot_times.back() - t0;
  for (const ContactPhase& phase : modes.phases) {
    schedule.boundaries.push_back((phase.t_start - t0) / span);
    std::vector<ScheduledMode> row;
    for (size_t c = 0; c < phase.modes.size(); ++c) {
      switch (phase.modes[c]) {
        case ContactMode::kFlight:
          row.push_back(ScheduledMode::kFlight);
          break;
        case ContactMode::kSticking:
          row.push_back(ScheduledMode::kSticking);
          break;
        case ContactMode::kSliding:
          row.push_back(SlipIntegral(samples, static_cast<int>(c),
                                     samples.knot_samples[phase.knot_start],
                                     samples.knot_samples[phase.knot_end]) >=
                                0.0
                            ? ScheduledMode::kSlidingForward
                            : ScheduledMode::kSlidingBackward);
          break;
      }
    }
    schedule.modes.push_back(row);
  }
  schedule.boundaries.push_back(1.0);
  schedule.contacts = samples.names;
  return schedule;
}

namespace {

struct Reversal {
  double fraction = -1.0;  // t / T of the zero crossing
  bool forward_first = true;
};

// The samples of samples[point] inside phase [begin, end] (fractions t /
// T) whose slip is above the threshold in magnitude, in time order.
std::vector<int> SignificantSlipSamples(const ContactSamples& samples,
                                        int point, double begin, double end,
                                        double slip_threshold) {
  const double t0 = samples.times.front();
  const double span = samples.times.back() - t0;
  std::vector<int> significant;
  for (size_t i = 0; i < samples.times.size(); ++i) {
    const double f = (samples.times[i] - t0) / span;
    if (f >= begin - kScheduleBoundaryTolerance &&
        f <= end + kScheduleBoundaryTolerance &&
        std::abs(samples.slips[point][i]) > slip_threshold) {
      significant.push_back(static_cast<int>(i));
    }
  }
  return significant;
}

// The first slip reversal of samples[point] inside phase [begin, end]
// (fractions): the zero of the piecewise-linear slip between the first
// pair of consecutive samples of opposite sign after the first sample of
// significant slip, when a significant sample of the other sign follows.
std::optional<Reversal> FirstReversal(const ContactSamples& samples, int point,
                                      double begin, double end,
                                      double slip_threshold) {
  const std::vector<int> significant =
      SignificantSlipSamples(samples, point, begin, end, slip_threshold);
  const std::vector<double>& slip = samples.slips[point];
  for (int i : significant) {
    const int first = significant.front();
    const bool forward = slip[first] > 0.0;
    if ((slip[i] > 0.0) == forward) continue;
    for (int j = first; j < i; ++j) {
      if ((slip[j + 1] > 0.0) != forward || slip[j + 1] == 0.0) {
        const double s = slip[j] / (slip[j] - slip[j + 1]);
        const double t =
            samples.times[j] + s * (samples.times[j + 1] - samples.times[j]);
        const double t0 = samples.times.front();
        return Reversal{(t - t0) / (samples.times.back() - t0), forward};
      }
    }
  }
  return std::nullopt;
}

// The slip of the first sample of samples[point] in [begin, end]
// (fractions) above the threshold in magnitude, or 0.
double FirstSignificantSlip(const ContactSamples& samples, int point,
                            double begin, double end, double slip_threshold) {
  const std::vector<int> significant =
      SignificantSlipSamples(samples, point, begin, end, slip_threshold);
  return significant.empty() ? 0.0 : samples.slips[point][significant.front()];
}

// The knot of `mesh` within kReversalSnap of its segment's length of
// `fraction` whose slip is below the threshold (already at rest along the
// floor), strictly inside (begin, end), else `fraction`.
double SnapToKnot(const ContactSamples& samples, int point,
                  const std::vector<double>& mesh, double fraction,
                  double begin, double end, double slip_threshold) {
  const auto next = std::upper_bound(mesh.begin(), mesh.end(), fraction);
  if (next == mesh.begin() || next == mesh.end()) return fraction;
  const int b = static_cast<int>(next - mesh.begin());
  const double length = mesh[b] - mesh[b - 1];
  for (int k : {b - 1, b}) {
    const bool near = std::abs(mesh[k] - fraction) <= kReversalSnap * length;
    const bool inside = mesh[k] > begin + kScheduleBoundaryTolerance &&
                        mesh[k] < end - kScheduleBoundaryTolerance;
    const double slip = samples.slips[point][samples.knot_samples[k]];
    if (near && inside && std::abs(slip) <= slip_threshold) return mesh[k];
  }
  return fraction;
}

}  // namespace

ContactSchedule SplitSlipReversals(const ContactSchedule& schedule,
                                   const ContactSamples& samples,
                                   const std::vector<double>& mesh,
                                   double slip_threshold,
                                   std::vector<double>* knots) {
  ContactSchedule split = schedule;
  std::vector<double> added;
  auto sliding = [&](int p, size_t c) {
    return split.modes[p][c] == ScheduledMode::kSlidingForward ||
           split.modes[p][c] == ScheduledMode::kSlidingBackward;
  };
  // Phase p splits at the earliest reversal of any of its sliding points,
  // every sliding point then takes the sign of its first significant
  // sample on each side, and the earlier side is scanned again: each split
  // leaves it one reversal shorter, so the scan moves on.
  for (int p = 0; p < split.phases(); ++p) {
    std::optional<Reversal> earliest;
    int point = -1;
    for (size_t c = 0; c < split.contacts.size(); ++c) {
      if (!sliding(p, c)) continue;
      const std::optional<Reversal> reversal =
          FirstReversal(samples, static_cast<int>(c), split.boundaries[p],
                        split.boundaries[p + 1], slip_threshold);
      if (reversal.has_value() &&
          (!earliest.has_value() || reversal->fraction < earliest->fraction)) {
        earliest = reversal;
        point = static_cast<int>(c);
      }
    }
    if (!earliest.has_value()) continue;
    const double at = SnapToKnot(samples, point, mesh, earliest->fraction,
                                 split.boundaries[p], split.boundaries[p + 1],
                                 slip_threshold);
    if (at <= split.boundaries[p] + kScheduleBoundaryTolerance ||
        at >= split.boundaries[p + 1] - kScheduleBoundaryTolerance) {
      continue;  // a zero on the phase's own boundary: nothing to split
    }
    split.modes.insert(split.modes.begin() + p + 1, split.modes[p]);
    split.boundaries.insert(split.boundaries.begin() + p + 1, at);
    for (int side : {p, p + 1}) {
      for (size_t c = 0; c < split.contacts.size(); ++c) {
        if (!sliding(side, c)) continue;
        const double sign = FirstSignificantSlip(
            samples, static_cast<int>(c), split.boundaries[side],
            split.boundaries[side + 1], slip_threshold);
        if (sign > 0.0) split.modes[side][c] = ScheduledMode::kSlidingForward;
        if (sign < 0.0) split.modes[side][c] = ScheduledMode::kSlidingBackward;
      }
    }
    if (!IsKnot(mesh, at)) added.push_back(at);
    --p;  // the earlier side again
  }
  std::sort(added.begin(), added.end());
  if (knots != nullptr) *knots = added;
  return split;
}

ContactSchedule SlideWhereTheEndsSlip(const ContactSchedule& schedule,
                                      const ContactSamples& samples,
                                      const std::vector<double>& mesh,
                                      double slip_threshold) {
  ContactSchedule slid = schedule;
  if (mesh.size() < 2 || samples.times.empty()) return slid;
  for (const bool first : {true, false}) {
    const size_t sample = first ? 0 : samples.times.size() - 1;
    const int phase = first ? 0 : slid.phases() - 1;
    std::vector<size_t> slipping;
    for (size_t c = 0; c < slid.contacts.size(); ++c) {
      if (slid.modes[phase][c] == ScheduledMode::kSticking &&
          std::abs(samples.slips[c][sample]) > slip_threshold) {
        slipping.push_back(c);
      }
    }
    if (slipping.empty()) continue;
    // The end segment's other knot, and whether the end phase is longer.
    const double knot = first ? mesh[1] : mesh[mesh.size() - 2];
    const double inner =
        first ? slid.boundaries[1] : slid.boundaries[slid.phases() - 1];
    if (std::abs(inner - knot) > kScheduleBoundaryTolerance) {
      if (first) {
        slid.modes.insert(slid.modes.begin(), slid.modes.front());
        slid.boundaries.insert(slid.boundaries.begin() + 1, knot);
      } else {
        slid.modes.push_back(slid.modes.back());
        slid.boundaries.insert(slid.boundaries.end() - 1, knot);
      }
    }
    const int end_phase = first ? 0 : slid.phases() - 1;
    for (size_t c : slipping) {
      slid.modes[end_phase][c] = samples.slips[c][sample] > 0.0
                                     ? ScheduledMode::kSlidingForward
                                     : ScheduledMode::kSlidingBackward;
    }
  }
  return slid;
}

std::string ScheduleCsv(const ContactSchedule& schedule, double duration) {
  std::string csv = "phase,t_start [s],t_end [s]";
  for (const std::string& name : schedule.contacts) csv += ",mode." + name;
  csv += "\n";
  for (int p = 0; p < schedule.phases(); ++p) {
    csv += std::to_string(p) + "," +
           FormatSignificant(schedule.boundaries[p] * duration, 12) + "," +
           FormatSignificant(schedule.boundaries[p + 1] * duration, 12);
    for (ScheduledMode mode : schedule.modes[p]) {
      csv += std::string(",") + ScheduledModeKey(mode);
    }
    csv += "\n";
  }
  return csv;
}

ContactSchedule ScheduleFromCsv(const CsvTable& table, double* horizon) {
  const std::string& source = table.source();
  if (table.rows() == 0) {
    ThrowInputError(source, 0, "phase", "expected one row per phase");
  }
  const std::vector<double>& phase = table.FiniteNumbers("phase");
  const std::vector<double>& start = table.FiniteNumbers("t_start");
  const std::vector<double>& end = table.FiniteNumbers("t_end");
  ContactSchedule schedule;
  const std::vector<std::string> columns = table.NamesWithPrefix("mode.");
  if (columns.empty()) {
    ThrowInputError(source, 0, "mode.<point>",
                    "expected a mode column per contact point");
  }
  for (const std::string& column : columns) {
    schedule.contacts.push_back(column.substr(5));
  }
  const int phases = table.rows();
  const double total = end.back();
  const double tolerance = 1e-9 * std::max(std::abs(total), 1.0);
  for (int p = 0; p < phases; ++p) {
    const int line = table.line(p);
    if (phase[p] != p) {
      ThrowInputError(source, line, "phase",
                      "expected phases numbered 0, 1, ... in order, got " +
                          FormatSignificant(phase[p], 12));
    }
    const double expected_start = p == 0 ? 0.0 : end[p - 1];
    if (std::abs(start[p] - expected_start) > tolerance) {
      ThrowInputError(
          source, line, "t_start",
          "expected " + FormatSignificant(expected_start, 12) + " s (" +
              (p == 0 ? "the horizon's start" : "the end of the phase before") +
              "), got " + FormatSignificant(start[p], 12));
    }
    if (!(end[p] > expected_start + tolerance)) {
      ThrowInputError(source, line, "t_end",
                      "expected a time after t_start, got " +
                          FormatSignificant(end[p], 12));
    }
  }
  for (int p = 0; p <= phases; ++p) {
    schedule.boundaries.push_back(p == 0        ? 0.0
                                  : p == phases ? 1.0
                                                : end[p - 1] / total);
  }
  schedule.modes.assign(phases, {});
  for (const std::string& column : columns) {
    const std::vector<std::string> keys = table.Text(column);
    for (int p = 0; p < phases; ++p) {
      const std::optional<ScheduledMode> mode = ScheduledModeFromKey(keys[p]);
      if (!mode.has_value()) {
        ThrowInputError(source, table.line(p), column,
                        "expected flight, sticking, sliding_forward or "
                        "sliding_backward, got '" +
                            keys[p] + "'");
      }
      schedule.modes[p].push_back(*mode);
    }
  }
  *horizon = total;
  return schedule;
}

std::string ScheduleSummary(const ContactSchedule& schedule) {
  std::string text = std::to_string(schedule.phases()) + " phases";
  std::string switches;
  for (size_t c = 0; c < schedule.contacts.size(); ++c) {
    int count = 0;
    for (int p = 1; p < schedule.phases(); ++p) {
      count += schedule.modes[p][c] != schedule.modes[p - 1][c];
    }
    if (count == 0) continue;
    switches += (switches.empty() ? "" : ", ") + schedule.contacts[c] + " " +
                std::to_string(count);
  }
  if (!switches.empty()) text += "; switches per point: " + switches;
  return text;
}

}  // namespace workbench
