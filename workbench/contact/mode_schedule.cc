#include "workbench/contact/mode_schedule.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>
#include <utility>

#include "workbench/common/input_error.h"
#include "workbench/common/name_table.h"

namespace workbench {
namespace {

constexpr double kTieTolerance = 1e-9;  // of the segment length or horizon

// The interval [s] sample i holds its mode: from the midpoint with sample
// i - 1 to the midpoint with sample i + 1, clipped to [times[first],
// times[last]].
std::pair<double, double> HeldInterval(const std::vector<double>& times, int i,
                                       int first, int last) {
  return {i <= first ? times[first] : 0.5 * (times[i - 1] + times[i]),
          i >= last ? times[last] : 0.5 * (times[i] + times[i + 1])};
}

// The held time [s] of every sample over the whole horizon.
std::vector<double> HeldTimes(const std::vector<double>& times) {
  const int last = static_cast<int>(times.size()) - 1;
  std::vector<double> held;
  for (int i = 0; i <= last; ++i) {
    const auto [start, end] = HeldInterval(times, i, 0, last);
    held.push_back(end - start);
  }
  return held;
}

// A run of consecutive items (samples or segments) of one mode.
struct ModeRun {
  int first = 0, last = 0;  // item indices, inclusive
  double length = 0.0;      // s
  ContactMode mode = ContactMode::kFlight;
};

std::vector<ModeRun> Runs(const std::vector<ContactMode>& modes,
                          const std::vector<double>& lengths) {
  std::vector<ModeRun> runs;
  for (int i = 0; i < static_cast<int>(modes.size()); ++i) {
    if (!runs.empty() && runs.back().mode == modes[i]) {
      runs.back().last = i;
      runs.back().length += lengths[i];
    } else {
      runs.push_back({i, i, lengths[i], modes[i]});
    }
  }
  return runs;
}

// Rule A of the header on `modes` (items of `lengths` [s]); returns the
// number of runs absorbed.
int AbsorbFlickerRuns(const std::vector<double>& lengths, double tolerance,
                      const std::function<bool(const ModeRun&)>& is_flicker,
                      std::vector<ContactMode>* modes) {
  int absorbed = 0;
  while (true) {
    const std::vector<ModeRun> runs = Runs(*modes, lengths);
    if (runs.size() < 2) break;
    int shortest = -1;
    for (int r = 0; r < static_cast<int>(runs.size()); ++r) {
      if (!is_flicker(runs[r])) continue;
      if (shortest < 0 || runs[r].length < runs[shortest].length - tolerance) {
        shortest = r;
      }
    }
    if (shortest < 0) break;
    const ModeRun& run = runs[shortest];
    const ModeRun* before = shortest > 0 ? &runs[shortest - 1] : nullptr;
    const ModeRun* after = shortest + 1 < static_cast<int>(runs.size())
                               ? &runs[shortest + 1]
                               : nullptr;
    ContactMode mode;
    if (before == nullptr) {
      mode = after->mode;
    } else if (after == nullptr || before->mode == after->mode) {
      mode = before->mode;
    } else {
      // A flicker between sticking and sliding stays in contact, one
      // between the two contact modes and flight stays what it was.
      const bool touching = run.mode != ContactMode::kFlight;
      const bool before_same =
          (before->mode != ContactMode::kFlight) == touching;
      const bool after_same = (after->mode != ContactMode::kFlight) == touching;
      if (before_same != after_same) {
        mode = before_same ? before->mode : after->mode;
      } else {
        mode = after->length > before->length + tolerance ? after->mode
                                                          : before->mode;
      }
    }
    std::fill(modes->begin() + run.first, modes->begin() + run.last + 1, mode);
    ++absorbed;
  }
  return absorbed;
}

void CheckLayout(const ContactSamples& s, const ModeScheduleOptions& options) {
  const size_t n = s.times.size();
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("BuildModeSchedule: " + what);
  };
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.times[i]) || (i > 0 && s.times[i] < s.times[i - 1])) {
      fail("expected finite times in nondecreasing order");
    }
  }
  if (s.knot_samples.size() < 2) fail("expected at least two knots");
  if (s.knot_samples.front() != 0 ||
      s.knot_samples.back() != static_cast<int>(n) - 1) {
    fail("expected the first and last samples to be knots");
  }
  for (size_t k = 1; k < s.knot_samples.size(); ++k) {
    if (s.knot_samples[k] <= s.knot_samples[k - 1]) {
      fail("expected knot sample indices increasing");
    }
    if (!(s.times[s.knot_samples[k]] > s.times[s.knot_samples[k - 1]])) {
      fail("expected knot times increasing");
    }
  }
  const size_t points = s.names.size();
  if (s.gaps.size() != points || s.normal_forces.size() != points ||
      s.slips.size() != points) {
    fail("expected gaps, normal forces and slips for every contact point");
  }
  for (size_t c = 0; c < points; ++c) {
    if (s.gaps[c].size() != n || s.normal_forces[c].size() != n ||
        s.slips[c].size() != n) {
      fail("expected one value per sample for contact point " + s.names[c]);
    }
  }
  if (!std::isfinite(options.min_run_duration) ||
      options.min_run_duration < 0) {
    fail("expected a finite min_run_duration >= 0 s");
  }
}

