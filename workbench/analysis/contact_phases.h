#ifndef WORKBENCH_ANALYSIS_CONTACT_PHASES_H_
#define WORKBENCH_ANALYSIS_CONTACT_PHASES_H_

// The contact phases of a result folder (the mode schedule of
// workbench/contact/mode_schedule.h, read from its trajectory.csv) and
// their file, phases.csv: one row per phase with
//   phase (0, 1, ...), t_start [s], t_end [s], knot_start, knot_end,
//   mode.<point> (flight | sticking | sliding) per contact point in model
//   order.

#include <filesystem>
#include <string>

#include "workbench/contact/mode_schedule.h"

namespace workbench {

// The schedule of DIRECTORY/trajectory.csv. Throws InputError naming the
// file (line, column) when it cannot be read or breaks its schema.
ModeSchedule ResultModeSchedule(const std::filesystem::path& directory,
                                const ModeScheduleOptions& options);

// phases.csv text.
std::string PhasesCsv(const ModeSchedule& schedule);

// "7 phases; switches per point: heel_r 2, toe_r 2; flicker runs absorbed:
// 3 within one segment, 1 shorter than 0.05 s" (the last part only for a
// positive minimum run duration).
std::string ModeScheduleSummary(const ModeSchedule& schedule,
                                const ModeScheduleOptions& options);

// Writes DIRECTORY/phases.csv atomically; returns its path.
std::string WritePhasesFile(const ModeSchedule& schedule,
                            const std::filesystem::path& directory);

}  // namespace workbench

#endif  // WORKBENCH_ANALYSIS_CONTACT_PHASES_H_
