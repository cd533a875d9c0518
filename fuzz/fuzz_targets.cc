#include "fuzz/fuzz_targets.h"

namespace workbench::fuzz {

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {
      {"model_toml", ReadModelToml},
      {"task_toml", ReadTaskToml},
      {"study_toml", ReadStudyToml},
      {"trajectory_csv", ReadTrajectoryCsv},
      {"multipliers_csv", ReadMultipliersCsv},
      {"summary_json", ReadSummaryJson},
      {"pi_expression", ReadPiExpression},
  };
  return targets;
}

}  // namespace workbench::fuzz
