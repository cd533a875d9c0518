#include "workbench/task/nlp_size_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/input_error.h"

namespace workbench {
namespace {

// Bytes per nonzero of a sparse matrix held as triplets (value and two
// 32-bit indices) [B].
constexpr double kBytesPerNonzero = 16.0;
// Copies of the derivative nonzeros alive at the peak: the NLP's values and
// structure, Ipopt's KKT matrix, and the fill-in of its sparse LDL^T
// factorization (MUMPS or MA27, several times the KKT nonzeros on banded
// collocation problems).
constexpr double kNonzeroCopies = 12.0;
// Dense vectors of length variables + constraints Ipopt keeps (iterates,
// steps, multipliers, scalings, bounds, the workbench's own copies).
constexpr double kDenseVectors = 40.0;

}  // namespace

NlpSizeEstimate EstimateNlpSize(const DynamicsModel& model,
                                const std::string& scheme, int degree,
                                int64_t knots, int enabled_contacts) {
  const std::shared_ptr<const CollocationScheme> found = FindScheme(scheme);
  const std::shared_ptr<const CollocationScheme> used =
      found ? found : FindScheme("trapezoidal");
  const int clamped_degree =
      std::clamp(degree, used->min_degree(), used->max_degree());
  const std::vector<CollocationPoint> layout = used->Points(clamped_degree);
  // Per segment: its points but the shared last knot.
  int64_t points_with_state = 0, collocated = 0;
  for (size_t i = 0; i + 1 < layout.size(); ++i) {
    points_with_state += layout[i].has_state ? 1 : 0;
    collocated += layout[i].collocated ? 1 : 0;
  }
  const int64_t segments = std::max<int64_t>(knots - 1, 1);
  const int64_t segment_points = static_cast<int64_t>(layout.size()) - 1;

  const int64_t nx = model.state_size();
  const int64_t nq = model.position_size();
  const int64_t na = nq > 0 ? nx - nq : nx;  // free part of xdot
  const int64_t nu = model.control_size();
  const int64_t nc = enabled_contacts;
  const int64_t contact_width = 4 * nc;  // normal, tangential pair, slip
  const int64_t inputs = nx + nu + contact_width + na;  // of one point

  NlpSizeEstimate e;
  e.points = segments * segment_points + 1;
  const int64_t state_points = segments * points_with_state + 1;
  const int64_t collocated_points = segments * collocated + 1;
  e.variables = state_points * nx + e.points * (nu + contact_width) +
                collocated_points * na + 1;
  // Dynamics rows at collocated points, state defects per state point,
  // complementarity and gap rows per contact per point.
  e.constraints =
      collocated_points * na + state_points * nx + e.points * 3 * nc;
  // Dynamics rows depend densely on the point's inputs; a defect row on the
  // segment's points' values of its coordinate; contact rows on the point's
  // positions, velocities and contact variables.
  e.jacobian_nonzeros = collocated_points * na * inputs +
                        state_points * nx * (2 * (segment_points + 1)) +
                        e.points * 3 * nc * (nx + contact_width);
  // The Lagrangian's Hessian couples the inputs of a point (lower triangle).
  e.hessian_nonzeros = e.points * inputs * (inputs + 1) / 2;
  e.memory_bytes =
      kBytesPerNonzero * kNonzeroCopies *
          static_cast<double>(e.jacobian_nonzeros + e.hessian_nonzeros) +
      8.0 * kDenseVectors * static_cast<double>(e.variables + e.constraints);
  return e;
}

double NlpMemoryLimitBytes() {
  if (const char* limit = std::getenv("WORKBENCH_MEMORY_LIMIT_MB")) {
    char* end = nullptr;
    const double megabytes = std::strtod(limit, &end);
    if (end != limit && *end == '\0' && megabytes > 0.0) {
      return megabytes * 1024.0 * 1024.0;
    }
  }
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 1e300;  // unknown: no limit
  return static_cast<double>(pages) * static_cast<double>(page_size);
}

std::string FormatBytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 5) {
    bytes /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof(text), bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes,
                units[unit]);
  return text;
}

void CheckNlpFitsInMemory(const DynamicsModel& model, const std::string& scheme,
                          int degree, int64_t knots, int enabled_contacts,
                          const std::string& source, int line,
                          const std::string& key) {
  const NlpSizeEstimate e =
      EstimateNlpSize(model, scheme, degree, knots, enabled_contacts);
  const double limit = NlpMemoryLimitBytes();
  if (e.memory_bytes <= limit) return;
  char sizes[160];
  std::snprintf(sizes, sizeof(sizes),
                "%.3g variables, %.3g Jacobian and %.3g Hessian nonzeros",
                static_cast<double>(e.variables),
                static_cast<double>(e.jacobian_nonzeros),
                static_cast<double>(e.hessian_nonzeros));
  ThrowInputError(
      source, line, key,
      "expected a mesh whose NLP fits in memory: " + std::to_string(knots) +
          " knots of " + scheme + " on '" + model.name() + "' make about " +
          sizes + ", about " + FormatBytes(e.memory_bytes) +
          " to solve, more than the " + FormatBytes(limit) + " available");
}

int EnabledContactCount(const TaskSpec& task) {
  const int contacts = task.model->contact_count();
  const int disabled =
      static_cast<int>(task.transcription.contact.disabled.size());
  return std::max(contacts - disabled, 0);
}

void CheckTaskFitsInMemory(const TaskSpec& task, const std::string& source,
                           int line, const std::string& key) {
  for (const int knots : task.knots) {
    CheckNlpFitsInMemory(*task.model, task.transcription.scheme,
                         task.transcription.degree, knots,
                         EnabledContactCount(task), source, line, key);
  }
}

}  // namespace workbench
