#include "workbench/plots/contact_modes.h"

#include <cmath>
#include <stdexcept>

#include "workbench/common/name_table.h"

namespace workbench::plots {

const char* ContactModeName(ContactMode mode) {
  static const NameTable<ContactMode> names(
      {{ContactMode::kFlight, "in flight"},
       {ContactMode::kSticking, "in contact (sticking)"},
       {ContactMode::kSliding, "sliding"}});
  return names.Name(mode, "in flight");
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
    const double start = i == 0 ? times[0] : 0.5 * (times[i - 1] + times[i]);
    const double end =
        i + 1 == n ? times[n - 1] : 0.5 * (times[i] + times[i + 1]);
    if (!spans.empty() && spans.back().mode == mode) {
      spans.back().t_end = end;
    } else {
      spans.push_back({start, end, mode});
    }
  }
  return spans;
}

}  // namespace workbench::plots