// Step 3: the segment's mode by held time inside it, ties as the header
// states.
ContactMode SegmentMode(const ContactSamples& s, int segment,
                        const std::vector<ContactMode>& sample_modes,
                        const std::vector<double>& normal_forces,
                        double force_threshold, bool force_at_next_gap) {
  const int a = s.knot_samples[segment], b = s.knot_samples[segment + 1];
  const std::vector<double>& t = s.times;
  std::array<double, 3> held = {0.0, 0.0, 0.0};  // per ContactMode
  bool pushed = false;
  for (int i = a; i <= b; ++i) {
    const auto [start, end] = HeldInterval(t, i, a, b);
    held[static_cast<int>(sample_modes[i])] += end - start;
    pushed = pushed || normal_forces[i] >= force_threshold;
  }
  const double tolerance = kTieTolerance * (t[b] - t[a]);
  const double largest = *std::max_element(held.begin(), held.end());
  const std::array<ContactMode, 3> pushed_order = {
      ContactMode::kSliding, ContactMode::kSticking, ContactMode::kFlight};
  const std::array<ContactMode, 3> free_order = {
      ContactMode::kFlight, ContactMode::kSliding, ContactMode::kSticking};
  for (ContactMode mode :
       pushed && !force_at_next_gap ? pushed_order : free_order) {
    if (held[static_cast<int>(mode)] >= largest - tolerance) return mode;
  }
  return ContactMode::kFlight;  // not reached
}

PointModeSchedule SchedulePoint(const ContactSamples& s, int point,
                                const ModeScheduleOptions& options,
                                const std::vector<double>& held_times) {
  const ContactModeThresholds& th = options.thresholds;
  const int n = static_cast<int>(s.times.size());
  const int segments = static_cast<int>(s.knot_samples.size()) - 1;
  const double tolerance = kTieTolerance * (s.times.back() - s.times.front());
  PointModeSchedule schedule;
  schedule.name = s.names[point];
  const std::vector<double>& forces = s.normal_forces[point];
  for (int i = 0; i < n; ++i) {
    double force = forces[i];
    if (options.force_at_next_gap && i > 0) {
      force = i + 1 < n ? forces[i - 1] : std::max(forces[i - 1], forces[i]);
    }
    schedule.sample_modes.push_back(
        ClassifyContactMode(s.gaps[point][i], force, s.slips[point][i], th));
  }
  // Step 2: runs holding no complete segment.
  std::vector<ContactMode> modes = schedule.sample_modes;
  schedule.absorbed_sample_runs = AbsorbFlickerRuns(
      held_times, tolerance,
      [&](const ModeRun& run) {
        for (int seg = 0; seg < segments; ++seg) {
          if (s.knot_samples[seg] >= run.first &&
              s.knot_samples[seg + 1] <= run.last) {
            return false;
          }
        }
        return true;
      },
      &modes);
  // Step 3.
  std::vector<double> segment_lengths;
  for (int seg = 0; seg < segments; ++seg) {
    schedule.segment_modes.push_back(SegmentMode(
        s, seg, modes, forces, th.normal_force, options.force_at_next_gap));
    segment_lengths.push_back(s.times[s.knot_samples[seg + 1]] -
                              s.times[s.knot_samples[seg]]);
  }
  // Step 4.
  schedule.absorbed_segment_runs = AbsorbFlickerRuns(
      segment_lengths, tolerance,
      [&](const ModeRun& run) {
        return run.length < options.min_run_duration - tolerance;
      },
      &schedule.segment_modes);
  // Step 5.
  for (int seg = 1; seg < segments; ++seg) {
    const ContactMode from = schedule.segment_modes[seg - 1];
    const ContactMode to = schedule.segment_modes[seg];
    if (from != to) {
      schedule.switches.push_back(
          {seg, s.times[s.knot_samples[seg]], from, to});
    }
  }
  return schedule;
}

}  // namespace

const char* ContactModeName(ContactMode mode) {
  static const NameTable<ContactMode> names(
      {{ContactMode::kFlight, "in flight"},
       {ContactMode::kSticking, "in contact (sticking)"},
       {ContactMode::kSliding, "sliding"}});
  return names.Name(mode, "in flight");
}

const char* ContactModeKey(ContactMode mode) {
  static const NameTable<ContactMode> keys(
      {{ContactMode::kFlight, "flight"},
       {ContactMode::kSticking, "sticking"},
       {ContactMode::kSliding, "sliding"}});
  return keys.Name(mode, "flight");
}

