#ifndef MESHREFINE_REFINEMENT_STRATEGY_NAMES_H_
#define MESHREFINE_REFINEMENT_STRATEGY_NAMES_H_

// The names of the mesh refinement strategies, in the order help texts list
// them; FindRefinementStrategy (refinement_strategy.h) builds one strategy
// per name. A leaf header of its own, so that the task file reader
// (workbench/task/task_file.cc) checks a [refine] strategy against the
// refinement's own list without depending on the refine loop.

#include <string>
#include <vector>

namespace workbench::meshrefine {

inline std::vector<std::string> RefinementStrategyNames() {
  return {"uniform", "h", "hp"};
}

}  // namespace workbench::meshrefine

#endif  // MESHREFINE_REFINEMENT_STRATEGY_NAMES_H_
