#include "workbench/analysis/contact_phases.h"

#include <cstdio>
#include <vector>

#include "workbench/common/file_output.h"
#include "workbench/io/csv_table.h"

namespace workbench {

ModeSchedule ResultModeSchedule(const std::filesystem::path& directory,
                                const ModeScheduleOptions& options) {
  const CsvTable table = CsvTable::Read(directory / "trajectory.csv");
  return BuildModeSchedule(ReadContactSamples(table), options);
}

std::string PhasesCsv(const ModeSchedule& schedule) {
  std::vector<std::string> header = {"phase", "t_start [s]", "t_end [s]",
                                     "knot_start", "knot_end"};
  for (const PointModeSchedule& point : schedule.points) {
    header.push_back("mode." + point.name);
  }
  std::string text = CsvLine(header);
  for (size_t p = 0; p < schedule.phases.size(); ++p) {
    const ContactPhase& phase = schedule.phases[p];
    std::vector<std::string> row = {
        std::to_string(p), FormatCsvNumber(phase.t_start),
        FormatCsvNumber(phase.t_end), std::to_string(phase.knot_start),
        std::to_string(phase.knot_end)};
    for (ContactMode mode : phase.modes) row.push_back(ContactModeKey(mode));
    text += CsvLine(row);
  }
  return text;
}

std::string ModeScheduleSummary(const ModeSchedule& schedule,
                                const ModeScheduleOptions& options) {
  std::string text = std::to_string(schedule.phases.size()) +
                     (schedule.phases.size() == 1 ? " phase" : " phases");
  if (schedule.points.empty()) return text + " (no contact points)";
  text += "; switches per point:";
  int short_sample_runs = 0, short_segment_runs = 0;
  for (size_t c = 0; c < schedule.points.size(); ++c) {
    const PointModeSchedule& point = schedule.points[c];
    text += (c == 0 ? " " : ", ") + point.name + " " +
            std::to_string(point.switches.size());
    short_sample_runs += point.absorbed_sample_runs;
    short_segment_runs += point.absorbed_segment_runs;
  }
  text += "; flicker runs absorbed: " + std::to_string(short_sample_runs) +
          " within one segment";
  if (options.min_run_duration > 0) {
    char duration[32];
    std::snprintf(duration, sizeof(duration), "%g s", options.min_run_duration);
    text +=
        ", " + std::to_string(short_segment_runs) + " shorter than " + duration;
  }
  return text;
}

std::string WritePhasesFile(const ModeSchedule& schedule,
                            const std::filesystem::path& directory) {
  const std::filesystem::path path = directory / "phases.csv";
  WriteFileAtomically(path, PhasesCsv(schedule));
  return path.string();
}

}  // namespace workbench