ContactMode ClassifyContactMode(double gap, double normal_force, double slip,
                                const ContactModeThresholds& thresholds) {
  const bool touching =
      gap <= thresholds.gap || normal_force >= thresholds.normal_force;
  if (!touching) return ContactMode::kFlight;
  return std::abs(slip) > thresholds.slip_speed ? ContactMode::kSliding
                                                : ContactMode::kSticking;
}

std::vector<ContactModeSpan> ContactModeSpans(
    const std::vector<double>& times, const std::vector<double>& gaps,
    const std::vector<double>& normal_forces, const std::vector<double>& slips,
    const ContactModeThresholds& thresholds) {
  const size_t n = times.size();
  if (gaps.size() != n || normal_forces.size() != n || slips.size() != n) {
    throw std::invalid_argument("ContactModeSpans: vectors of unequal size");
  }
  std::vector<ContactModeSpan> spans;
  for (size_t i = 0; i < n; ++i) {
    const ContactMode mode =
        ClassifyContactMode(gaps[i], normal_forces[i], slips[i], thresholds);
    const auto [start, end] =
        HeldInterval(times, static_cast<int>(i), 0, static_cast<int>(n) - 1);
    if (!spans.empty() && spans.back().mode == mode) {
      spans.back().t_end = end;
    } else {
      spans.push_back({start, end, mode});
    }
  }
  return spans;
}

ContactSamples ReadContactSamples(const CsvTable& trajectory) {
  const std::string& source = trajectory.source();
  ContactSamples samples;
  const std::vector<double>& times = trajectory.FiniteNumbers("t");
  const std::vector<std::string> kinds = trajectory.Text("point");
  const int rows = trajectory.rows();
  std::vector<int> kept;  // rows that are samples
  for (int row = 0; row < rows; ++row) {
    const int line = trajectory.line(row);
    if (kinds[row] != "knot" && kinds[row] != "collocation") {
      ThrowInputError(
          source, line, "point",
          "expected 'knot' or 'collocation', got '" + kinds[row] + "'");
    }
    // The end copy of a phase boundary knot (an interior knot row followed
    // by a knot row at the same time): the later copy, where the next phase
    // starts, stands for the knot.
    if (row > 0 && row + 2 < rows && kinds[row] == "knot" &&
        kinds[row + 1] == "knot" && times[row + 1] == times[row]) {
      continue;
    }
    if (!kept.empty() && !(times[row] > times[kept.back()])) {
      ThrowInputError(source, line, "t",
                      "expected times increasing along the rows");
    }
    if (kinds[row] == "knot") {
      samples.knot_samples.push_back(static_cast<int>(kept.size()));
    }
    kept.push_back(row);
    samples.times.push_back(times[row]);
  }
  if (rows < 2 || kinds.front() != "knot" || kinds.back() != "knot") {
    ThrowInputError(source, 0, "point",
                    "expected at least two rows, the first and the last "
                    "of them knots");
  }
  auto sampled = [&](const std::vector<double>& column) {
    std::vector<double> values;
    for (int row : kept) values.push_back(column[row]);
    return values;
  };
  for (const std::string& column : trajectory.NamesWithPrefix("gap.")) {
    const std::string name = column.substr(4);
    samples.names.push_back(name);
    samples.gaps.push_back(sampled(trajectory.Numbers(column)));
    samples.normal_forces.push_back(
        sampled(trajectory.Numbers("lambda_n." + name)));
    samples.slips.push_back(sampled(trajectory.Numbers("slip." + name)));
  }
  return samples;
}

ModeSchedule BuildModeSchedule(const ContactSamples& samples,
                               const ModeScheduleOptions& options) {
  CheckLayout(samples, options);
  ModeSchedule schedule;
  for (int index : samples.knot_samples) {
    schedule.knot_times.push_back(samples.times[index]);
  }
  const std::vector<double> held = HeldTimes(samples.times);
  std::set<int> boundaries = {
      0, static_cast<int>(samples.knot_samples.size()) - 1};
  for (int c = 0; c < static_cast<int>(samples.names.size()); ++c) {
    schedule.points.push_back(SchedulePoint(samples, c, options, held));
    for (const ModeSwitch& s : schedule.points.back().switches) {
      boundaries.insert(s.knot);
    }
  }
  for (auto it = boundaries.begin(); std::next(it) != boundaries.end(); ++it) {
    ContactPhase phase;
    phase.knot_start = *it;
    phase.knot_end = *std::next(it);
    phase.t_start = schedule.knot_times[phase.knot_start];
    phase.t_end = schedule.knot_times[phase.knot_end];
    for (const PointModeSchedule& point : schedule.points) {
      phase.modes.push_back(point.segment_modes[phase.knot_start]);
    }
    schedule.phases.push_back(std::move(phase));
  }
  return schedule;
}

}  // namespace workbench
