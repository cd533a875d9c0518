#ifndef WORKBENCH_TASK_NLP_SIZE_ESTIMATE_H_
#define WORKBENCH_TASK_NLP_SIZE_ESTIMATE_H_

// The size of a task's NLP estimated from the model's sizes, the knot count
// and the scheme alone, without building the transcription, so that a mesh
// that cannot fit in memory is refused in microseconds instead of being
// allocated (`workbench solve`, `refine`, `study` and the task-file loader).

#include <cstdint>
#include <string>

#include "workbench/model/dynamics_model.h"
#include "workbench/task/task.h"

namespace workbench {

struct NlpSizeEstimate {
  int64_t points = 0;     // mesh points with variables (knots included)
  int64_t variables = 0;  // NLP variables
  int64_t constraints = 0;
  int64_t jacobian_nonzeros = 0;
  int64_t hessian_nonzeros = 0;  // lower triangle
  // What the NLP, Ipopt's KKT matrix and its sparse factorization need at
  // the peak [bytes], a rough upper estimate.
  double memory_bytes = 0.0;
};

// The estimate for `knots` knots of `scheme` at Radau degree `degree` (1 for
// fixed schemes) on `model` with `enabled_contacts` contact points. An
// unknown scheme gives the estimate of the trapezoid.
NlpSizeEstimate EstimateNlpSize(const DynamicsModel& model,
                                const std::string& scheme, int degree,
                                int64_t knots, int enabled_contacts);

// The memory a solve may use [bytes]: $WORKBENCH_MEMORY_LIMIT_MB when set
// to a positive number, else the machine's physical memory.
double NlpMemoryLimitBytes();

// "1.2 GB", "850 MB", ...
std::string FormatBytes(double bytes);

// Throws InputError naming `source` and `key` ("FILE:LINE: key 'KEY':
// expected ...", line <= 0 omitted) when the estimate for `knots` exceeds
// NlpMemoryLimitBytes(): the message names the knots, scheme, model, the
// estimated variables, nonzeros and memory, and the limit.
void CheckNlpFitsInMemory(const DynamicsModel& model, const std::string& scheme,
                          int degree, int64_t knots, int enabled_contacts,
                          const std::string& source, int line,
                          const std::string& key);

// The contact points of `task`'s model its contact options leave enabled.
int EnabledContactCount(const TaskSpec& task);

// CheckNlpFitsInMemory for each of `task`'s knot counts with its scheme,
// degree and enabled contacts.
void CheckTaskFitsInMemory(const TaskSpec& task, const std::string& source,
                           int line, const std::string& key);

}  // namespace workbench

#endif  // WORKBENCH_TASK_NLP_SIZE_ESTIMATE_H_
